#include "gaitid/identify/synthetic.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "gaitid/core/dynamics.hpp"
#include "gaitid/core/kinematics.hpp"

namespace gaitid::identify {

namespace {
constexpr double kDeg = M_PI / 180.0;

// Least-squares Fourier fit (H harmonics) to periodic knots (phase in [0,1), value): returns f(phase).
struct Fourier {
  double a0 = 0;
  std::vector<double> a, b;
  double operator()(double ph) const {
    double v = a0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      const double w = 2 * M_PI * static_cast<double>(k + 1) * ph;
      v += a[k] * std::cos(w) + b[k] * std::sin(w);
    }
    return v;
  }
};
Fourier fit(const std::vector<std::pair<double, double>>& knots, int H = 4) {
  // Densify by periodic linear interpolation so the fit follows the knot polygon.
  const int N = 400;
  Eigen::MatrixXd A(N, 2 * H + 1);
  Eigen::VectorXd y(N);
  for (int i = 0; i < N; ++i) {
    const double ph = static_cast<double>(i) / N;
    std::size_t j = 0;
    while (j + 1 < knots.size() && knots[j + 1].first <= ph) ++j;
    const auto& k0 = knots[j];
    const auto& k1 = j + 1 < knots.size() ? knots[j + 1] : std::make_pair(knots[0].first + 1.0, knots[0].second);
    y(i) = k0.second + (k1.second - k0.second) * (ph - k0.first) / (k1.first - k0.first);
    A(i, 0) = 1.0;
    for (int k = 1; k <= H; ++k) {
      A(i, 2 * k - 1) = std::cos(2 * M_PI * k * ph);
      A(i, 2 * k) = std::sin(2 * M_PI * k * ph);
    }
  }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(y);
  Fourier f;
  f.a0 = c(0);
  for (int k = 1; k <= H; ++k) {
    f.a.push_back(c(2 * k - 1));
    f.b.push_back(c(2 * k));
  }
  return f;
}

double smooth01(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}

// Tridiagonal solve of x'' - x / tau^2 = -p / tau^2 on a uniform grid with both end values given
// (the linear inverted pendulum over a centre of pressure p(t)).
std::vector<double> lip_path(const std::vector<double>& p, double h, double tau, double x_first, double x_last) {
  const std::size_t n = p.size();
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 0.0), d(n, 0.0), x(n);
  d[0] = x_first;
  d[n - 1] = x_last;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    a[i] = c[i] = 1.0 / (h * h);
    b[i] = -2.0 / (h * h) - 1.0 / (tau * tau);
    d[i] = -p[i] / (tau * tau);
  }
  for (std::size_t i = 1; i < n; ++i) {
    const double w = a[i] / b[i - 1];
    b[i] -= w * c[i - 1];
    d[i] -= w * d[i - 1];
  }
  x[n - 1] = d[n - 1] / b[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) x[i] = (d[i] - c[i] * x[i + 1]) / b[i];
  return x;
}

core::Vec2 rot(double th, const core::Vec2& v) {
  return {std::cos(th) * v.x() - std::sin(th) * v.y(), std::sin(th) * v.x() + std::cos(th) * v.y()};
}

// Running maximum (take_max) or mean over +-half samples, shrinking at the ends.
std::vector<double> running(const std::vector<double>& x, std::size_t half, bool take_max) {
  const std::size_t N = x.size();
  std::vector<double> y(N);
  for (std::size_t i = 0; i < N; ++i) {
    const std::size_t a = i > half ? i - half : 0, b = std::min(N - 1, i + half);
    double acc = take_max ? x[a] : 0.0;
    for (std::size_t j = a; j <= b; ++j) acc = take_max ? std::max(acc, x[j]) : acc + x[j];
    y[i] = take_max ? acc : acc / static_cast<double>(b - a + 1);
  }
  return y;
}

