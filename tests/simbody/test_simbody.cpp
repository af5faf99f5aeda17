// Cross-check of gaitid's planar kernel against an independent Simbody model of the same
// 12-coordinate gait model (simbody_gait.cpp builds it from the anthropometry).
//
// (a) mass matrix: Simbody calcM.
// (b) all 12 coordinates free, gravity only: Simbody's own forward dynamics (realize(Acceleration)).
// (c) the source's split (lumbar, hip_r, knee_r, hip_l, knee_l, ankle_l driven with random qdd):
//     Simbody has no "prescribed udot" without a Motion, so the free block is solved here from
//     Simbody's M (calcM) and its inverse-dynamics residual (calcResidualForceIgnoringConstraints,
//     gravity and DiscreteForces included) with the driven accelerations known:
//     M_ff udot_f = -r_f(udot_d, 0).
// (d) random joint torques + an external point force on a foot: both (b)'s and (c)'s methods,
//     forces applied through Force::DiscreteForces.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "gaitid/core/dynamics.hpp"
#include "gaitid/core/gait_model.hpp"
#include "gaitid/core/kinematics.hpp"
#include "simbody_gait.hpp"

namespace {

using namespace gaitid::core;
namespace g = gaitid::core::gait;
using gaitid::simbody_ref::SimbodyGait;

constexpr int kStates = 200;
constexpr double kTol = 1e-9;

double rel(const Eigen::MatrixXd& ours, const Eigen::MatrixXd& ref) { return (ours - ref).norm() / ref.norm(); }

struct Fixture {
  Anthropometry anth;
  Model model = build_gait_model(anth, ContactParams{}, ContactParams{});
  Workspace ws{model};
  SimbodyGait sb{anth};
  std::mt19937 rng{20240611u};

