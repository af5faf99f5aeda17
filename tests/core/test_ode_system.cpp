// OdeSystem's stage cache, its Jacobian and the stance end state against independent references:
// a fresh system, central differences, a tight-tolerance run and CVODES' own dense path.
#include <gtest/gtest.h>
#include <algorithm>
#include <cstdio>
#include <vector>

#include "gait_scenarios.hpp"

using namespace gaitid::bench;

namespace {
const core::Model& gait() {
  static const core::Model m = core::build_gait_model(core::Anthropometry{}, core::ContactParams{}, core::ContactParams{});
  return m;
}
}  // namespace

TEST(OdeSystemCache, CachedStagesGiveWhatAFreshSystemGives) {
  // A sequence that hits each cache level (same state; new velocities only; new deflections only;
  // new positions) must give bit for bit what a system that never saw the earlier states gives.
  const core::Model& m = gait();
  for (bool all_free : {false, true}) {
    const RhsScenario s = double_support(m, true, all_free);
    core::OdeSystem sys(m, s.inputs);
    const Eigen::VectorXd y0 = prepare(sys, s);
    const int nf = sys.n_free(), n = sys.size();
    std::vector<Eigen::VectorXd> seq{y0, y0, y0, y0, y0, y0};
    seq[2].segment(nf, nf).array() += 1e-3;   // velocities only
    seq[3] = seq[2];
    seq[3].tail(n - 2 * nf).array() *= 1.5;  // deflections only
    seq[4](0) += 1e-4;                        // a position
    for (std::size_t k = 0; k < seq.size(); ++k) {
      Eigen::VectorXd f(n), f_ref(n);
      ASSERT_EQ(sys.rhs(s.t, seq[k], f), 0);
      core::OdeSystem fresh(m, s.inputs);
      fresh.contact_states() = sys.contact_states();
      ASSERT_EQ(fresh.rhs(s.t, seq[k], f_ref), 0);
      EXPECT_EQ(f, f_ref) << "step " << k << (all_free ? " all free" : " source split");
      EXPECT_EQ(sys.qdd(), fresh.qdd());
    }
  }
}

TEST(OdeSystemJacobian, MatchesCentralDifferencesButIsNotThem) {
  // The integrator's Jacobian (exact kinematic and deflection blocks, forward differences for the
  // rest) against central differences of the right-hand side, six spheres sticking.
  const core::Model& m = gait();
  const RhsScenario s = double_support(m, true, false);
  core::OdeSystem sys(m, s.inputs);
  const Eigen::VectorXd y0 = prepare(sys, s);
  const int n = sys.size(), nf = sys.n_free();
  Eigen::MatrixXd J(n, n), Jc(n, n);
  ASSERT_EQ(sys.jacobian(s.t, y0, J), 0);
  for (int j = 0; j < n; ++j) {
    const double h = j < 2 * nf ? 1e-6 * std::max(std::abs(y0(j)), 0.1) : 1e-9;
    Eigen::VectorXd yp = y0, ym = y0, fp(n), fm(n);
    yp(j) += h;
    ym(j) -= h;
    ASSERT_EQ(sys.rhs(s.t, yp, fp), 0);
    ASSERT_EQ(sys.rhs(s.t, ym, fm), 0);
    Jc.col(j) = (fp - fm) / (2 * h);
  }
  // Per column: truncation error of the forward differences relative to the column, plus their
  // rounding error (eps |f| / h) in columns the right-hand side hardly depends on (pelvis x).
  for (int j = 0; j < n; ++j) {
    const double tol = 1e-4 * Jc.col(j).norm() + 1e-8 * Jc.norm();
    EXPECT_LT((J.col(j) - Jc.col(j)).norm(), tol) << "column " << j;
  }
  EXPECT_GT((J - Jc).norm(), 0.0) << "a forward-difference Jacobian should differ from central differences";
  // The deflection columns are exact: much closer to central differences than h.
  const Eigen::MatrixXd Jz = J.rightCols(n - 2 * nf), Jcz = Jc.rightCols(n - 2 * nf);
  EXPECT_LT((Jz - Jcz).norm(), 1e-6 * Jcz.norm());
  EXPECT_GT(Jcz.norm(), 0.0);
  // Structure: d q_f / dt = qd_f exactly, z rows independent of z.
  EXPECT_EQ(J.block(0, nf, nf, nf), Eigen::MatrixXd::Identity(nf, nf));
  EXPECT_EQ(J.block(0, 0, nf, nf), Eigen::MatrixXd::Zero(nf, nf));
  EXPECT_EQ(J.block(2 * nf, 2 * nf, n - 2 * nf, n - 2 * nf), Eigen::MatrixXd::Zero(n - 2 * nf, n - 2 * nf));
}

