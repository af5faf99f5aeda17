// The optimizer interface (identify/optimizer.hpp) on problems whose minimum is known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "gaitid/identify/optimizer.hpp"

using namespace gaitid::identify;

namespace {
/// f(u) = (u0 - 0.3)^2 + 2 (u1 - 0.7)^2: minimum 0 at (0.3, 0.7).
LocalProblem quadratic(long* count = nullptr) {
  LocalProblem p;
  p.dimension = 2;
  p.evaluate = [count](const std::vector<double>& u) {
    if (count) ++*count;
    Evaluation e;
    e.cost = (u[0] - 0.3) * (u[0] - 0.3) + 2.0 * (u[1] - 0.7) * (u[1] - 0.7);
    return e;
  };
  return p;
}
/// Residuals (u0 - 0.25, 3 (u1 - 0.6), u0 u1 - 0.15): zero at (0.25, 0.6); cost = their RMSE.
LocalProblem least_squares() {
  LocalProblem p;
  p.dimension = 2;
  p.evaluate = [](const std::vector<double>& u) {
    Evaluation e;
    e.residuals = {u[0] - 0.25, 3.0 * (u[1] - 0.6), u[0] * u[1] - 0.15};
    double ss = 0.0;
    for (double r : e.residuals) ss += r * r;
    e.cost = std::sqrt(ss / 3.0);
    return e;
  };
  return p;
}
}  // namespace

TEST(Optimizer, NloptAlgorithmsFindTheQuadraticsMinimum) {
  for (const char* name : {"bobyqa", "sbplx", "neldermead"}) {
    NloptSettings s;
    s.max_evaluations = 400;
    s.xtol_rel = 1e-8;
    long count = 0;
    const LocalProblem p = quadratic(&count);
    const LocalResult r = NloptLocal(name, s).minimize(p, {0.9, 0.1});
    EXPECT_NEAR(r.u_best[0], 0.3, 1e-3) << name;
    EXPECT_NEAR(r.u_best[1], 0.7, 1e-3) << name;
    EXPECT_LT(r.cost_best, 1e-6) << name;
    EXPECT_EQ(r.evaluations, count) << name << ": every evaluation is counted";
    EXPECT_LE(r.evaluations, 400) << name;
    EXPECT_LE(r.cost_best, p.evaluate(r.u_returned).cost) << name << ": the best point is the lowest evaluated";
    EXPECT_TRUE(r.converged) << name << ": " << r.termination;
    EXPECT_EQ(r.termination.rfind("CONVERGENCE", 0), 0u) << r.termination;
  }
}

TEST(Optimizer, LevenbergMarquardtReachesTheZeroResidual) {
  LmSettings s;
  s.max_iterations = 50;
  s.ftol_abs = 1e-12;
  const LocalResult r = LevenbergMarquardt(s).minimize(least_squares(), {0.8, 0.2});
  EXPECT_NEAR(r.u_returned[0], 0.25, 1e-4);
  EXPECT_NEAR(r.u_returned[1], 0.6, 1e-4);
  EXPECT_LT(r.cost_returned, 1e-5);
  EXPECT_LE(r.cost_best, r.cost_returned);
  EXPECT_GT(r.iterations, 0);
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_GT(least_squares().evaluate({0.8, 0.2}).cost, 0.5) << "the start is far from it";
}

TEST(Optimizer, LevenbergMarquardtBatchedJacobianTakesTheSameStepsOnThreads) {
  // The Jacobian's columns through evaluate_batch on four threads: the same zero residual, and the
  // same iterates, evaluation count and best point as one evaluation after the other (issue 16: the
  // columns run in parallel in a fit, and a fit's result must not depend on its threads).
  LmSettings s;
  s.max_iterations = 50;
  s.max_evaluations = 400;
  s.ftol_abs = 1e-12;
  const LocalProblem serial = least_squares();
  LocalProblem batched = least_squares();
  long batches = 0, batched_points = 0;
  batched.evaluate_batch = [&, f = serial.evaluate](const std::vector<std::vector<double>>& us) {
    ++batches;
    batched_points += static_cast<long>(us.size());
    std::vector<Evaluation> es(us.size());
    std::vector<std::thread> pool;
    for (std::size_t i = 0; i < us.size(); ++i) pool.emplace_back([&, i] { es[i] = f(us[i]); });
    for (auto& t : pool) t.join();
    return es;
  };
  const LocalResult a = LevenbergMarquardt(s).minimize(serial, {0.9, 0.1});
  const LocalResult b = LevenbergMarquardt(s).minimize(batched, {0.9, 0.1});
  EXPECT_NEAR(b.u_best[0], 0.25, 1e-5);
  EXPECT_NEAR(b.u_best[1], 0.6, 1e-5);
  EXPECT_GT(batches, 0) << "the Jacobian went through the batch";
  EXPECT_EQ(batched_points, 2 * batches) << "a batch holds one point per column";
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.u_best, b.u_best);
  EXPECT_EQ(a.cost_best, b.cost_best);
}