// Replace samples [0, h0) by the quadratic Taylor polynomial at sample h0 (one-sided differences).
void continue_before_strike(std::vector<double>& x, std::size_t h0, double dt) {
  const double q0 = x[h0], q1 = x[h0 + 1], q2 = x[h0 + 2], q3 = x[h0 + 3];
  const double v = (-3.0 * q0 + 4.0 * q1 - q2) / (2.0 * dt), a = (2.0 * q0 - 5.0 * q1 + 4.0 * q2 - q3) / (dt * dt);
  for (std::size_t i = 0; i < h0; ++i) {
    const double tau = (static_cast<double>(i) - static_cast<double>(h0)) * dt;
    x[i] = q0 + v * tau + 0.5 * a * tau * tau;
  }
}

// The dynamically consistent pattern (GaitPatternSpec::consistent): see synthetic.hpp.
Trial consistent_pattern(const GaitPatternSpec& sp, const Fourier& hip, const Fourier& knee, const Fourier& ankle,
                         const Fourier& mtp) {
  namespace g = core::gait;
  Trial tr;
  tr.name = "gait_pattern_consistent";
  tr.synthetic = true;
  tr.subject.mass = sp.mass;
  tr.subject.height = sp.height;
  const double T = sp.period, t_end = sp.stance_fraction * T, dt = 1.0 / sp.rate;
  const int n = static_cast<int>(std::round((t_end + 0.1) / dt)) + 1;
  for (int i = 0; i < n; ++i) tr.time.push_back(-0.05 + i * dt);
  tr.stance_start = 0.0;
  tr.stance_end = std::round(t_end / dt) * dt;
  const std::size_t N = tr.time.size();
  core::Model model = core::build_gait_model(tr.subject, sp.heel, sp.forefoot, 22.5);
  core::Workspace ws(model);
  const double Lth = -model.bodies[static_cast<std::size_t>(model.body("shank_r"))].p_PJ.y();
  const double Lsh = -model.bodies[static_cast<std::size_t>(model.body("foot_r"))].p_PJ.y();
  const core::FootGeometry& f = tr.subject.foot_r;
  const core::Vec2 ch = f.heel + core::Vec2(0, f.heel_radius), cm = f.metatarsal + core::Vec2(0, f.metatarsal_radius);
  const core::Vec2 ct(f.toe_length, f.toe_radius - f.metatarsal_radius);  // toe centre in the toes frame
  const auto& P = model.contacts;  // heel_r, metatarsal_r, toe_r first
  const double mg = sp.mass * 9.81;
  // Designed absolute foot angle: heel strike toe-up, foot flat from 10 % to 38 % of the stride,
  // heel rise (cubic, rolling over the metatarsal head with the toes flat) until toe off.
  constexpr double kFootStrike = 10.0 * kDeg, kFootToeOff = 30.0 * kDeg, kFlat = 0.14, kRise = 0.38;
  auto foot_angle = [&](double t) {
    const double s = t / T;
    if (s < kFlat) return kFootStrike * (1.0 - smooth01(s / kFlat));
    if (s < kRise) return 0.0;
    const double u = (s - kRise) / (sp.stance_fraction - kRise);
    return -kFootToeOff * u * u * u;
  };
  // Belt frame: x_world = x_belt + belt_speed * t. Heel centre at x = 0 when the foot is flat; it
  // rolls without slip on the heel sphere before, the foot pivots about the metatarsal head after.
  std::vector<double> th(N), toes(N), Fy(N, mg), p_target(N), p_lip(N), Ax(N), Ay(N), xH(N), yH(N);
  const double x_met = cm.x() - ch.x();
  for (std::size_t i = 0; i < N; ++i) {
    const double t = tr.time[i], s = t / T;
    th[i] = foot_angle(t);
    toes[i] = std::max(0.0, -th[i]);
    // Target centre of pressure: under the heel, to the metatarsal head by 40 %, then towards the toe tip.
    const double heel_x = th[i] > 0.0 ? -f.heel_radius * th[i] : 0.0;
    p_target[i] = heel_x + (x_met - heel_x) * smooth01((s - 0.08) / 0.32) +
                  0.5 * f.toe_length * smooth01((s - 0.40) / (sp.stance_fraction - 0.40));
    p_lip[i] = p_target[i];
  }
  constexpr double kHipBehind = 0.31;  // m: hip behind the ankle at heel strike
  const double v_walk = -sp.belt_speed, tau = std::sqrt(0.95 / 9.81);
  std::vector<std::vector<double>> Q(g::kNumCoords, std::vector<double>(N, 0.0));
  std::vector<double> moment(N), cop(N), fy(N), fx(N);
  // Passes: place the foot for the last vertical force, plan the hip, inverse dynamics, move the
  // pendulum's pivot by the centre-of-pressure error (damped). Six passes bring the worst error
  // inside the window to a few millimetres (0.085 m after the first).
  constexpr int kPasses = 6;
  constexpr double kGain = 0.7;
  double worst_cop_error = 0.0;
  for (int iter = 0; iter < kPasses; ++iter) {
    // Stance foot pose: the spheres' elastic forces carry the vertical load of the last pass.
    for (std::size_t i = 0; i < N; ++i) {
      const double a = th[i];
      core::Vec2 ref = a > 0.0 ? core::Vec2(-f.heel_radius * a, 0.0) - rot(a, ch)
                               : core::Vec2(x_met, 0.0) - rot(a, cm);  // ankle x (y set below)
      auto force = [&](double ay) {
        const core::Vec2 A(ref.x(), ay);
        const core::Vec2 c[3] = {A + rot(a, ch), A + rot(a, cm), A + rot(a, cm) + rot(a + toes[i], ct)};
        double F = 0.0;
        for (int k = 0; k < 3; ++k) {
          const double depth = P[static_cast<std::size_t>(k)].radius - c[k].y();
          if (depth > 0.0) F += P[static_cast<std::size_t>(k)].params.cN * std::pow(depth, P[static_cast<std::size_t>(k)].params.n);
        }
        return F;
      };
      double lo = -0.1, hi = 0.3;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (force(mid) > std::max(Fy[i], 1.0) ? lo : hi) = mid;
      }
      Ax[i] = ref.x();
      Ay[i] = 0.5 * (lo + hi);
    }
    // The foot's height kinks where a sphere touches down; local running means smooth the kink
    // and leave the heel-only start (constant heel depth, no depth rate) as it is.
    for (int pass = 0; pass < 3; ++pass) Ay = running(Ay, 3, false);
    // Hip: inverted pendulum over the centre of pressure; height from the leg length that the
    // normative knee flexion gives.
    const std::size_t i0 = static_cast<std::size_t>(std::lround(0.05 / dt));
    const double x0 = Ax[i0] - kHipBehind;
    xH = lip_path(p_lip, dt, tau, x0 + v_walk * tr.time.front(), x0 + v_walk * tr.time.back());
    for (std::size_t i = 0; i < N; ++i) {
      const double t = tr.time[i], ph = t / T;
      const double kappa = knee(ph) * kDeg;
      const double L = std::sqrt(Lth * Lth + Lsh * Lsh + 2 * Lth * Lsh * std::cos(kappa));
      const double dx = xH[i] - Ax[i];
      if (std::abs(dx) > 0.98 * L)
        throw std::runtime_error("consistent gait pattern: hip out of the leg's reach at t = " + std::to_string(t) + " s");
      yH[i] = Ay[i] + std::sqrt(L * L - dx * dx);
    }
    {  // hip height: a quartic through the leg-length heights, so the stance knee absorbs the
       // ankle's drop at foot flat and its rise at heel off instead of the whole body
      Eigen::MatrixXd V(N, 5);
      Eigen::VectorXd y(N);
      for (std::size_t i = 0; i < N; ++i) {
        const double u = tr.time[i] / t_end;
        for (int k = 0; k < 5; ++k) V(static_cast<Eigen::Index>(i), k) = std::pow(u, k);
        y(static_cast<Eigen::Index>(i)) = yH[i];
      }
      const Eigen::VectorXd c = V.colPivHouseholderQr().solve(y);
      const Eigen::VectorXd ys = V * c;
      // ... but never so high that the stance knee would have to straighten past 3 degrees.
      const double L3 = std::sqrt(Lth * Lth + Lsh * Lsh + 2 * Lth * Lsh * std::cos(3.0 * kDeg));
      for (std::size_t i = 0; i < N; ++i) {
        const double dx = xH[i] - Ax[i];
        yH[i] = std::min(ys(static_cast<Eigen::Index>(i)), Ay[i] + std::sqrt(std::max(0.0, L3 * L3 - dx * dx)));
      }
    }
    for (std::size_t i = 0; i < N; ++i) {
      const double t = tr.time[i], ph = t / T, phl = ph + 0.5;
      const core::Vec2 H(xH[i], yH[i]), A(Ax[i], Ay[i]), v = A - H;
      const double beta = std::atan2(v.x(), -v.y()), Lv = v.norm();
      const double gam = std::acos(std::clamp((Lth * Lth + Lv * Lv - Lsh * Lsh) / (2 * Lth * Lv), -1.0, 1.0));
      const double phi_t = beta + gam;
      const core::Vec2 K = H + Lth * core::Vec2(std::sin(phi_t), -std::cos(phi_t)), w = A - K;
      const double phi_s = std::atan2(w.x(), -w.y());
      Q[g::kPelvisTx][i] = xH[i] + sp.belt_speed * t;
      Q[g::kPelvisTy][i] = yH[i];
      Q[g::kHipR][i] = phi_t;
      Q[g::kKneeR][i] = phi_s - phi_t;
      Q[g::kAnkleR][i] = th[i] - phi_s;
      Q[g::kMtpR][i] = toes[i];
      Q[g::kHipL][i] = hip(phl) * kDeg;
      Q[g::kKneeL][i] = -knee(phl) * kDeg;
      Q[g::kAnkleL][i] = ankle(phl) * kDeg;
      Q[g::kMtpL][i] = mtp(phl) * kDeg;
    }
    // Swing leg: extra knee flexion wherever the left foot would come closer than the clearance.
    std::vector<double> lift(N, 0.0);
    Eigen::VectorXd q(g::kNumCoords);
    auto left_low = [&](std::size_t i, double extra) {
      for (int j = 0; j < g::kNumCoords; ++j) q(j) = Q[static_cast<std::size_t>(j)][i];
      q(g::kKneeL) -= extra;
      core::forward_kinematics(model, ws, q);
      double low = 1e9;
      for (int c = g::kHeelL; c <= g::kToeL; ++c) {
        const auto& sph = P[static_cast<std::size_t>(c)];
        low = std::min(low, core::point_position(ws, sph.body, sph.center).y() - sph.radius);
      }
      return low;
    };
    for (std::size_t i = 0; i < N; ++i) {
      if (left_low(i, 0.0) >= sp.swing_clearance) continue;
      double lo = 0.0, hi = 1.5;
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo + hi);
        (left_low(i, mid) < sp.swing_clearance ? lo : hi) = mid;
      }
      lift[i] = hi;
    }
    // Smooth without dropping below the need: a running maximum over +-3w, then three running
    // means over +-w (each mean at i only averages maxima whose windows contain i).
    const std::size_t w = 6;
    lift = running(lift, 3 * w, true);
    for (int pass = 0; pass < 3; ++pass) lift = running(lift, w, false);
    for (std::size_t i = 0; i < N; ++i) Q[g::kKneeL][i] -= lift[i];
    // Before heel strike the design would need the stance leg past its reach: continue every
    // coordinate by its second-order Taylor polynomial at t = 0, so the splines and any one-sided
    // fit of the initial state see a smooth motion.
    const std::size_t h0 = static_cast<std::size_t>(std::lround(0.05 / dt));
    for (auto& col : Q) continue_before_strike(col, h0, dt);
    // Inverse dynamics of the design: the floor wrench on the stance foot from the three
    // unactuated pelvis rows, the ankle moment that realises the motion with it.
    std::vector<core::CubicSpline> S;
    for (int j = 0; j < g::kNumCoords; ++j) S.emplace_back(tr.time, Q[static_cast<std::size_t>(j)]);
    Eigen::VectorXd qd(g::kNumCoords), qdd(g::kNumCoords);
    double worst = 0.0;
    for (std::size_t i = 0; i < N; ++i) {
      for (int j = 0; j < g::kNumCoords; ++j) {
        const core::TimeSample e = S[static_cast<std::size_t>(j)].eval(tr.time[i]);
        q(j) = e.x; qd(j) = e.xd; qdd(j) = e.xdd;
      }
      core::forward_kinematics(model, ws, q, qd);
      core::clear_external_forces(ws);
      const Eigen::VectorXd tau0 = core::inverse_dynamics(model, ws, qdd);
      const double Fx = tau0(g::kPelvisTx), Fyy = tau0(g::kPelvisTy);
      const core::Vec3& Sr = ws.S[g::kPelvisRot];
      const double nz = tau0(g::kPelvisRot) - Sr(1) * Fx - Sr(2) * Fyy;
      moment[i] = tau0(g::kAnkleR) - ws.S[g::kAnkleR].dot(core::Vec3(nz, Fx, Fyy));
      fx[i] = Fx;
      fy[i] = Fyy;
      cop[i] = nz / std::max(Fyy, 1.0) - sp.belt_speed * tr.time[i];  // belt frame
      if (tr.time[i] >= 0.0 && tr.time[i] <= t_end) worst = std::max(worst, std::abs(cop[i] - p_target[i]));
    }
    worst_cop_error = worst;
    std::vector<double> err(N);
    for (std::size_t i = 0; i < N; ++i) {
      // Correct inside the window only (tapering to zero at the grid ends, where the splines'
      // end conditions distort the accelerations), damped and clipped so the passes converge.
      const double t = tr.time[i];
      const double wgt = t < 0.0 ? std::max(0.0, 1.0 + t / 0.05) : (t > t_end ? std::max(0.0, 1.0 - (t - t_end) / 0.05) : 1.0);
      err[i] = wgt * kGain * std::clamp(p_target[i] - cop[i], -0.05, 0.05);
    }
    auto err_fn = core::make_smoothing_spline(tr.time, err, 0.002);
    for (std::size_t i = 0; i < N; ++i) {
      p_lip[i] += err_fn->value(tr.time[i]);
      Fy[i] = std::max(fy[i], 0.0);
    }
  }
  {
    const std::size_t h0 = static_cast<std::size_t>(std::lround(0.05 / dt));
    continue_before_strike(moment, h0, dt);
  }
  for (int j = 0; j < g::kNumCoords; ++j) tr.coordinates[g::kCoordinateNames[static_cast<std::size_t>(j)]] = Q[static_cast<std::size_t>(j)];
  tr.ankle_moment["r"] = moment;
  tr.ankle_moment["l"].assign(N, 0.0);
  tr.belt_speed.assign(N, sp.belt_speed);
  tr.provenance = "gaitid consistent gait pattern: inverted-pendulum hip over a heel-to-toe centre of pressure, "
                  "stance leg by inverse kinematics, ankle moment by inverse dynamics (worst centre-of-pressure error " +
                  std::to_string(worst_cop_error * 1000.0) + " mm), stride " + std::to_string(T) + " s, belt " +
                  std::to_string(sp.belt_speed) + " m/s";
  return tr;
}
}  // namespace

