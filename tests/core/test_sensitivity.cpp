// Forward sensitivities (simulate_sensitivities) against independent references: the closed-form
// derivatives of a linear spring pendulum, and central differences of pairs of tight-tolerance
// simulations of the 0.7 s stance (14 contact events: onsets, releases, stick-slip changes), where
// the events' jump conditions decide the answer.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "gait_scenarios.hpp"
#include "gaitid/core/simulate.hpp"
#include "test_helpers.hpp"

using namespace gaitid::bench;
using gaitid::test::pendulum_chain;

namespace {
core::IntegratorOptions tight(double rtol = 1e-9) {
  core::IntegratorOptions o;
  o.rtol = rtol;
  o.atol = 0.1 * rtol;
  o.atol_tangential = 1e-3 * rtol;
  o.max_steps = 2000000;
  return o;
}

/// A pendulum (L 0.9 m, 2 kg bob) carrying `spheres` contact spheres (r 2 cm) at one point, the bob, over
/// a floor that their lowest point reaches by `dip` at the bottom of the swing.
constexpr double kBobL = 0.9, kBobR = 0.02;
core::Model bob_over_floor(double dip, int spheres = 1) {
  core::Model m = pendulum_chain(1, kBobL, 2.0);
  for (int k = 0; k < spheres; ++k) {
    core::ContactSphere sp;
    sp.name = "bob" + std::to_string(k);
    sp.body = 0;
    sp.center = core::Vec2(0.0, -kBobL);
    sp.radius = kBobR;
    m.contacts.push_back(sp);
  }
  m.floor_height = -kBobL - kBobR + dip;
  return m;
}

/// d(angle)/d(floor height) of a pendulum by central differences of rtol 1e-8 simulations 1e-5 m either
/// side, each with the nominal's `events` contact events; empty (and a failure recorded) otherwise.
Eigen::VectorXd floor_difference(const core::Model& m, const core::SimulationInputs& in, const std::vector<double>& t, std::size_t events) {
  const double h = 1e-5;
  core::Model up = m, dn = m;
  up.floor_height += h;
  dn.floor_height -= h;
  const core::SimulationResult a = core::simulate(up, in, t, tight(1e-8)), b = core::simulate(dn, in, t, tight(1e-8));
  EXPECT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a.events.size(), events);
  EXPECT_EQ(b.events.size(), events);
  if (!a.ok() || !b.ok() || a.events.size() != events || b.events.size() != events) return {};
  return (a.q.col(0) - b.q.col(0)) / (2 * h);
}
}  // namespace

TEST(Sensitivity, SpringPendulumMatchesTheClosedForm) {
  // A point mass m on a massless link L with a joint spring k, released from theta0 = 1e-3 rad at
  // rest: theta'' = -w^2 theta (linear to O(theta0^2)), w^2 = g/L + k/(m L^2), theta = theta0 cos(w t).
  // d theta / d theta0 = cos(w t); d theta / d k = -theta0 t sin(w t) dw/dk, dw/dk = 1 / (2 w m L^2).
  const double L = 0.9, m = 2.0, k = 30.0, g = 9.81, th0 = 1e-3;
  core::Model model = pendulum_chain(1, L, m);
  model.springs.push_back({"spring", 0, k, -1.0, 0.0, 0.0});
  core::SimulationInputs in = gaitid::test::free_inputs(model);
  in.q0(0) = th0;
  core::Model model_k = model;
  const double dk = 1e-6 * k;
  model_k.springs[0].k += dk;
  core::SimulationInputs in_th = in;
  const double dth = 1e-9;
  in_th.q0(0) += dth;
  const std::vector<double> t = gaitid::test::linspace(0.0, 3.0, 61);
  const core::SensitivityResult r =
      core::simulate_sensitivities(model, in, {{&model_k, &in, dk}, {&model, &in_th, dth}}, t, tight());
  ASSERT_TRUE(r.nominal.ok()) << r.nominal.message;
  ASSERT_EQ(r.derivative.size(), 2u);
  const double w = std::sqrt(g / L + k / (m * L * L)), dw = 1.0 / (2 * w * m * L * L);
  double err_k = 0, err_th = 0, norm_k = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    const double dk_exact = -th0 * t[i] * std::sin(w * t[i]) * dw;
    const double dth_exact = std::cos(w * t[i]);
    err_k = std::max(err_k, std::abs(r.derivative[0].q(row, 0) - dk_exact));
    err_th = std::max(err_th, std::abs(r.derivative[1].q(row, 0) - dth_exact));
    norm_k = std::max(norm_k, std::abs(dk_exact));
    // The velocity's derivative too: d theta_dot / d theta0 = -w sin(w t).
    EXPECT_NEAR(r.derivative[1].qd(row, 0), -w * std::sin(w * t[i]), 1e-4 * w) << "t " << t[i];
  }
  std::printf("max error: d theta/dk %.3g (of %.3g), d theta/d theta0 %.3g\n", err_k, norm_k, err_th);
  EXPECT_LT(err_k, 1e-4 * norm_k);
  EXPECT_LT(err_th, 1e-4);
  EXPECT_GT(r.sensitivity_rhs_evals, 0);
}