  void random_state(Eigen::VectorXd& q, Eigen::VectorXd& qd) {
    auto U = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    q.resize(g::kNumCoords);
    qd.resize(g::kNumCoords);
    q << U(-1, 1), U(0.8, 1.0), U(-0.4, 0.4), U(-0.4, 0.4),
         U(-0.6, 0.9), U(-1.3, 0.0), U(-0.6, 0.4), U(-0.3, 0.7),
         U(-0.6, 0.9), U(-1.3, 0.0), U(-0.6, 0.4), U(-0.3, 0.7);
    for (int i = 0; i < g::kNumCoords; ++i) qd(i) = i < 2 ? U(-2, 2) : U(-6, 6);
  }
};

std::vector<bool> source_split() {
  std::vector<bool> d(g::kNumCoords, false);
  for (int c : {g::kLumbar, g::kHipR, g::kKneeR, g::kHipL, g::kKneeL, g::kAnkleL}) d[static_cast<std::size_t>(c)] = true;
  return d;
}

TEST(Simbody, ModelSizesAgree) {
  Fixture f;
  EXPECT_EQ(f.model.nq(), g::kNumCoords);
  EXPECT_EQ(f.sb.state.getNQ(), g::kNumCoords);
  EXPECT_EQ(f.sb.state.getNU(), g::kNumCoords);
  // Total mass: sum of body masses in Simbody vs gaitid.
  f.sb.system.realize(f.sb.state, SimTK::Stage::Position);
  EXPECT_NEAR(f.sb.matter.calcSystemMass(f.sb.state), f.model.total_mass(), 1e-12);
}

TEST(Simbody, MassMatrixAndFreeAccelerationsGravityOnly) {
  Fixture f;
  const std::vector<bool> none(g::kNumCoords, false);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(g::kNumCoords);
  double worst_M = 0, worst_free = 0, worst_com = 0;
  for (int k = 0; k < kStates; ++k) {
    Eigen::VectorXd q, qd;
    f.random_state(q, qd);
    forward_kinematics(f.model, f.ws, q, qd);
    clear_external_forces(f.ws);
    const Eigen::MatrixXd M = mass_matrix(f.model, f.ws);
    ASSERT_TRUE(forward_dynamics(f.model, f.ws, zero, none, zero));
    const Eigen::VectorXd qdd = f.ws.qdd;

    f.sb.set_state(q, qd);
    f.sb.set_mobility_forces(zero);
    f.sb.clear_body_forces();
    const Eigen::MatrixXd Ms = f.sb.mass_matrix();
    const Eigen::VectorXd qdd_s = f.sb.free_accelerations();
    // Whole-body centre of mass as a check of the inertial data independent of dynamics.
    const SimTK::Vec3 com = f.sb.matter.calcSystemMassCenterLocationInGround(f.sb.state);
    const Vec2 com_g = center_of_mass(f.model, f.ws);
    worst_com = std::max(worst_com, std::hypot(com[0] - com_g.x(), com[1] - com_g.y()));

    const double eM = rel(M, Ms), eA = rel(qdd, qdd_s);
    worst_M = std::max(worst_M, eM);
    worst_free = std::max(worst_free, eA);
    ASSERT_LT(eM, kTol) << "state " << k << "\nours\n" << M << "\nsimbody\n" << Ms;
    ASSERT_LT(eA, kTol) << "state " << k << "\nours " << qdd.transpose() << "\nsimbody " << qdd_s.transpose();
  }
  EXPECT_LT(worst_com, 1e-12);
  std::printf("[simbody] %d states: worst relative error  mass matrix %.3e  free qdd (gravity only) %.3e  "
              "(com distance %.3e m)\n", kStates, worst_M, worst_free, worst_com);
}

TEST(Simbody, SourceSplitGravityOnly) {
  Fixture f;
  const std::vector<bool> drv = source_split();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(g::kNumCoords);
  std::uniform_real_distribution<double> acc(-30, 30);
  double worst = 0, worst_selfcheck = 0;
  for (int k = 0; k < kStates; ++k) {
    Eigen::VectorXd q, qd, qdd_d(g::kNumCoords);
    f.random_state(q, qd);
    for (int i = 0; i < g::kNumCoords; ++i) qdd_d(i) = drv[static_cast<std::size_t>(i)] ? acc(f.rng) : 1e300;  // free entries must be ignored
    forward_kinematics(f.model, f.ws, q, qd);
    clear_external_forces(f.ws);
    ASSERT_TRUE(forward_dynamics(f.model, f.ws, zero, drv, qdd_d));
    const Eigen::VectorXd qdd = f.ws.qdd;

    f.sb.set_state(q, qd);
    f.sb.set_mobility_forces(zero);
    f.sb.clear_body_forces();
    const Eigen::VectorXd qdd_s = f.sb.split_accelerations(drv, qdd_d);
    const double e = rel(qdd, qdd_s);
    worst = std::max(worst, e);
    ASSERT_LT(e, kTol) << "state " << k << "\nours " << qdd.transpose() << "\nsimbody " << qdd_s.transpose();
    for (int i = 0; i < g::kNumCoords; ++i) {
      if (drv[static_cast<std::size_t>(i)]) {
        ASSERT_EQ(qdd(i), qdd_d(i));
      }
    }
    // Self-check of the Simbody-side method: with nothing driven it must reproduce Simbody's ABA.
    const Eigen::VectorXd a_split = f.sb.split_accelerations(std::vector<bool>(g::kNumCoords, false), zero);
    const Eigen::VectorXd a_aba = f.sb.free_accelerations();
    worst_selfcheck = std::max(worst_selfcheck, rel(a_split, a_aba));
  }
  EXPECT_LT(worst_selfcheck, kTol);
  std::printf("[simbody] %d states: worst relative error  split qdd (gravity only) %.3e  "
              "(Simbody M/residual vs Simbody ABA %.3e)\n", kStates, worst, worst_selfcheck);
}

TEST(Simbody, TorquesAndFootPointForce) {
  Fixture f;
  const std::vector<bool> drv = source_split();
  const std::vector<bool> none(g::kNumCoords, false);
  std::uniform_real_distribution<double> T(-80, 80), Fx(-300, 300), Fy(0, 900), acc(-30, 30), sx(-0.06, 0.2);
  const int foot_r = f.model.body("foot_r"), foot_l = f.model.body("foot_l");
  double worst_free = 0, worst_split = 0;
  for (int k = 0; k < kStates; ++k) {
    Eigen::VectorXd q, qd, tau(g::kNumCoords), qdd_d(g::kNumCoords);
    f.random_state(q, qd);
    for (int i = 0; i < g::kNumCoords; ++i) {
      tau(i) = i < 3 ? 0.2 * T(f.rng) : T(f.rng);  // pelvis residual forces too (N, N, N m)
      qdd_d(i) = drv[static_cast<std::size_t>(i)] ? acc(f.rng) : 0.0;
    }
    const bool right = k % 2 == 0;
    const int foot_body = right ? foot_r : foot_l;
    const int foot_coord = right ? g::kAnkleR : g::kAnkleL;
    const Vec2 p_B(sx(f.rng), -0.043);  // a point on the sole, foot frame
    const Vec2 F(Fx(f.rng), Fy(f.rng));

    forward_kinematics(f.model, f.ws, q, qd);
    clear_external_forces(f.ws);
    add_point_force(f.ws, foot_body, point_position(f.ws, foot_body, p_B), F);
    ASSERT_TRUE(forward_dynamics(f.model, f.ws, tau, none, qdd_d));
    const Eigen::VectorXd qdd_free = f.ws.qdd;
    ASSERT_TRUE(forward_dynamics(f.model, f.ws, tau, drv, qdd_d));
    const Eigen::VectorXd qdd_split = f.ws.qdd;

    // Simbody: the same world point, found from Simbody's own kinematics of the foot frame.
    f.sb.set_state(q, qd);
    f.sb.set_mobility_forces(tau);
    f.sb.clear_body_forces();
    f.sb.system.realize(f.sb.state, SimTK::Stage::Position);
    const SimTK::Vec3 pW = f.sb.mob[static_cast<std::size_t>(foot_coord)].findStationLocationInGround(
        f.sb.state, SimTK::Vec3(p_B.x(), p_B.y(), 0));
    f.sb.add_point_force(foot_coord, Vec2(pW[0], pW[1]), F);
    const Eigen::VectorXd s_free = f.sb.free_accelerations();
    const Eigen::VectorXd s_split = f.sb.split_accelerations(drv, qdd_d);

    const double ef = rel(qdd_free, s_free), es = rel(qdd_split, s_split);
    worst_free = std::max(worst_free, ef);
    worst_split = std::max(worst_split, es);
    ASSERT_LT(ef, kTol) << "state " << k << "\nours " << qdd_free.transpose() << "\nsimbody " << s_free.transpose();
    ASSERT_LT(es, kTol) << "state " << k << "\nours " << qdd_split.transpose() << "\nsimbody " << s_split.transpose();
  }
  std::printf("[simbody] %d states: worst relative error with torques + foot force  free qdd %.3e  split qdd %.3e\n",
              kStates, worst_free, worst_split);
}

// Inverse dynamics: gaitid's RNEA against Simbody's residual, same torques and forces.
TEST(Simbody, InverseDynamicsResidual) {
  Fixture f;
  std::uniform_real_distribution<double> acc(-30, 30);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(g::kNumCoords);
  double worst = 0;
  for (int k = 0; k < kStates; ++k) {
    Eigen::VectorXd q, qd, qdd(g::kNumCoords);
    f.random_state(q, qd);
    for (int i = 0; i < g::kNumCoords; ++i) qdd(i) = acc(f.rng);
    forward_kinematics(f.model, f.ws, q, qd);
    clear_external_forces(f.ws);
    const Eigen::VectorXd tau = inverse_dynamics(f.model, f.ws, qdd);
    f.sb.set_state(q, qd);
    f.sb.set_mobility_forces(zero);
    f.sb.clear_body_forces();
    const Eigen::VectorXd r = f.sb.residual(qdd);
    const double e = rel(tau, r);
    worst = std::max(worst, e);
    ASSERT_LT(e, kTol);
  }
  std::printf("[simbody] %d states: worst relative error inverse dynamics %.3e\n", kStates, worst);
}

}  // namespace
