#pragma once
/// \file gait_scenarios.hpp
/// States and inputs of the gait model shared by the benchmarks and the allocation test.
///
/// * double_support(): both feet flat on the floor, every sphere penetrating 1.5 mm, the source's
///   split (lumbar, hip_r, knee_r, hip_l, knee_l, ankle_l driven by Fourier series).
/// * stance(): a 0.7 s right-leg stance (right foot flat on the floor, left leg swinging), driven
///   hips/knees from two Fourier harmonics, free pelvis and ankles; the stance shank follows a
///   linear inverted pendulum over the ankle and the right ankle gets the moment profile (a
///   CubicSpline) that inverse dynamics of this designed motion requires, so the open-loop
///   simulation follows it approximately.
#include <Eigen/Core>
#include <Eigen/QR>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "gaitid/core/dynamics.hpp"
#include "gaitid/core/gait_model.hpp"
#include "gaitid/core/kinematics.hpp"
#include "gaitid/core/simulate.hpp"
#include "gaitid/core/time_function.hpp"

namespace gaitid::bench {

namespace core = gaitid::core;
namespace g = gaitid::core::gait;

inline std::vector<bool> source_split() {
  std::vector<bool> d(g::kNumCoords, false);
  for (int c : {g::kLumbar, g::kHipR, g::kKneeR, g::kHipL, g::kKneeL, g::kAnkleL}) d[static_cast<std::size_t>(c)] = true;
  return d;
}

/// Lowest sphere bottom minus floor height (m) at q (after forward_kinematics).
inline double lowest_sphere_gap(const core::Model& m, core::Workspace& ws, const Eigen::VectorXd& q) {
  core::forward_kinematics(m, ws, q);
  double lo = 1e9;
  for (const auto& s : m.contacts) lo = std::min(lo, core::point_position(ws, s.body, s.center).y() - s.radius);
  return lo - m.floor_height;
}

struct RhsScenario {
  core::SimulationInputs inputs;
  Eigen::VectorXd y;  ///< state of OdeSystem (q_free, qd_free, z)
  double t = 0.0;
};

/// Both feet flat, all six spheres 1.5 mm deep, pelvis moving forward at 1 m/s.
/// `fourier`: driven coordinates by 3-harmonic Fourier series (else ConstantFunction).
inline RhsScenario double_support(const core::Model& model, bool fourier = true, bool all_free = false) {
  RhsScenario s;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(g::kNumCoords), qd = Eigen::VectorXd::Zero(g::kNumCoords);
  q(g::kLumbar) = 0.05;
  q(g::kHipR) = 0.2; q(g::kKneeR) = -0.4; q(g::kAnkleR) = 0.2;   // right shank -0.2 rad, foot flat
  q(g::kHipL) = -0.2; q(g::kKneeL) = 0.0; q(g::kAnkleL) = 0.2;   // left shank -0.2 rad, foot flat
  core::Workspace ws(model);
  q(g::kPelvisTy) = -lowest_sphere_gap(model, ws, q) - 0.0015;
  qd(g::kPelvisTx) = 1.0;
  qd(g::kPelvisTy) = -0.01;
  qd(g::kAnkleR) = 0.05;
  s.inputs.driven.assign(g::kNumCoords, nullptr);
  const std::vector<bool> drv = all_free ? std::vector<bool>(g::kNumCoords, false) : source_split();
  const double period = 1.1, w = 2 * M_PI / period;
  for (int i = 0; i < g::kNumCoords; ++i) {
    if (!drv[static_cast<std::size_t>(i)]) continue;
    if (fourier) {
      // Small harmonics so that the feet hardly move against the floor; value q(i) at t = 0.
      std::vector<double> a{0.004, -0.002, 0.001}, b{0.003, 0.001, -0.0005};
      const double a0 = q(i) - (a[0] + a[1] + a[2]);
      s.inputs.driven[static_cast<std::size_t>(i)] = std::make_shared<core::FourierFunction>(period, a0, a, b);
      qd(i) = w * (b[0] + 2 * b[1] + 3 * b[2]);
    } else {
      s.inputs.driven[static_cast<std::size_t>(i)] = std::make_shared<core::ConstantFunction>(q(i));
    }
  }
  s.inputs.q0 = q;
  s.inputs.qd0 = qd;
  // A plantarflexor moment on the free right ankle (evaluated every rhs, like the real inputs).
  s.inputs.moments.push_back({g::kAnkleR, std::make_shared<core::ConstantFunction>(-40.0), 1.0});
  return s;
}

/// Prepare an OdeSystem at the scenario's state: contacts initialised and given small tangential
/// deflections. Throws unless all six spheres carry a normal force.
inline Eigen::VectorXd prepare(core::OdeSystem& sys, const RhsScenario& s) {
  Eigen::VectorXd y = sys.initial_state();
  sys.init_contacts(s.t, y);
  const int nf = sys.n_free();
  for (int c = 0; c < g::kNumSpheres; ++c) y(2 * nf + c) = (c % 2 ? -1.0 : 1.0) * 2e-5;
  Eigen::VectorXd ydot(sys.size());
  if (sys.rhs(s.t, y, ydot) != 0) throw std::runtime_error("double_support: rhs failed");
  for (const auto& e : sys.contacts())
    if (!(e.FN > 0.0)) throw std::runtime_error("double_support: a sphere carries no normal force");
  return y;
}

/// The all-free double-support state of double_support(model, false, true) with its six contact
/// forces: what the forward-dynamics benchmarks ask of gaitid and of the peers. Two states a and b
/// (every q, or every qd, shifted by 1e-9) let a benchmark alternate so that no engine can reuse
/// results of the previous call.
struct ForwardDynamicsCase {
  struct PointForce {
    int body;
    core::Vec2 p_W, F_W;
  };
  Eigen::VectorXd q, qd, q_b, qd_b;
  std::vector<PointForce> forces;
  Eigen::VectorXd tau;  ///< applied generalized forces (zero)
  explicit ForwardDynamicsCase(const core::Model& model) {
    const RhsScenario s = double_support(model, false, true);
    core::OdeSystem sys(model, s.inputs);
    prepare(sys, s);
    q = sys.q();
    qd = sys.qd();
    q_b = q.array() + 1e-9;
    qd_b = qd.array() + 1e-9;
    for (std::size_t c = 0; c < sys.contacts().size(); ++c)
      forces.push_back({model.contacts[c].body, sys.contacts()[c].point, core::Vec2(sys.contacts()[c].FT, sys.contacts()[c].FN)});
    tau = Eigen::VectorXd::Zero(model.nq());
  }
  void apply(core::Workspace& ws) const {
    core::clear_external_forces(ws);
    for (const auto& f : forces) core::add_point_force(ws, f.body, f.p_W, f.F_W);
  }
};

// ---------------------------------------------------------------------------------------------
// Stance

struct StanceDesign {
  const core::Model& model;
  std::shared_ptr<core::FourierFunction> hip_r, knee_r, hip_l, knee_l;
  std::shared_ptr<core::ConstantFunction> lumbar, ankle_l;
  double period = 2.8, depth0 = 0.003, Lth, Lsh, sole;
  // Hip (about the whole-body centre of mass, HAT upright) over the ankle as a linear inverted
  // pendulum, so the centre of pressure stays near the ankle: x_hip = X sinh((t - 0.35) / tau) / sinh(0.35 / tau).
  double X = 0.20, tau_lip = 0.30, cop_x = 0.05;  // cop_x: pendulum pivot ahead of the ankle (mid-foot)

