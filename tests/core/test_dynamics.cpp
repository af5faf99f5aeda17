// Mass matrix, inverse dynamics and Jacobians of the 12-coordinate gait model checked against
// kinetic energy from body velocities, the forward dynamics' own inputs, and finite differences.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <memory>
#include <random>
#include <stdexcept>

#include "gaitid/core/dynamics.hpp"
#include "gaitid/core/gait_model.hpp"
#include "gaitid/core/kinematics.hpp"

using namespace gaitid::core;

namespace {
struct RandomState {
  Eigen::VectorXd q, qd;
};
RandomState random_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RandomState s{Eigen::VectorXd(12), Eigen::VectorXd(12)};
  for (int i = 0; i < 12; ++i) {
    s.q(i) = (i < 2 ? 0.5 : 0.8) * u(rng);
    s.qd(i) = 2.0 * u(rng);
  }
  return s;
}
Model gait_model() { return build_gait_model(Anthropometry{}, ContactParams{}, ContactParams{}); }
}  // namespace

TEST(GaitModel, HasNineMassiveBodiesAndTwelveCoordinates) {
  Model m = gait_model();
  EXPECT_EQ(m.nq(), 12);
  int massive = 0;
  for (const auto& b : m.bodies) massive += b.mass > 0.0;
  EXPECT_EQ(massive, 9);
  // Winter fractions: 0.678 + 2 (0.100 + 0.0465 + 0.0130 + 0.0015) = 1.0
  EXPECT_NEAR(m.total_mass(), 72.6, 1e-9);
  EXPECT_EQ(m.contacts.size(), 6u);
}

TEST(MassMatrix, QuadraticFormIsKineticEnergy) {
  Model m = gait_model();
  Workspace ws(m);
  std::mt19937 rng(3);
  for (int k = 0; k < 100; ++k) {
    RandomState s = random_state(rng);
    forward_kinematics(m, ws, s.q, s.qd);
    const Eigen::MatrixXd& M = mass_matrix(m, ws);
    const double T = kinetic_energy(m, ws);
    EXPECT_NEAR(0.5 * s.qd.dot(M * s.qd), T, 1e-10 * T);
    EXPECT_LT((M - M.transpose()).norm(), 1e-12);
  }
}

TEST(MassMatrix, EqualsSumOfJacobianProducts) {
  Model m = gait_model();
  Workspace ws(m);
  std::mt19937 rng(4);
  RandomState s = random_state(rng);
  forward_kinematics(m, ws, s.q);
  Eigen::MatrixXd ref = Eigen::MatrixXd::Zero(12, 12);
  Eigen::MatrixXd J(2, 12);
  Eigen::RowVectorXd Jw(12);
  for (int b = 0; b < m.nq(); ++b) {
    const Body& body = m.bodies[static_cast<std::size_t>(b)];
    point_jacobian(m, ws, b, body.com, J);
    angle_jacobian(m, b, Jw);
    ref += body.mass * J.transpose() * J + body.inertia * Jw.transpose() * Jw;
  }
  EXPECT_LT((mass_matrix(m, ws) - ref).norm(), 1e-10 * ref.norm());
}

TEST(PointJacobian, MatchesCentralFiniteDifferences) {
  Model m = gait_model();
  Workspace ws(m), wsp(m), wsm(m);
  std::mt19937 rng(5);
  RandomState s = random_state(rng);
  const Vec2 p_B(0.05, -0.03);
  const int body = m.body("toes_r");
  forward_kinematics(m, ws, s.q);
  Eigen::MatrixXd J(2, 12), Jfd(2, 12);
  point_jacobian(m, ws, body, p_B, J);
  const double h = 1e-6;
  for (int j = 0; j < 12; ++j) {
    Eigen::VectorXd qp = s.q, qm = s.q;
    qp(j) += h;
    qm(j) -= h;
    forward_kinematics(m, wsp, qp);
    forward_kinematics(m, wsm, qm);
    Jfd.col(j) = (point_position(wsp, body, p_B) - point_position(wsm, body, p_B)) / (2 * h);
  }
  EXPECT_LT((J - Jfd).norm(), 1e-8);
  EXPECT_GT((J - Jfd).norm(), 0.0) << "analytic and numeric Jacobians should differ by rounding";
  // The velocity of the point is J qd.
  forward_kinematics(m, ws, s.q, s.qd);
  EXPECT_LT((point_velocity(ws, body, p_B) - J * s.qd).norm(), 1e-12);
}