namespace {
struct Perturbed {
  core::Model model;
  core::SimulationInputs inputs;
};

/// The stance scenario with parameter `which` moved by `h` (absolute, in its own unit).
Perturbed perturb(const core::Model& base, const StanceScenario& s, int which, double h) {
  Perturbed p{base, s.inputs};
  switch (which) {
    case 0: p.inputs.moments[0].scale += h; break;                           // ankle moment scale
    case 1: for (auto& c : p.model.contacts) c.params.cN += h; break;         // every sphere's stiffness
    case 2: p.inputs.qd0(core::gait::kAnkleR) += h; break;                   // initial ankle rate
    case 3: p.model.floor_height += h; break;                                 // the floor
    case 4: for (auto& c : p.model.contacts) c.params.mu_st += h; break;      // static friction
    default: break;
  }
  return p;
}
}  // namespace

TEST(Sensitivity, StanceWithContactEventsMatchesCentralDifferencesOfTightSimulations) {
  // Each parameter's derivative of the ankle angle, pelvis x and the summed normal force over the
  // 0.7 s stance against (x(p + h) - x(p - h)) / 2h from two simulations at rtol 1e-8 (the same
  // event sequence on both sides; the sensitivities at the same tolerance). Measured: relative errors
  // 1e-5 to 8e-4 in the angle, 5e-6 to 1.3e-3 in pelvis x, 1e-6 to 5e-4 in the force. Without the jump conditions at the events (the sensitivities
  // carried through unchanged) the deflection's reset and the moved event times are missed.
  const double rt = 1e-8;
  static const core::Model m = core::build_gait_model(core::Anthropometry{}, core::ContactParams{}, core::ContactParams{});
  const StanceScenario s = stance(m, false);
  const char* names[] = {"moment scale", "contact cN", "initial ankle rate", "floor height", "mu_st"};
  const double steps[] = {1e-3, 650.0, 1e-2, 1e-6, 1e-3};  // central-difference steps (own units)
  std::vector<Perturbed> eps_sys;
  for (int w = 0; w < 5; ++w) eps_sys.push_back(perturb(m, s, w, steps[w] * 1e-3));
  std::vector<core::Perturbation> pert;
  for (int w = 0; w < 5; ++w) pert.push_back({&eps_sys[static_cast<std::size_t>(w)].model, &eps_sys[static_cast<std::size_t>(w)].inputs, steps[w] * 1e-3});
  const core::SensitivityResult r = core::simulate_sensitivities(m, s.inputs, pert, s.t_out, tight(rt));
  ASSERT_TRUE(r.nominal.ok()) << r.nominal.message;
  const core::SimulationResult plain = core::simulate(m, s.inputs, s.t_out, tight(rt));
  ASSERT_TRUE(plain.ok());
  ASSERT_EQ(r.nominal.q.rows(), plain.q.rows());
  const double dq = (r.nominal.q - plain.q).cwiseAbs().maxCoeff();
  std::printf("nominal against a plain simulation: max |dq| %.3g\n", dq);
  EXPECT_LT(dq, 1e-6) << "the nominal trajectory within the tolerance of simulate()'s";
  EXPECT_EQ(r.grazing_events, 0);
  std::printf("events %zu, steps %ld, sensitivity right-hand sides %ld (state %ld)\n", r.nominal.events.size(), r.nominal.stats.steps,
              r.sensitivity_rhs_evals, r.nominal.stats.rhs_evals);
  for (int w = 0; w < 5; ++w) {
    const auto sw = static_cast<std::size_t>(w);
    const Perturbed up = perturb(m, s, w, steps[w]), dn = perturb(m, s, w, -steps[w]);
    const core::SimulationResult a = core::simulate(up.model, up.inputs, s.t_out, tight(rt));
    const core::SimulationResult b = core::simulate(dn.model, dn.inputs, s.t_out, tight(rt));
    ASSERT_TRUE(a.ok() && b.ok());
    ASSERT_EQ(a.events.size(), r.nominal.events.size()) << names[w];
    ASSERT_EQ(b.events.size(), r.nominal.events.size()) << names[w];
    for (std::size_t e = 0; e < a.events.size(); ++e) ASSERT_EQ(a.events[e].kind, b.events[e].kind) << names[w];
    const Eigen::VectorXd fd_ankle = (a.q.col(core::gait::kAnkleR) - b.q.col(core::gait::kAnkleR)) / (2 * steps[w]);
    const Eigen::VectorXd fd_px = (a.q.col(core::gait::kPelvisTx) - b.q.col(core::gait::kPelvisTx)) / (2 * steps[w]);
    const Eigen::VectorXd fd_fn = (a.contact_fn.rowwise().sum() - b.contact_fn.rowwise().sum()) / (2 * steps[w]);
    const Eigen::VectorXd se_ankle = r.derivative[sw].q.col(core::gait::kAnkleR);
    const Eigen::VectorXd se_px = r.derivative[sw].q.col(core::gait::kPelvisTx);
    const Eigen::VectorXd se_fn = r.derivative[sw].contact_fn.rowwise().sum();
    const double ea = (se_ankle - fd_ankle).norm() / fd_ankle.norm(), ep = (se_px - fd_px).norm() / fd_px.norm(),
                 ef = (se_fn - fd_fn).norm() / fd_fn.norm();
    std::printf("%-20s ankle %.3g (|d| %.3g)  pelvis x %.3g (|d| %.3g)  sum F_N %.3g (|d| %.3g)\n", names[w], ea, fd_ankle.norm(), ep,
                fd_px.norm(), ef, fd_fn.norm());
    EXPECT_LT(ea, 3e-3) << names[w];
    EXPECT_LT(ep, 3e-3) << names[w];
    EXPECT_LT(ef, 1e-2) << names[w];
  }
}