  explicit StanceDesign(const core::Model& m, const core::Anthropometry& an = {}) : model(m) {
    Lth = an.thigh_length > 0 ? an.thigh_length : 0.245 * an.height;
    Lsh = an.shank_length > 0 ? an.shank_length : 0.246 * an.height;
    sole = -an.foot_r.heel.y();
    // knee_r = -0.15 - 0.1 sin(2 w t).
    knee_r = std::make_shared<core::FourierFunction>(period, -0.15, std::vector<double>{0, 0}, std::vector<double>{0, -0.1});
    // hip_r: two-harmonic least-squares fit of the thigh angle (shank - knee) on [0, 0.7], so the
    // pelvis stays nearly level; what the fit misses shows up as pelvis rotation in the design.
    {
      const double w = 2 * M_PI / period;
      Eigen::MatrixXd A(71, 5);
      Eigen::VectorXd b(71);
      for (int k = 0; k <= 70; ++k) {
        const double t = 0.01 * k;
        A.row(k) << 1, std::cos(w * t), std::cos(2 * w * t), std::sin(w * t), std::sin(2 * w * t);
        b(k) = shank(t) - knee_r->value(t);
      }
      const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
      hip_r = std::make_shared<core::FourierFunction>(period, c(0), std::vector<double>{c(1), c(2)},
                                                      std::vector<double>{c(3), c(4)});
    }
    // Swing leg: hip -0.2 -> 0.25, knee flexing to -1.1 at mid-swing, heel strike near t = 0.7.
    hip_l = std::make_shared<core::FourierFunction>(period, 0.025, std::vector<double>{0, -0.225}, std::vector<double>{0, 0});
    knee_l = std::make_shared<core::FourierFunction>(period, -0.6, std::vector<double>{0, 0}, std::vector<double>{0, -0.5});
    lumbar = std::make_shared<core::ConstantFunction>(0.0);
    ankle_l = std::make_shared<core::ConstantFunction>(0.35);
  }
  double hip_x(double t) const { return cop_x + X * std::sinh((t - 0.35) / tau_lip) / std::sinh(0.35 / tau_lip); }
  /// Shank angle that puts the hip at hip_x(t) above the fixed ankle (Newton on the leg geometry).
  double shank(double t) const {
    const double k = knee_r->value(t), x = hip_x(t);
    double p = 0.0;
    for (int it = 0; it < 30; ++it) {
      const double f = -Lth * std::sin(p - k) - Lsh * std::sin(p) - x;
      const double df = -Lth * std::cos(p - k) - Lsh * std::cos(p);
      p -= f / df;
    }
    return p;
  }
  /// Designed q(t): right foot flat with its ankle above x = 0, pelvis nearly level.
  Eigen::VectorXd q(double t) const {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(g::kNumCoords);
    const double ps = shank(t), pt = ps - knee_r->value(t);  // thigh, absolute
    x(g::kPelvisRot) = pt - hip_r->value(t);
    x(g::kPelvisTx) = -Lth * std::sin(pt) - Lsh * std::sin(ps);
    x(g::kPelvisTy) = (sole - depth0) + Lth * std::cos(pt) + Lsh * std::cos(ps) + model.floor_height;
    x(g::kLumbar) = lumbar->value(t);
    x(g::kHipR) = hip_r->value(t);
    x(g::kKneeR) = knee_r->value(t);
    x(g::kAnkleR) = -ps;
    x(g::kHipL) = hip_l->value(t);
    x(g::kKneeL) = knee_l->value(t);
    x(g::kAnkleL) = ankle_l->value(t);
    return x;
  }
  Eigen::VectorXd qd(double t) const { const double h = 1e-5; return (q(t + h) - q(t - h)) / (2 * h); }
  Eigen::VectorXd qdd(double t) const { const double h = 1e-4; return (q(t + h) - 2 * q(t) + q(t - h)) / (h * h); }

