#include "gaitid/identify/synthetic.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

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
}  // namespace

Trial make_gait_pattern(const GaitPatternSpec& sp) {
  // Normative sagittal angles (deg) over the stride; model signs: knee flexion negative.
  const Fourier hip = fit({{0.0, 30}, {0.1, 28}, {0.3, 10}, {0.5, -10}, {0.6, -5}, {0.75, 20}, {0.9, 32}});
  const Fourier knee = fit({{0.0, 5}, {0.15, 18}, {0.4, 5}, {0.6, 35}, {0.72, 62}, {0.9, 20}});
  const Fourier ankle = fit({{0.0, 0}, {0.07, -5}, {0.3, 5}, {0.45, 10}, {0.55, 5}, {0.62, -12}, {0.7, -15}, {0.85, -2}});
  const Fourier mtp = fit({{0.0, 0}, {0.4, 0}, {0.5, 10}, {0.6, 30}, {0.7, 15}, {0.8, 0}});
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

Trial synthesize_trial(const Trial& pattern, const ModelOptions& truth, double noise_deg, unsigned seed,
                       const std::string& provenance) {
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
  for (std::size_t i = 0; i < out.time.size(); ++i) {
    const double t = out.time[i];
    if (t < sim.t.front() - 1e-9 || t > sim.t.back() + 1e-9) continue;
    const std::size_t k = static_cast<std::size_t>(std::lround((t - sim.t.front()) / o.output_dt));
    A[i] = sim.ankle[k] + noise(rng);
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

}  // namespace gaitid::identify