TEST(StanceAccuracy, EndStateWithinToleranceOfATightReferenceAndOfTheDensePath) {
  // BM_StanceSimulation's 0.7 s stance: the default integrator (structured Newton solve) against a
  // run at rtol 1e-9 / atol 1e-10, against CVODES' dense difference-quotient path at the default
  // tolerances, and against the end state the code before the structured solver gave (9810199:
  // pelvis tx 0.2482589, rot -4.58343e-3 rad). The end-state error of one run is a draw: a change of the
  // applied moment's rounding (its spline evaluated in polynomial form, 1e-16 relative; tried and dropped)
  // moved the fast path's from 1.99e-5 to 6.63e-5 and the dense path's from 3.88e-5 to 1.85e-5, and the
  // moment scaled by 1 + 1e-9 took the dense path's to 1.15e-4. Over 30 such draws both paths' errors have
  // the same distribution (medians 2.96e-5 fast, 3.13e-5 dense, the fast one smaller in 13 of 30; with the
  // polynomial form 2.82e-5 and 3.48e-5, 15 of 30). So the paths are compared by their median error over
  // 20 draws, the moment scaled by 1 + j 1e-9 (the trajectory itself moves by about 1e-9).
  const core::Model& m = gait();
  core::IntegratorOptions tight;
  tight.rtol = 1e-9;
  tight.atol = 1e-10;
  tight.atol_tangential = 1e-12;
  tight.max_steps = 2000000;
  core::IntegratorOptions dense_opt;
  dense_opt.analytic_structure_jacobian = false;
  std::vector<double> err_fast, err_dense;
  for (int j = 0; j < 20; ++j) {
    StanceScenario s = stance(m, false);
    s.inputs.moments.front().scale = 1.0 + 1e-9 * j;
    const core::SimulationResult fast = core::simulate(m, s.inputs, s.t_out, core::IntegratorOptions{});
    ASSERT_TRUE(fast.ok()) << fast.message;
    const core::SimulationResult ref = core::simulate(m, s.inputs, s.t_out, tight);
    ASSERT_TRUE(ref.ok()) << ref.message;
    const core::SimulationResult dense = core::simulate(m, s.inputs, s.t_out, dense_opt);
    ASSERT_TRUE(dense.ok()) << dense.message;
    const Eigen::Index last = fast.q.rows() - 1;
    const Eigen::VectorXd q_fast = fast.q.row(last), q_ref = ref.q.row(last), q_dense = dense.q.row(last);
    const double e_fast = (q_fast - q_ref).lpNorm<Eigen::Infinity>(), e_dense = (q_dense - q_ref).lpNorm<Eigen::Infinity>();
    std::printf("draw %d: end state |fast - tight| %.3g, |dense - tight| %.3g, |fast - dense| %.3g\n", j, e_fast, e_dense,
                (q_fast - q_dense).lpNorm<Eigen::Infinity>());
    // atol 1e-4, rtol 1e-5 per step: the end state of 0.7 s with 14 contact events stays within a few
    // atol of the reference.
    EXPECT_LT(e_fast, 5e-4) << "draw " << j;
    EXPECT_LT(e_dense, 5e-4) << "draw " << j;
    EXPECT_EQ(fast.events.size(), ref.events.size()) << "draw " << j;
    err_fast.push_back(e_fast);
    err_dense.push_back(e_dense);
    if (j == 0) {
      EXPECT_NEAR(q_fast(core::gait::kPelvisTx), 0.2482589, 1e-4);
      EXPECT_NEAR(q_fast(core::gait::kPelvisRot), -4.58343e-3, 1e-4);
    }
  }
  // The fast path is no further from the reference than the dense one: its median error at most twice the dense one's.
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  std::printf("median end-state error over %zu draws: fast %.3g, dense %.3g\n", err_fast.size(), median(err_fast), median(err_dense));
  EXPECT_LT(median(err_fast), 2.0 * median(err_dense));
}