TEST(InverseDynamics, UndoesForwardDynamicsWithExternalForces) {
  Model m = gait_model();
  Workspace ws(m);
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<bool> all_free(12, false);
  for (int k = 0; k < 100; ++k) {
    RandomState s = random_state(rng);
    Eigen::VectorXd tau(12);
    for (int i = 0; i < 12; ++i) tau(i) = 50.0 * u(rng);
    forward_kinematics(m, ws, s.q, s.qd);
    clear_external_forces(ws);
    const Vec2 p = point_position(ws, m.body("foot_r"), Vec2(0.1, -0.05));
    add_point_force(ws, m.body("foot_r"), p, Vec2(100.0 * u(rng), 700.0));
    ASSERT_TRUE(forward_dynamics(m, ws, tau, all_free, Eigen::VectorXd::Zero(12)));
    const Eigen::VectorXd qdd = ws.qdd;
    const Eigen::VectorXd& back = inverse_dynamics(m, ws, qdd);
    EXPECT_LT((back - tau).norm(), 1e-8 * (1.0 + tau.norm()));
  }
}

TEST(InverseDynamics, ExternalForceEntersAsJacobianTranspose) {
  Model m = gait_model();
  Workspace ws(m);
  std::mt19937 rng(7);
  RandomState s = random_state(rng);
  const int foot = m.body("foot_l");
  const Vec2 p_B(0.12, -0.04), F(30.0, 650.0);
  forward_kinematics(m, ws, s.q, s.qd);
  clear_external_forces(ws);
  const Eigen::VectorXd qdd = Eigen::VectorXd::Random(12);
  const Eigen::VectorXd tau0 = inverse_dynamics(m, ws, qdd);
  add_point_force(ws, foot, point_position(ws, foot, p_B), F);
  const Eigen::VectorXd tau1 = inverse_dynamics(m, ws, qdd);
  Eigen::MatrixXd J(2, 12);
  point_jacobian(m, ws, foot, p_B, J);
  EXPECT_LT((tau0 - tau1 - J.transpose() * F).norm(), 1e-9 * F.norm());
}