TEST(Sensitivity, AGrazingTouchDownGivesNoDerivativeAndACleanOneMatchesCentralDifferences) {
  // A pendulum (L 0.9 m, 2 kg bob) carrying a contact sphere (r 2 cm) swings from 0.5 rad over a floor
  // that the sphere's lowest point reaches by `dip` at the bottom of the swing. With dip 1e-9 m the
  // touch-down grazes (the sphere meets the floor almost tangentially: its vertical speed there is
  // about 7e-5 m/s, and a floor 1e-7 m higher moves the touch-down by about 1.5 ms), so the touch-down
  // time is no smooth function of the floor height: NaN and a grazing count (steps of at most 20 us
  // so that the integrator sees a contact of about 60 us). With dip 5 mm it is a clean crossing, and
  // d(angle)/d(floor) matches central differences of rtol 1e-8 simulations.
  for (double dip : {1e-9, 5e-3}) {
    const core::Model m = bob_over_floor(dip);
    core::SimulationInputs in = gaitid::test::free_inputs(m);
    in.q0(0) = 0.5;
    const std::vector<double> t = gaitid::test::linspace(0.0, 1.2, 61);
    const double eps = 1e-7;
    core::Model moved = m;
    moved.floor_height += eps;
    core::IntegratorOptions opt = tight(1e-8);
    if (dip < 1e-6) opt.max_step = 2e-5;
    const core::SensitivityResult s = core::simulate_sensitivities(m, in, {{&moved, &in, eps}}, t, opt);
    ASSERT_TRUE(s.nominal.ok()) << s.nominal.message;
    ASSERT_FALSE(s.nominal.events.empty()) << "the sphere must touch the floor";
    std::printf("dip %.0e m: %zu events, grazing %d\n", dip, s.nominal.events.size(), s.grazing_events);
    if (dip < 1e-6) {
      EXPECT_GT(s.grazing_events, 0);
      EXPECT_TRUE(std::isnan(s.derivative[0].q(static_cast<Eigen::Index>(t.size()) - 1, 0)));
      continue;
    }
    EXPECT_EQ(s.grazing_events, 0);
    const Eigen::VectorXd fd = floor_difference(m, in, t, s.nominal.events.size()), se = s.derivative[0].q.col(0);
    ASSERT_GT(fd.size(), 0);
    std::printf("d angle / d floor: |fd| %.4g, relative difference %.3g\n", fd.norm(), (se - fd).norm() / fd.norm());
    EXPECT_GT(fd.norm(), 1.0) << "the touch-down must move the swing";
    EXPECT_LT((se - fd).norm(), 3e-3 * fd.norm());
  }
}