Trial make_gait_pattern(const GaitPatternSpec& sp) {
  // Normative sagittal angles (deg) over the stride; model signs: knee flexion negative.
  const Fourier hip = fit({{0.0, 30}, {0.1, 28}, {0.3, 10}, {0.5, -10}, {0.6, -5}, {0.75, 20}, {0.9, 32}});
  const Fourier knee = fit({{0.0, 5}, {0.15, 18}, {0.4, 5}, {0.6, 35}, {0.72, 62}, {0.9, 20}});
  const Fourier ankle = fit({{0.0, 0}, {0.07, -5}, {0.3, 5}, {0.45, 10}, {0.55, 5}, {0.62, -12}, {0.7, -15}, {0.85, -2}});
  const Fourier mtp = fit({{0.0, 0}, {0.4, 0}, {0.5, 10}, {0.6, 30}, {0.7, 15}, {0.8, 0}});
  if (sp.consistent) return consistent_pattern(sp, hip, knee, ankle, mtp);
  Trial tr;
  tr.name = "gait_pattern";
  tr.synthetic = true;
  tr.subject.mass = sp.mass;
  tr.subject.height = sp.height;
  const double T = sp.period, t_end = sp.stance_fraction * T;
  const double dt = 1.0 / sp.rate;
  const int n = static_cast<int>(std::round((t_end + 0.1) / dt)) + 1;
  for (int i = 0; i < n; ++i) tr.time.push_back(-0.05 + i * dt);
  tr.stance_start = 0.0;
  tr.stance_end = std::round(t_end / dt) * dt;
  auto& C = tr.coordinates;
  for (double t : tr.time) {
    const double ph = t / T, phl = ph + 0.5;
    C["lumbar"].push_back(0.0);
    C["pelvis_rot"].push_back(0.0);
    C["hip_r"].push_back(hip(ph) * kDeg);
    C["knee_r"].push_back(-knee(ph) * kDeg);
    C["ankle_r"].push_back(ankle(ph) * kDeg);
    C["mtp_r"].push_back(mtp(ph) * kDeg);
    C["hip_l"].push_back(hip(phl) * kDeg);
    C["knee_l"].push_back(-knee(phl) * kDeg);
    C["ankle_l"].push_back(ankle(phl) * kDeg);
    C["mtp_l"].push_back(mtp(phl) * kDeg);
    tr.belt_speed.push_back(sp.belt_speed);
  }
  // Ankle moment: normative plantarflexor profile over stance (N m/kg), zero in swing.
  const core::CubicSpline shape({0.0, 0.05, 0.12, 0.3, 0.5, 0.75, 0.9, 1.0},
                                {0.0, 0.15, 0.0, -0.4, -0.9, -1.5, -0.8, 0.0});
  auto& M = tr.ankle_moment["r"];
  auto& Ml = tr.ankle_moment["l"];
  for (double t : tr.time) {
    const double s = t / t_end;
    M.push_back(s <= 0.0 || s >= 1.0 ? 0.0 : shape.value(s) * sp.peak_moment_per_kg / 1.5 * sp.mass);
    Ml.push_back(0.0);
  }
  // Pelvis path: the right foot's lowest sphere carries a load profile on the belt. Vertical:
  // pelvis height so that sphere penetrates as its stiffness needs for the load; horizontal:
  // the pivot sphere moves with the belt (integrated velocity, so switching pivots is smooth).
  core::Model model = core::build_gait_model(tr.subject, sp.heel, sp.forefoot, 22.5);
  core::Workspace ws(model);
  const double W = sp.mass * 9.81 * sp.load_fraction;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  std::vector<double> px(tr.time.size()), py(tr.time.size()), rel_prev;
  int pivot_prev = -1;
  double x_acc = 0.0;
  for (std::size_t i = 0; i < tr.time.size(); ++i) {
    for (int j = 2; j < model.nq(); ++j) q(j) = C[core::gait::kCoordinateNames[static_cast<std::size_t>(j)]][i];
    q(0) = q(1) = 0.0;
    core::forward_kinematics(model, ws, q);
    int pivot = 0;
    double low = 1e9;
    std::vector<double> rel(3);
    for (int c = 0; c < 3; ++c) {
      const auto& s = model.contacts[static_cast<std::size_t>(c)];
      const core::Vec2 p = core::point_position(ws, s.body, s.center);
      rel[static_cast<std::size_t>(c)] = p.x();
      if (p.y() - s.radius < low) { low = p.y() - s.radius; pivot = c; }
    }
    const double s = std::clamp(tr.time[i] / t_end, 0.0, 1.0);
    const double load = W * std::pow(std::sin(M_PI * s), 0.5);
    const auto& prm = model.contacts[static_cast<std::size_t>(pivot)].params;
    py[i] = -low - std::pow(load / prm.cN, 1.0 / prm.n);
    if (i > 0) {
      const int pv = pivot_prev;  // keep the previous pivot's material point moving with the belt
      x_acc += sp.belt_speed * dt - (rel[static_cast<std::size_t>(pv)] - rel_prev[static_cast<std::size_t>(pv)]);
    }
    px[i] = x_acc;
    pivot_prev = pivot;
    rel_prev = rel;
  }
  // Smooth the pelvis path (sub-millimetre) so its derivatives are usable as drives.
  auto sx = core::make_smoothing_spline(tr.time, px, 2e-4);
  auto sy = core::make_smoothing_spline(tr.time, py, 2e-4);
  for (double t : tr.time) {
    C["pelvis_tx"].push_back(sx->value(t));
    C["pelvis_ty"].push_back(sy->value(t));
  }
  tr.provenance = "gaitid gait pattern: 4-harmonic fits to normative knots, stride " + std::to_string(T) +
                  " s, belt " + std::to_string(sp.belt_speed) + " m/s";
  return tr;
}

