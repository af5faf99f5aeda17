// The driven-coordinate split: driving coordinates with the time functions of a free simulation
// must reproduce that simulation in the coordinates left free.
#include <gtest/gtest.h>

#include <cmath>

#include "gaitid/core/dynamics.hpp"
#include "gaitid/core/kinematics.hpp"
#include "gaitid/core/simulate.hpp"
#include "test_helpers.hpp"

using namespace gaitid::core;

namespace {
std::shared_ptr<QuinticHermite> trajectory_of(const SimulationResult& r, int j) {
  std::vector<double> x, xd, xdd;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    x.push_back(r.q(static_cast<Eigen::Index>(i), j));
    xd.push_back(r.qd(static_cast<Eigen::Index>(i), j));
    xdd.push_back(r.qdd(static_cast<Eigen::Index>(i), j));
  }
  return std::make_shared<QuinticHermite>(r.t, x, xd, xdd);
}

Model triple_pendulum_over_floor() {
  Model m = gaitid::test::pendulum_chain(3, 0.4, 1.0, 0.005);
  ContactSphere s;
  s.name = "tip";
  s.body = 2;
  s.center = Vec2(0, -0.4);
  s.radius = 0.03;
  s.params.law = ContactLaw::HuntCrossley;
  s.params.cN = 1e6;
  s.params.e = 0.7;
  s.params.cT = 1e6;
  s.params.mu_st = 0.6;
  s.params.mu_sl = 0.5;
  m.contacts.push_back(s);
  m.floor_height = -1.15;  // the tip (at -1.2 - r when hanging) swings into the floor
  return m;
}
}  // namespace

TEST(DrivenSplit, DrivingCoordinatesWithAFreeRunsTrajectoryReproducesIt) {
  Model m = triple_pendulum_over_floor();
  SimulationInputs in = gaitid::test::free_inputs(m);
  in.q0 << 0.9, -0.3, 0.2;
  in.qd0 << 0.0, 0.5, 0.0;
  IntegratorOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-11;
  const auto t = gaitid::test::linspace(0.0, 2.0, 4001);
  SimulationResult free_run = simulate(m, in, t, opt);
  ASSERT_TRUE(free_run.ok()) << free_run.message;
  ASSERT_GT(free_run.contact_fn.maxCoeff(), 1.0) << "the tip must hit the floor for this test to mean much";

  for (std::vector<int> drive : {std::vector<int>{0}, std::vector<int>{0, 2}, std::vector<int>{1}}) {
    SimulationInputs din = in;
    for (int j : drive) din.driven[static_cast<std::size_t>(j)] = trajectory_of(free_run, j);
    SimulationResult r = simulate(m, din, t, opt);
    ASSERT_TRUE(r.ok()) << r.message;
    const double err = (r.q - free_run.q).cwiseAbs().maxCoeff();
    EXPECT_LT(err, 2e-4) << "driving " << drive.size() << " coordinate(s)";
  }
}

TEST(DrivenSplit, AllDrivenNeedsNoActuationOnUnactuatedCoordinates) {
  // Driving every coordinate with the free run: inverse dynamics at each output, with the run's
  // own contact forces, must need (almost) no joint torque, since the free run had none.
  Model m = gaitid::test::pendulum_chain(3, 0.4, 1.0, 0.005);
  SimulationInputs in = gaitid::test::free_inputs(m);
  in.q0 << 0.9, -0.3, 0.2;
  IntegratorOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-11;
  const auto t = gaitid::test::linspace(0.0, 1.0, 1001);
  SimulationResult free_run = simulate(m, in, t, opt);
  ASSERT_TRUE(free_run.ok());
  SimulationInputs din = in;
  for (int j = 0; j < 3; ++j) din.driven[static_cast<std::size_t>(j)] = trajectory_of(free_run, j);
  SimulationResult all = simulate(m, din, t, opt);
  ASSERT_TRUE(all.ok());
  EXPECT_LT((all.q - free_run.q).cwiseAbs().maxCoeff(), 1e-12);
  Workspace ws(m);
  double worst = 0.0;
  for (std::size_t i = 0; i < t.size(); i += 37) {
    const Eigen::VectorXd q = all.q.row(static_cast<Eigen::Index>(i)).transpose();
    const Eigen::VectorXd qd = all.qd.row(static_cast<Eigen::Index>(i)).transpose();
    const Eigen::VectorXd qdd = all.qdd.row(static_cast<Eigen::Index>(i)).transpose();
    forward_kinematics(m, ws, q, qd);
    clear_external_forces(ws);
    worst = std::max(worst, inverse_dynamics(m, ws, qdd).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-6);
}