TEST(Sensitivity, SimultaneousEventsOfCoincidentSpheresMatchCentralDifferences) {
  // Two spheres at the same point of the pendulum's bob (the clean 5 mm dip of the test above): every
  // root of one is a root of the other at the same instant, for the nominal and every perturbed floor,
  // so each root return carries two events, whose jumps the sensitivities must take together (the one
  // event time's derivative shared). d(angle)/d(floor) must match central differences of rtol 1e-8
  // simulations as closely as the single sphere's does, and differ from the single sphere's (the pair
  // pushes twice as hard).
  const std::vector<double> t = gaitid::test::linspace(0.0, 1.2, 61);
  Eigen::VectorXd single;
  for (int spheres : {1, 2}) {
    const core::Model m = bob_over_floor(5e-3, spheres);
    core::SimulationInputs in = gaitid::test::free_inputs(m);
    in.q0(0) = 0.5;
    const double eps = 1e-7;
    core::Model moved = m;
    moved.floor_height += eps;
    const core::SensitivityResult s = core::simulate_sensitivities(m, in, {{&moved, &in, eps}}, t, tight(1e-8));
    ASSERT_TRUE(s.nominal.ok()) << s.nominal.message;
    ASSERT_FALSE(s.nominal.events.empty());
    std::size_t shared = 0;  // events at the same instant as the one before
    for (std::size_t i = 1; i < s.nominal.events.size(); ++i) shared += s.nominal.events[i].t == s.nominal.events[i - 1].t;
    std::printf("%d sphere(s): %zu events, %zu at the instant of the one before, grazing %d\n", spheres, s.nominal.events.size(), shared,
                s.grazing_events);
    EXPECT_EQ(s.grazing_events, 0);
    if (spheres == 2) {
      EXPECT_EQ(2 * shared, s.nominal.events.size()) << "every event in pairs";
    }
    const Eigen::VectorXd fd = floor_difference(m, in, t, s.nominal.events.size()), se = s.derivative[0].q.col(0);
    ASSERT_GT(fd.size(), 0);
    std::printf("  d angle / d floor: |fd| %.4g, relative difference %.3g\n", fd.norm(), (se - fd).norm() / fd.norm());
    EXPECT_GT(fd.norm(), 1.0);
    EXPECT_LT((se - fd).norm(), 3e-3 * fd.norm());
    if (spheres == 1) {
      single = se;
    } else {
      EXPECT_GT((se - single).norm(), 0.05 * single.norm()) << "two spheres are not one";
    }
  }
}