ModelOptions synthetic_reference_model() {
  ModelOptions o;
  o.free_coordinates = {"ankle_*", "mtp_r"};
  o.heel.cN = 1e6;
  o.heel.cT = 1e6;
  o.heel.e = 0.4;
  o.forefoot.cN = 2e6;
  o.forefoot.cT = 2e6;
  o.forefoot.e = 0.2;
  o.forefoot.mu_st = 0.9;
  o.forefoot.mu_sl = 0.8;
  o.metatarsal_k = 300;
  return o;
}

Trial synthesize_trial(const Trial& pattern, const ModelOptions& truth, double noise_deg, unsigned seed,
                       const std::string& provenance, double noise_lag1) {
  if (!(noise_lag1 >= 0.0 && noise_lag1 < 1.0))
    throw std::invalid_argument("noise lag-1 autocorrelation: expected a number in [0, 1), found " + std::to_string(noise_lag1));
  ModelOptions o = truth;
  o.output_dt = pattern.time[1] - pattern.time[0];
  StanceModel fine(pattern, o);
  StanceSimulation sim = fine.simulate(o);
  if (!sim.ok())
    throw std::runtime_error("truth simulation failed at t = " + std::to_string(sim.t.empty() ? 0.0 : sim.t.back()) +
                             " s: " + sim.message);
  Trial out = pattern;
  out.synthetic = true;
  out.provenance = provenance;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_deg * kDeg);
  const std::string ank = "ankle_" + pattern.stance_side, mt = "mtp_" + pattern.stance_side;
  auto& A = out.coordinates[ank];
  auto& Mt = out.coordinates[mt];
  out.derived.erase(ank);  // inside the window both are the truth's simulation now
  out.derived.erase(mt);
  double e = 0.0;
  bool first = true;
  const double innovation = std::sqrt(1.0 - noise_lag1 * noise_lag1);
  for (std::size_t i = 0; i < out.time.size(); ++i) {
    const double t = out.time[i];
    if (t < sim.t.front() - 1e-9 || t > sim.t.back() + 1e-9) continue;
    const std::size_t k = static_cast<std::size_t>(std::lround((t - sim.t.front()) / o.output_dt));
    if (noise_lag1 == 0.0) {
      A[i] = sim.ankle[k] + noise(rng);  // white (the draw order of every earlier trial)
    } else {
      e = first ? noise(rng) : noise_lag1 * e + innovation * noise(rng);
      first = false;
      A[i] = sim.ankle[k] + e;
    }
    Mt[i] = sim.mtp[k];
  }
  auto& G = out.grf_y[pattern.stance_side];
  G.assign(out.time.size(), 0.0);
  for (std::size_t i = 0; i < out.time.size(); ++i) {
    const double t = out.time[i];
    if (t < sim.t.front() - 1e-9 || t > sim.t.back() + 1e-9) continue;
    G[i] = sim.grf_y[static_cast<std::size_t>(std::lround((t - sim.t.front()) / o.output_dt))];
  }
  out.orthosis = truth.afo;
  return out;
}