TEST(Optimizer, LevenbergMarquardtTakesItsFirstStepAlongAJacobianHint) {
  // The diagnosis' profile points start from their neighbour's last Jacobian (LocalProblem::jacobian_hint).
  // Here the hint is the residuals' analytic Jacobian at the start, [[1, 0], [0, 3], [u1, u0]]: the same
  // zero residual with one finite-difference Jacobian (2 evaluations) fewer. A wrong hint (its sign
  // flipped: every step along it climbs) costs the tries it takes, then a Jacobian is built at the start
  // and the same zero is reached. The Jacobian handed back agrees with the analytic one near the zero.
  LmSettings s;
  s.max_iterations = 50;
  s.ftol_abs = 1e-12;
  const std::vector<double> u0{0.8, 0.2};
  const LocalResult plain = LevenbergMarquardt(s).minimize(least_squares(), u0);
  LocalProblem hinted = least_squares();
  hinted.jacobian_hint = {1.0, 0.0, u0[1], 0.0, 3.0, u0[0]};  // column-major 3 x 2
  const LocalResult h = LevenbergMarquardt(s).minimize(hinted, u0);
  LocalProblem wrong = least_squares();
  for (double v : hinted.jacobian_hint) wrong.jacobian_hint.push_back(-v);
  const LocalResult w = LevenbergMarquardt(s).minimize(wrong, u0);
  for (const LocalResult* r : {&plain, &h, &w}) {
    EXPECT_NEAR(r->u_returned[0], 0.25, 1e-4);
    EXPECT_NEAR(r->u_returned[1], 0.6, 1e-4);
    EXPECT_LT(r->cost_returned, 1e-5);
    EXPECT_TRUE(r->converged) << r->termination;
  }
  EXPECT_EQ(h.jacobians, plain.jacobians - 1) << "the first step needed no Jacobian of its own";
  EXPECT_LT(h.evaluations, plain.evaluations);
  EXPECT_EQ(w.jacobians, plain.jacobians) << "the wrong hint was replaced by one built at the start";
  EXPECT_GT(w.evaluations, plain.evaluations) << "its failed tries are counted";
  ASSERT_EQ(h.jacobian.size(), 6u);
  const std::vector<double> at_zero{1.0, 0.0, 0.6, 0.0, 3.0, 0.25};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(h.jacobian[i], at_zero[i], 2e-2) << "entry " << i;
  LocalProblem sized = least_squares();
  sized.jacobian_hint = {1.0, 0.0};  // not residuals x dimension: ignored
  EXPECT_EQ(LevenbergMarquardt(s).minimize(sized, u0).evaluations, plain.evaluations);
  // A hint that points downhill but 100 times too steep: its step is a hundredth of Gauss-Newton's and
  // lowers the RMSE by less than ftol_abs. That says nothing of the minimum: a Jacobian is built at the
  // new point and the polish goes on to the zero, where without the hint one tolerance-sized gain ends it.
  LmSettings loose = s;
  loose.ftol_abs = 1e-2;
  LocalProblem steep = least_squares();
  for (double v : hinted.jacobian_hint) steep.jacobian_hint.push_back(100.0 * v);
  const LocalResult st = LevenbergMarquardt(loose).minimize(steep, u0);
  EXPECT_GE(st.jacobians, 1) << st.termination;
  EXPECT_LT(st.cost_returned, 1e-2) << "start " << least_squares().evaluate(u0).cost;
}

