// Pendulums against their hand-derived equations of motion, small-oscillation periods, and
// energy conservation / dissipation of the integrated motion.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <Eigen/Dense>

#include "gaitid/core/dynamics.hpp"
#include "gaitid/core/kinematics.hpp"
#include "gaitid/core/simulate.hpp"
#include "test_helpers.hpp"

using namespace gaitid::core;
using gaitid::test::pendulum_chain;

namespace {
Eigen::VectorXd accel(const Model& m, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  Workspace ws(m);
  forward_kinematics(m, ws, q, qd);
  clear_external_forces(ws);
  std::vector<bool> driven(static_cast<std::size_t>(m.nq()), false);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(m.nq());
  add_spring_forces(m, q, qd, tau);
  EXPECT_TRUE(forward_dynamics(m, ws, tau, driven, Eigen::VectorXd::Zero(m.nq())));
  return ws.qdd;
}
}  // namespace

TEST(SimplePendulum, AccelerationMatchesAnalytic) {
  const double L = 0.8, g = 9.81;
  Model m = pendulum_chain(1, L, 2.0);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 0; k < 50; ++k) {
    Eigen::VectorXd q(1), qd(1);
    q << u(rng);
    qd << u(rng);
    // theta measured from the downward vertical, counter-clockwise: theta'' = -(g/L) sin(theta).
    EXPECT_NEAR(accel(m, q, qd)(0), -(g / L) * std::sin(q(0)), 1e-12);
  }
}

TEST(DoublePendulum, AccelerationMatchesLagrangeEquations) {
  const double L = 1.0, m1 = 1.0, g = 9.81;
  Model m = pendulum_chain(2, L, m1);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  for (int k = 0; k < 50; ++k) {
    Eigen::VectorXd q(2), qd(2);
    q << u(rng), u(rng);
    qd << u(rng), u(rng);
    // Absolute angles th1 = q1, th2 = q1 + q2; equal point masses m and lengths L.
    const double t1 = q(0), t2 = q(0) + q(1), w1 = qd(0), w2 = qd(0) + qd(1);
    const double d = t1 - t2, m2 = m1;
    // (m1+m2) L a1 + m2 L a2 cos d = -m2 L w2^2 sin d - (m1+m2) g sin t1
    // L a1 cos d + L a2 = L w1^2 sin d - g sin t2
    Eigen::Matrix2d A;
    A << (m1 + m2) * L, m2 * L * std::cos(d), L * std::cos(d), L;
    Eigen::Vector2d b(-m2 * L * w2 * w2 * std::sin(d) - (m1 + m2) * g * std::sin(t1),
                      L * w1 * w1 * std::sin(d) - g * std::sin(t2));
    const Eigen::Vector2d a = A.lu().solve(b);
    const Eigen::VectorXd got = accel(m, q, qd);
    EXPECT_NEAR(got(0), a(0), 1e-10);
    EXPECT_NEAR(got(1), a(1) - a(0), 1e-10);
  }
}

TEST(CompoundPendulum, SmallOscillationPeriod) {
  // Rod-like body: mass 1.5 kg, centre 0.4 m below the pin, inertia 0.02 about its centre.
  const double mass = 1.5, dcm = 0.4, Ic = 0.02, g = 9.81;
  Model m = pendulum_chain(1, dcm, mass, Ic);
  SimulationInputs in = gaitid::test::free_inputs(m);
  in.q0(0) = 0.01;  // rad
  const double T = 2.0 * M_PI * std::sqrt((Ic + mass * dcm * dcm) / (mass * g * dcm));
  IntegratorOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  auto t = gaitid::test::linspace(0.0, 5.0 * T, 5001);
  SimulationResult r = simulate(m, in, t, opt);
  ASSERT_TRUE(r.ok()) << r.message;
  // Downward zero crossings of the angle, linearly interpolated.
  std::vector<double> crossings;
  for (std::size_t i = 1; i < r.t.size(); ++i) {
    const double a = r.q(static_cast<Eigen::Index>(i - 1), 0), b = r.q(static_cast<Eigen::Index>(i), 0);
    if (a > 0.0 && b <= 0.0) crossings.push_back(r.t[i - 1] + (r.t[i] - r.t[i - 1]) * a / (a - b));
  }
  ASSERT_GE(crossings.size(), 4u);
  const double period = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  // Amplitude 0.01 rad: the finite-amplitude correction is theta0^2/16 = 6e-6 relative.
  EXPECT_NEAR(period / T, 1.0, 2e-5);
}

TEST(DoublePendulum, EnergyConservedToIntegratorTolerance) {
  Model m = pendulum_chain(2, 1.0, 1.0, 0.01);
  SimulationInputs in = gaitid::test::free_inputs(m);
  in.q0 << 1.2, -0.7;
  in.qd0 << 0.5, 1.0;
  double previous_drift = 1e300;
  for (double rtol : {1e-6, 1e-8, 1e-10}) {
    IntegratorOptions opt;
    opt.rtol = rtol;
    opt.atol = rtol * 1e-2;
    SimulationResult r = simulate(m, in, gaitid::test::linspace(0, 5, 501), opt);
    ASSERT_TRUE(r.ok()) << r.message;
    const double E0 = r.energy(0);
    const double drift = (r.energy.array() - E0).abs().maxCoeff() / std::abs(E0);
    EXPECT_LT(drift, 2000.0 * rtol) << "rtol " << rtol;
    EXPECT_LT(drift, previous_drift) << "tightening the tolerance must reduce the drift";
    previous_drift = drift;
  }
}

TEST(DoublePendulum, EnergyNeverRisesWithJointDamping) {
  Model m = pendulum_chain(2, 1.0, 1.0, 0.01);
  for (int j = 0; j < 2; ++j) {
    JointSpring s;
    s.name = "damper" + std::to_string(j);
    s.coordinate = j;
    s.k = 5.0;
    s.c = 0.3;
    m.springs.push_back(s);
  }
  SimulationInputs in = gaitid::test::free_inputs(m);
  in.q0 << 1.2, -0.7;
  IntegratorOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  SimulationResult r = simulate(m, in, gaitid::test::linspace(0, 5, 1001), opt);
  ASSERT_TRUE(r.ok()) << r.message;
  for (Eigen::Index i = 1; i < r.energy.size(); ++i)
    EXPECT_LE(r.energy(i), r.energy(i - 1) + 1e-8 * std::abs(r.energy(0))) << "t=" << r.t[static_cast<std::size_t>(i)];
  EXPECT_LT(r.energy(r.energy.size() - 1), r.energy(0) - 0.1);  // it really dissipates
}