TEST(DrivenSplit, FreeAccelerationsSatisfyTheFullEquations) {
  // With some coordinates driven, (qdd_free, qdd_driven) must satisfy the free rows of
  // M qdd + h = tau, and the driven rows give the actuation needed to follow the drive. Splits: the
  // source's (pelvis free), the orthosis fits' (pelvis and both legs driven but the stance ankle and
  // toes: the free rows see only the stance foot's subtree and its ancestors' motion), one stance
  // ankle alone, and random ones; external point forces on random bodies, inside and outside the
  // free subtrees, the same split kept for several states and changed between them.
  Model m = gait_model();
  Workspace ws(m);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::bernoulli_distribution coin(0.5);
  std::uniform_int_distribution<int> body(0, 11);
  std::vector<std::vector<bool>> splits(3, std::vector<bool>(12, true));
  for (int i = 0; i < 12; ++i) splits[0][static_cast<std::size_t>(i)] = false;
  for (int i : {3, 4, 5, 8, 9, 10}) splits[0][static_cast<std::size_t>(i)] = true;
  splits[1][6] = splits[1][7] = false;
  splits[2][6] = false;
  for (int k = 0; k < 4; ++k) {
    std::vector<bool> d(12);
    for (int i = 0; i < 12; ++i) d[static_cast<std::size_t>(i)] = coin(rng);
    d[6] = false;
    splits.push_back(d);
  }
  for (int k = 0; k < 70; ++k) {
    const std::vector<bool>& driven = splits[static_cast<std::size_t>(k / 10)];
    RandomState s = random_state(rng);
    Eigen::VectorXd tau(12), qdd_d(12);
    for (int i = 0; i < 12; ++i) { tau(i) = 20.0 * u(rng); qdd_d(i) = 5.0 * u(rng); }
    forward_kinematics(m, ws, s.q, s.qd);
    clear_external_forces(ws);
    for (int f = 0; f < 3; ++f) add_point_force(ws, body(rng), Vec2(u(rng), u(rng)), Vec2(100.0 * u(rng), 300.0 * u(rng)));
    ASSERT_TRUE(forward_dynamics(m, ws, tau, driven, qdd_d));
    const Eigen::VectorXd qdd = ws.qdd, tau_free_rows = ws.tau;
    // The free rows' bias is the full inverse dynamics' there, bit for bit (the same operations on the
    // bodies those rows see).
    Eigen::VectorXd qdd0 = qdd_d;
    for (int i = 0; i < 12; ++i)
      if (!driven[static_cast<std::size_t>(i)]) qdd0(i) = 0.0;
    const Eigen::VectorXd full = inverse_dynamics(m, ws, qdd0);
    for (int i = 0; i < 12; ++i)
      if (!driven[static_cast<std::size_t>(i)]) { EXPECT_EQ(tau_free_rows(i), full(i)) << "coordinate " << i; }
    for (int i = 0; i < 12; ++i)
      if (driven[static_cast<std::size_t>(i)]) { EXPECT_EQ(qdd(i), qdd_d(i)); }
    // Independent check: full M and bias h from the mass matrix and a zero-acceleration RNEA.
    const Eigen::MatrixXd M = mass_matrix(m, ws);
    const Eigen::VectorXd h = inverse_dynamics(m, ws, Eigen::VectorXd::Zero(12));
    const Eigen::VectorXd residual = M * qdd + h - tau;
    for (int i = 0; i < 12; ++i)
      if (!driven[static_cast<std::size_t>(i)]) { EXPECT_NEAR(residual(i), 0.0, 1e-8); }
  }
}

TEST(FreeBlockFactorisation, MatchesDenseLDLTOfTheFreeBlock) {
  // The tree-sparse L^T D L of M_ff against Eigen's dense LDLT of the same block, several splits.
  Model m = gait_model();
  Workspace ws(m);
  std::mt19937 rng(12);
  std::bernoulli_distribution coin(0.5);
  std::vector<std::vector<bool>> splits{std::vector<bool>(12, false), std::vector<bool>(12, false)};
  for (int i : {3, 4, 5, 8, 9, 10}) splits[1][static_cast<std::size_t>(i)] = true;  // the source's split
  for (int k = 0; k < 6; ++k) {
    std::vector<bool> d(12);
    for (int i = 0; i < 12; ++i) d[static_cast<std::size_t>(i)] = coin(rng);
    d[0] = false;  // keep at least one coordinate free
    splits.push_back(d);
  }
  std::normal_distribution<double> N(0.0, 1.0);
  for (const auto& driven : splits)
    for (int k = 0; k < 20; ++k) {
      RandomState s = random_state(rng);
      forward_kinematics(m, ws, s.q, s.qd);
      const Eigen::MatrixXd M = mass_matrix(m, ws);
      ASSERT_TRUE(factor_free_mass_matrix(m, ws, driven));
      std::vector<int> fr;
      for (int i = 0; i < 12; ++i)
        if (!driven[static_cast<std::size_t>(i)]) fr.push_back(i);
      const int nf = static_cast<int>(fr.size());
      ASSERT_EQ(ws.nf, nf);
      Eigen::MatrixXd Mff(nf, nf);
      for (int a = 0; a < nf; ++a)
        for (int b = 0; b < nf; ++b) Mff(a, b) = M(fr[static_cast<std::size_t>(a)], fr[static_cast<std::size_t>(b)]);
      Eigen::VectorXd b(nf);
      for (int a = 0; a < nf; ++a) b(a) = N(rng);
      const Eigen::VectorXd ref = Mff.ldlt().solve(b);
      Eigen::VectorXd x = b;
      solve_free_block(ws, x.data());
      EXPECT_LT((x - ref).norm(), 1e-9 * ref.norm());
      EXPECT_LT((Mff * x - b).norm(), 1e-9 * b.norm());
    }
}

