// The driven-coordinate split: driving coordinates with the time functions of a free simulation
// must reproduce that simulation in the coordinates left free.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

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

/// A 3 cm Hunt-Crossley sphere with stick-slip friction on `body` at `center` (body frame).
ContactSphere tip_sphere(const std::string& name, int body, const Vec2& center) {
  ContactSphere s;
  s.name = name;
  s.body = body;
  s.center = center;
  s.radius = 0.03;
  s.params.law = ContactLaw::HuntCrossley;
  s.params.cN = 1e6;
  s.params.e = 0.7;
  s.params.cT = 1e6;
  s.params.mu_st = 0.6;
  s.params.mu_sl = 0.5;
  return s;
}

Model triple_pendulum_over_floor() {
  Model m = gaitid::test::pendulum_chain(3, 0.4, 1.0, 0.005);
  m.contacts.push_back(tip_sphere("tip", 2, Vec2(0, -0.4)));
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

namespace {
/// A driven hub (revolute at the origin) with two pendulum links: link A free, link B driven,
/// B's tip swinging into the floor with a contact sphere on it.
Model hub_with_two_links() {
  Model m;
  Body hub;
  hub.name = "hub";
  hub.coordinate = "q_hub";
  hub.mass = 2.0;
  hub.com = Vec2(0.0, -0.1);
  hub.inertia = 0.05;
  Body a;
  a.name = "link_a";
  a.coordinate = "q_a";
  a.parent = 0;
  a.p_PJ = Vec2(0.1, 0.0);
  a.mass = 1.0;
  a.com = Vec2(0.0, -0.4);
  a.inertia = 0.01;
  Body b = a;
  b.name = "link_b";
  b.coordinate = "q_b";
  b.p_PJ = Vec2(-0.1, 0.0);
  m.bodies = {hub, a, b};
  m.contacts.push_back(tip_sphere("tip_b", 2, Vec2(0.0, -0.8)));
  m.floor_height = -0.82;  // link B's tip (its lowest point 0.83 m below the hub) presses 1 cm into it
  return m;
}
}  // namespace

TEST(DrivenSplit, AContactOnABodyWithNoFreeJointAboveItMovesNoFreeCoordinate) {
  // The rule StanceModel prunes the other foot's spheres by, against the simulation it stands for: a
  // point force enters the generalized forces of its body's joint and its ancestors' only, so with the
  // hub and link B driven, B's contact must leave link A's motion as it is without it; with the hub
  // free, the contact pushes the hub and through it link A.
  const Model with = hub_with_two_links();
  Model without = with;
  without.contacts.clear();
  EXPECT_FALSE(force_moves_free_coordinate(with, 2, {false, true, false}));
  EXPECT_TRUE(force_moves_free_coordinate(with, 1, {false, true, false}));
  EXPECT_TRUE(force_moves_free_coordinate(with, 2, {true, true, false}));
  EXPECT_TRUE(force_moves_free_coordinate(with, 2, {false, false, true}));
  EXPECT_FALSE(force_moves_free_coordinate(with, 0, {false, true, true}));
  EXPECT_THROW(force_moves_free_coordinate(with, 3, {false, true, false}), std::invalid_argument);
  EXPECT_THROW(force_moves_free_coordinate(with, 1, {false, true}), std::invalid_argument);

  IntegratorOptions opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-11;
  const auto t = gaitid::test::linspace(0.0, 1.0, 501);
  auto run = [&](const Model& m, bool hub_free) {
    SimulationInputs in = gaitid::test::free_inputs(m);
    if (!hub_free) in.driven[0] = std::make_shared<FourierFunction>(1.0, 0.0, std::vector<double>{0.0}, std::vector<double>{0.3});
    in.driven[2] = std::make_shared<FourierFunction>(1.0, 0.1, std::vector<double>{0.0}, std::vector<double>{0.4});
    in.q0(1) = 0.5;
    SimulationResult r = simulate(m, in, t, opt);
    EXPECT_TRUE(r.ok()) << r.message;
    return r;
  };
  const SimulationResult a = run(with, false), b = run(without, false);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_GT(a.contact_fn.col(0).maxCoeff(), 50.0) << "link B's tip must press into the floor for the test to mean much";
  EXPECT_GT(a.events.size(), 0u);
  EXPECT_LT((a.q.col(1) - b.q.col(1)).cwiseAbs().maxCoeff(), 1e-8) << "link A with and without B's contact";
  const SimulationResult c = run(with, true), d = run(without, true);
  ASSERT_TRUE(c.ok() && d.ok());
  EXPECT_GT((c.q.col(1) - d.q.col(1)).cwiseAbs().maxCoeff(), 1e-3) << "with the hub free, B's contact moves link A";
}