  /// Right ankle moment that realises the design with the right foot fixed (inverse dynamics
  /// with the floor wrench on the right foot solved from the three unactuated pelvis rows).
  double ankle_moment(double t) const {
    core::Workspace ws(model);
    const Eigen::VectorXd qq = q(t);
    core::forward_kinematics(model, ws, qq, qd(t));
    core::clear_external_forces(ws);
    const Eigen::VectorXd tau0 = core::inverse_dynamics(model, ws, qdd(t));
    // Floor wrench W = (n, fx, fy) about the world origin on foot_r: generalized force S_k . W.
    const double fx = tau0(g::kPelvisTx), fy = tau0(g::kPelvisTy);
    const core::Vec3& Sr = ws.S[g::kPelvisRot];
    const double n = tau0(g::kPelvisRot) - Sr(1) * fx - Sr(2) * fy;
    const core::Vec3 W(n, fx, fy);
    return tau0(g::kAnkleR) - ws.S[g::kAnkleR].dot(W);
  }
};

struct StanceScenario {
  core::SimulationInputs inputs;
  std::vector<double> t_out;
};

/// Free pelvis (tx, ty, rot), ankle_r, mtp_r, mtp_l; the rest driven. `pelvis_driven` also drives
/// the pelvis along the design (QuinticHermite through the designed q, qd, qdd).
inline StanceScenario stance(const core::Model& model, bool pelvis_driven = false) {
  StanceDesign d(model);
  StanceScenario s;
  for (int k = 0; k <= 70; ++k) s.t_out.push_back(0.01 * k);
  s.inputs.driven.assign(g::kNumCoords, nullptr);
  s.inputs.driven[g::kLumbar] = d.lumbar;
  s.inputs.driven[g::kHipR] = d.hip_r;
  s.inputs.driven[g::kKneeR] = d.knee_r;
  s.inputs.driven[g::kHipL] = d.hip_l;
  s.inputs.driven[g::kKneeL] = d.knee_l;
  s.inputs.driven[g::kAnkleL] = d.ankle_l;
  std::vector<double> tk, mk;
  for (int k = -2; k <= 37; ++k) {  // knots every 0.02 s, a little past both ends
    tk.push_back(0.02 * k);
    mk.push_back(d.ankle_moment(0.02 * k));
  }
  s.inputs.moments.push_back({g::kAnkleR, std::make_shared<core::CubicSpline>(tk, mk), 1.0});
  if (pelvis_driven) {
    for (int c : {g::kPelvisTx, g::kPelvisTy, g::kPelvisRot}) {
      std::vector<double> x, xd, xdd;
      for (double t : tk) {
        x.push_back(d.q(t)(c));
        xd.push_back(d.qd(t)(c));
        xdd.push_back(d.qdd(t)(c));
      }
      s.inputs.driven[static_cast<std::size_t>(c)] = std::make_shared<core::QuinticHermite>(tk, x, xd, xdd);
    }
  }
  s.inputs.q0 = d.q(0.0);
  s.inputs.qd0 = d.qd(0.0);
  return s;
}

}  // namespace gaitid::bench