TEST(Optimizer, LevenbergMarquardtGivesUpOnlyWhereTheLevelIsOutOfReach) {
  // The residuals of least_squares() plus a constant 0.3: the minimum RMSE is 0.3 / 2 = 0.15 at (0.25, 0.6),
  // in closed form. LmSettings::give_up_above ends a polish whose cost stays above the level by more than
  // its iterations left could take off at the last iteration's gain (the diagnosis' profile points far
  // above their interval's line).
  LocalProblem p = least_squares();
  const auto base = p.evaluate;
  p.evaluate = [base](const std::vector<double>& u) {
    Evaluation e = base(u);
    e.residuals.push_back(0.3);
    double ss = 0.0;
    for (double r : e.residuals) ss += r * r;
    e.cost = std::sqrt(ss / 4.0);
    return e;
  };
  const std::vector<double> u0{0.8, 0.2};
  LmSettings s;
  s.max_iterations = 50;
  s.ftol_abs = 1e-12;
  const LocalResult full = LevenbergMarquardt(s).minimize(p, u0);
  ASSERT_NEAR(full.cost_returned, 0.15, 1e-6) << full.termination;
  EXPECT_FALSE(full.gave_up);
  // A level the polish reaches (1 % above the minimum): the same polish, to the same point.
  LmSettings reach = s;
  reach.give_up_above = 0.15 * 1.01;
  const LocalResult r = LevenbergMarquardt(reach).minimize(p, u0);
  EXPECT_FALSE(r.gave_up) << r.termination;
  EXPECT_EQ(r.evaluations, full.evaluations);
  EXPECT_EQ(r.cost_returned, full.cost_returned);
  // A level below the minimum: out of reach, so the polish stops early, above it, and says so.
  LmSettings below = s;
  below.give_up_above = 0.1;
  const LocalResult b = LevenbergMarquardt(below).minimize(p, u0);
  EXPECT_TRUE(b.gave_up);
  EXPECT_FALSE(b.converged);
  EXPECT_EQ(b.termination.rfind("GAVE_UP", 0), 0u) << b.termination;
  EXPECT_LT(b.evaluations, full.evaluations);
  EXPECT_GT(b.cost_returned, 0.1);
  EXPECT_GE(b.iterations, 1) << "only after an iteration along a Jacobian built at its point";
  // The start is far above the level and the first iterations gain much: with 50 iterations left the
  // projection lets them run, so it ends nearer the minimum than the start.
  EXPECT_LT(b.cost_returned, 0.5 * p.evaluate(u0).cost);
  // With one iteration allowed, nothing is left to project: it gives up after that iteration.
  LmSettings one = below;
  one.max_iterations = 1;
  EXPECT_TRUE(LevenbergMarquardt(one).minimize(p, u0).gave_up);
}

TEST(Optimizer, StopEndsTheMinimisationAndKeepsTheBestPoint) {
  long count = 0;
  LocalProblem p = quadratic(&count);
  p.stop = [&count] { return count >= 5; };
  NloptSettings ns;
  ns.max_evaluations = 400;
  const LocalResult r = NloptLocal("bobyqa", ns).minimize(p, {0.9, 0.1});
  EXPECT_LE(r.evaluations, 7) << "NLopt stops after the evaluation that saw the stop";
  EXPECT_EQ(r.termination, "USER_STOP (interrupted or time budget)");
  EXPECT_LE(r.cost_best, quadratic().evaluate({0.9, 0.1}).cost);
  LocalProblem q = least_squares();
  long lm_count = 0;
  const auto eval = q.evaluate;
  q.evaluate = [&](const std::vector<double>& u) { ++lm_count; return eval(u); };
  q.stop = [&lm_count] { return lm_count >= 4; };
  LmSettings ls;
  ls.max_iterations = 50;
  const LocalResult l = LevenbergMarquardt(ls).minimize(q, {0.8, 0.2});
  EXPECT_TRUE(l.stopped);
  EXPECT_FALSE(l.converged);
  EXPECT_EQ(l.evaluations, 4);
}

TEST(Optimizer, NamesLiveInOnePlace) {
  EXPECT_EQ(local_optimizer_names(), (std::vector<std::string>{"bobyqa", "sbplx", "neldermead", "lm"}));
  EXPECT_EQ(global_search_names(), (std::vector<std::string>{"lhs", "crs2", "mlsl", "isres", "none"}));
  EXPECT_EQ(names_text(local_optimizer_names()), "bobyqa, sbplx, neldermead or lm");
  for (const auto& n : local_optimizer_names()) EXPECT_EQ(make_local_optimizer(n, {})->name(), n);
  try {
    make_local_optimizer("newton", {});
    ADD_FAILURE() << "an unknown optimizer must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected bobyqa, sbplx, neldermead or lm, found 'newton'"), std::string::npos) << e.what();
  }
}