MeasuredTruthBase measured_truth_base(const Trial& measured, const ModelOptions& truth, int passes) {
  if (measured.time.size() < 2) throw std::runtime_error("measured trial '" + measured.name + "': fewer than two samples");
  MeasuredTruthBase b;
  b.trial = measured;
  bool moved = false;
  for (double x : b.trial.time)
    if (x >= b.trial.stance_start - 1e-9) {
      b.trial.stance_start = x;
      moved = true;
      break;
    }
  if (!moved || !(b.trial.stance_start < b.trial.stance_end))
    throw std::runtime_error("measured trial '" + measured.name + "': no sample inside the stance window");
  for (int pass = 0; pass < passes; ++pass) b.trial = synthesize_trial(b.trial, truth, 0.0, 0, measured.provenance);
  ModelOptions o = truth;
  o.output_dt = b.trial.time[1] - b.trial.time[0];
  const StanceModel m(b.trial, o);
  const StanceSimulation sim = m.simulate(o);
  if (!sim.ok()) throw std::runtime_error("truth simulation on its own output failed: " + sim.message);
  double ss = 0.0;
  for (std::size_t k = 0; k < sim.ankle.size(); ++k) ss += std::pow((sim.ankle[k] - m.measured_ankle()[k]) / kDeg, 2);
  b.self_rmse_deg = std::sqrt(ss / static_cast<double>(sim.ankle.size()));
  return b;
}