TEST(ForwardKinematics, ReusedSinesEqualAFreshWorkspace) {
  // The per-coordinate sine cache: a workspace that has seen other states (some coordinates
  // unchanged between calls) gives exactly what a fresh one gives.
  Model m = gait_model();
  Workspace reused(m);
  std::mt19937 rng(13);
  std::bernoulli_distribution coin(0.3);
  RandomState s = random_state(rng);
  for (int k = 0; k < 50; ++k) {
    RandomState n = random_state(rng);
    for (int i = 0; i < 12; ++i)
      if (coin(rng)) s.q(i) = n.q(i);  // change some coordinates only
    forward_kinematics(m, reused, s.q, s.qd);
    Workspace fresh(m);
    forward_kinematics(m, fresh, s.q, s.qd);
    for (int i = 0; i < 12; ++i) {
      const auto si = static_cast<std::size_t>(i);
      EXPECT_EQ(reused.cos_theta[si], fresh.cos_theta[si]);
      EXPECT_EQ(reused.sin_theta[si], fresh.sin_theta[si]);
      EXPECT_EQ(reused.p_WB[si], fresh.p_WB[si]);
      EXPECT_EQ(reused.V[si], fresh.V[si]);
      EXPECT_NEAR(reused.cos_theta[si], std::cos(reused.theta[si]), 1e-14);
      EXPECT_NEAR(reused.sin_theta[si], std::sin(reused.theta[si]), 1e-14);
    }
  }
}

TEST(ForwardKinematics, FlaggedBodiesEqualTheFullStagesAndTheOthersKeepTheirPoses) {
  // The right-hand side's partial stages: a set closed under parents (the stance leg from the pelvis
  // down) gives those bodies bit for bit what the full stages give, wherever the others stood, and
  // leaves the others' poses and twists as they were.
  Model m = gait_model();
  std::vector<char> flags(static_cast<std::size_t>(m.nq()), 0);
  for (const char* b : {"toes_r", "foot_r", "shank_r", "thigh_r", "pelvis"}) {
    const int i = m.body(b);
    for (int k = i; k >= 0; k = m.bodies[static_cast<std::size_t>(k)].parent) flags[static_cast<std::size_t>(k)] = 1;
  }
  const int left_foot = m.body("foot_l");
  ASSERT_EQ(flags[static_cast<std::size_t>(left_foot)], 0);
  std::mt19937 rng(29);
  for (int k = 0; k < 20; ++k) {
    const RandomState before = random_state(rng), s = random_state(rng);
    Workspace partial(m), full(m);
    forward_kinematics(m, partial, before.q, before.qd);
    const Vec2 left_before = partial.p_WB[static_cast<std::size_t>(left_foot)];
    const Vec3 left_twist = partial.V[static_cast<std::size_t>(left_foot)];
    forward_kinematics(m, partial, s.q, flags);
    body_velocities(m, partial, s.qd, flags);
    forward_kinematics(m, full, s.q, s.qd);
    for (int i = 0; i < m.nq(); ++i) {
      const auto si = static_cast<std::size_t>(i);
      if (!flags[si]) continue;
      EXPECT_EQ(partial.cos_theta[si], full.cos_theta[si]) << m.bodies[si].name;
      EXPECT_EQ(partial.sin_theta[si], full.sin_theta[si]);
      EXPECT_EQ(partial.p_WB[si], full.p_WB[si]);
      EXPECT_EQ(partial.S[si], full.S[si]);
      EXPECT_EQ(partial.V[si], full.V[si]);
    }
    EXPECT_EQ(partial.p_WB[static_cast<std::size_t>(left_foot)], left_before);
    EXPECT_EQ(partial.V[static_cast<std::size_t>(left_foot)], left_twist);
    EXPECT_NE(full.p_WB[static_cast<std::size_t>(left_foot)], left_before) << "the states differ there";
  }
  EXPECT_THROW(forward_kinematics(m, *std::make_unique<Workspace>(m), Eigen::VectorXd::Zero(m.nq()), std::vector<char>(3, 1)),
               std::invalid_argument);
}