Trial gait_pattern_for(const ModelOptions& truth) {
  GaitPatternSpec sp;
  sp.load_fraction = 0.6;
  sp.heel = truth.heel;
  sp.forefoot = truth.forefoot;
  return make_gait_pattern(sp);
}

ModelOptions hidden_effect_truth() {
  ModelOptions o = synthetic_reference_model();
  o.afo = true;
  o.afo_k = 50;
  o.alpha = 0.85;
  o.integrator.rtol = 1e-6;
  o.integrator.atol = 1e-5;
  return o;
}

ModelOptions hidden_effect_truth(const Extension& e, double magnitude) {
  ModelOptions o = hidden_effect_truth();
  enable_extension(o, e, magnitude);
  return o;
}

ModelOptions hidden_effect_fit_model() {
  ModelOptions o = synthetic_reference_model();
  o.afo = true;
  o.integrator.rtol = 1e-6;
  o.integrator.atol = 1e-5;
  o.end_trim = 0.03;
  o.initial_window = 0.05;
  return o;
}

std::vector<ParameterSpec> hidden_effect_baseline(bool initial_offsets) {
  std::vector<ParameterSpec> v{{"afo.k", 20, 1, 300, false, true}, {"alpha", 1.0, 0.4, 1.2, false, false}};
  if (initial_offsets) v.insert(v.end(), {{"initial.ankle", 0.0, -0.05, 0.05, false, false}, {"initial.ankle_velocity", 0.0, -1.0, 1.0, false, false}});
  return v;
}

std::vector<ParameterSpec> hidden_effect_baseline_per_stride(int strides) {
  std::vector<ParameterSpec> v = hidden_effect_baseline(false);
  for (const ParameterSpec& p : hidden_effect_baseline(true))
    if (p.name.rfind("initial.", 0) == 0)
      for (int j = 0; j < strides; ++j) v.push_back({p.name + "@" + std::to_string(j), p.initial, p.lower, p.upper, p.fixed, p.log_scale});
  return v;
}

SearchOptions hidden_effect_search(unsigned seed, int threads, const std::string& local) {
  SearchOptions so;
  so.starts = 4;
  so.max_evals = 120;
  so.local_max_evals = 60;
  so.local = local;
  so.seed = seed;
  so.threads = threads;
  return so;
}

}  // namespace gaitid::identify
