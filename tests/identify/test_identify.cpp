// Identification against hidden truth: synthetic trials made with known parameters and 0.3 deg
// noise must give those parameters back, with 95 % intervals that cover them.
#include <gtest/gtest.h>

#include <cmath>

#include "gaitid/identify/report.hpp"
#include "gaitid/identify/search.hpp"
#include "gaitid/identify/synthetic.hpp"

using namespace gaitid;
using namespace gaitid::identify;

namespace {
ModelOptions base_options() {
  ModelOptions o = synthetic_reference_model();
  return o;
}
Trial pattern_for(const ModelOptions& truth) {
  GaitPatternSpec sp;
  sp.load_fraction = 0.6;
  sp.heel = truth.heel;
  sp.forefoot = truth.forefoot;
  return make_gait_pattern(sp);
}
/// The model of a synthetic orthosis trial made with AFO stiffness k and moment scale alpha (noise in
/// deg, seeded), to be fitted with the AFO worn and the rest of the model at the truth.
std::shared_ptr<StanceModel> orthosis_model(double k_true, double alpha_true, double noise_deg, unsigned seed) {
  ModelOptions truth = base_options();
  truth.afo = true;
  truth.afo_k = k_true;
  truth.alpha = alpha_true;
  Trial trial = synthesize_trial(pattern_for(truth), truth, noise_deg, seed, "test");
  ModelOptions start = base_options();
  start.afo = true;
  return std::make_shared<StanceModel>(trial, start);
}
struct OrthosisFit {
  double k, alpha, k_lo, k_hi, a_lo, a_hi, rmse;
};
OrthosisFit fit_orthosis(double k_true, double alpha_true, unsigned seed) {
  auto model = orthosis_model(k_true, alpha_true, 0.3, seed);
  Objective obj({model}, ParameterTransform({{"afo.k", 20, 1, 300, false, true}, {"alpha", 1.0, 0.4, 1.2, false, false}}));
  SearchOptions so;
  so.starts = 4;
  so.max_evals = 120;
  so.local_max_evals = 60;
  so.seed = seed;
  so.threads = 2;
  SearchResult sr = run_search(obj, so);
  FitReport rep = make_report(obj, sr);
  return {rep.parameters[0].value, rep.parameters[1].value, rep.parameters[0].ci_lo, rep.parameters[0].ci_hi,
          rep.parameters[1].ci_lo, rep.parameters[1].ci_hi, rep.cost_final};
}
}  // namespace

TEST(OrthosisFit, RecoversStiffnessAndMomentScale) {
  // Several known (k, alpha); k within 10 %, alpha within 0.03, and intervals covering the truth
  // in most repeats.
  struct Case { double k, alpha; unsigned seed; };
  int covered = 0, n = 0;
  for (const Case& c : {Case{50, 0.85, 1}, Case{120, 0.7, 2}, Case{25, 0.95, 3}}) {
    OrthosisFit f = fit_orthosis(c.k, c.alpha, c.seed);
    EXPECT_NEAR(f.k / c.k, 1.0, 0.10) << "k truth " << c.k;
    EXPECT_NEAR(f.alpha, c.alpha, 0.03) << "alpha truth " << c.alpha;
    EXPECT_LT(f.rmse, 0.45) << "a fit at the truth explains the data down to the 0.3 deg noise";
    covered += (f.k_lo <= c.k && c.k <= f.k_hi) + (f.a_lo <= c.alpha && c.alpha <= f.a_hi);
    n += 2;
  }
  EXPECT_GE(covered, n - 2) << covered << " of " << n << " intervals cover the truth";
}

class Search : public ::testing::TestWithParam<std::string> {};

TEST_P(Search, SameSeedSameResultDifferentThreads) {
  // With Levenberg-Marquardt the polishes end early and hand their budget to further rounds of
  // starts; the rounds must not depend on thread timing either.
  auto model = orthosis_model(60, 0.8, 0.3, 5);
  auto run = [&](int threads) {
    Objective obj({model}, ParameterTransform({{"afo.k", 20, 1, 300, false, true}, {"alpha", 1.0, 0.4, 1.2, false, false}}));
    SearchOptions so;
    so.starts = 4;
    so.max_evals = 80;
    so.local_max_evals = 30;
    so.local = GetParam();
    so.seed = 9;
    so.threads = threads;
    return run_search(obj, so);
  };
  const SearchResult a = run(1), b = run(2);
  EXPECT_EQ(a.values_best, b.values_best);
  EXPECT_EQ(a.cost_final, b.cost_final);
  EXPECT_EQ(a.starts.size(), b.starts.size());
}

INSTANTIATE_TEST_SUITE_P(Local, Search, ::testing::Values(std::string("bobyqa"), std::string("lm")));

TEST(LevenbergMarquardt, ReachesTheNoiseFreeTruthFromAFarStart) {
  // Noise-free orthosis trial: the minimum is the truth (RMSE 0). One Levenberg-Marquardt polish
  // from k = 10, alpha = 1.15 must land on it; the search's other polishes are not used (global none).
  auto model = orthosis_model(70, 0.8, 0.0, 1);
  Objective obj({model}, ParameterTransform({{"afo.k", 10, 1, 300, false, true}, {"alpha", 1.15, 0.4, 1.2, false, false}}));
  SearchOptions so;
  so.global = "none";
  so.local = "lm";
  so.max_evals = 200;
  so.local_max_evals = 200;
  so.threads = 1;
  const SearchResult r = run_search(obj, so);
  EXPECT_GT(r.cost_initial, 1.0);
  EXPECT_LT(r.cost_final, 0.02) << r.termination;
  EXPECT_NEAR(r.values_best[0] / 70.0, 1.0, 0.01);
  EXPECT_NEAR(r.values_best[1], 0.8, 0.003);
  EXPECT_LT(r.evaluations, 200) << "converged before the budget: " << r.termination;
}

TEST(InitialState, OffsetsMoveTheSimulatedHeelStrikeState) {
  // The first output sample is the initial state: initial.ankle shifts it by exactly its value, and
  // initial.ankle_velocity shifts the first reported angular velocity by exactly its value.
  ModelOptions truth = base_options();
  Trial trial = synthesize_trial(pattern_for(truth), truth, 0.0, 1, "test");
  StanceModel model(trial, base_options());
  const StanceSimulation a = model.simulate({}, {});
  const StanceSimulation b = model.simulate({"initial.ankle", "initial.ankle_velocity"}, {0.02, -0.3});
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_NEAR(b.ankle[0] - a.ankle[0], 0.02, 1e-12);
  EXPECT_NEAR(b.ankle_velocity[0] - a.ankle_velocity[0], -0.3, 1e-9);
  EXPECT_GT(std::abs(b.ankle[10] - a.ankle[10]), 1e-4) << "the stance after heel strike depends on the initial state";
}

TEST(FootGeometry, OffsetsMoveTheStanceFootsSpheresAndJoint) {
  // foot.heel.dx / foot.metatarsal.dx move the stance foot's spheres along the sole by exactly their
  // value (the metatarsal joint with its sphere); foot.toe.dlength lengthens the toes; the other foot
  // keeps the trial's geometry.
  ModelOptions o = base_options();
  Trial trial = synthesize_trial(pattern_for(o), o, 0.0, 1, "test");
  StanceModel model(trial, o);
  const core::Model a = model.build_model(o);
  ModelOptions moved = o;
  apply_parameter(moved, "foot.heel.dx", -0.01);
  apply_parameter(moved, "foot.metatarsal.dx", 0.02);
  apply_parameter(moved, "foot.toe.dlength", 0.015);
  const core::Model b = model.build_model(moved);
  using namespace core::gait;
  const int heel = trial.stance_side == "r" ? kHeelR : kHeelL, other = trial.stance_side == "r" ? kHeelL : kHeelR;
  EXPECT_NEAR(b.contacts[heel].center.x() - a.contacts[heel].center.x(), -0.01, 1e-15);
  EXPECT_NEAR(b.contacts[heel + 1].center.x() - a.contacts[heel + 1].center.x(), 0.02, 1e-15);
  EXPECT_NEAR(b.contacts[heel + 2].center.x() - a.contacts[heel + 2].center.x(), 0.015, 1e-15) << "toe tip in the toes' frame";
  const int toes = b.contacts[heel + 2].body;
  EXPECT_NEAR(b.bodies[toes].p_PJ.x() - a.bodies[toes].p_PJ.x(), 0.02, 1e-15) << "the metatarsal joint moves with its sphere";
  for (int c = other; c < other + 3; ++c) EXPECT_EQ(b.contacts[c].center, a.contacts[c].center);
  // The midfoot sphere (extension midfoot_contact) stays halfway between the moved heel and metatarsal.
  apply_parameter(moved, "midfoot.cN", 1e6);
  const core::Model mid = model.build_model(moved);
  const core::Vec2 want = 0.5 * (mid.contacts[heel].center + mid.contacts[heel + 1].center);
  EXPECT_NEAR(mid.contacts.back().center.x(), want.x(), 1e-12);
  // The same offsets on a left-stance trial move the left foot and leave the right one.
  Trial left = trial;
  left.stance_side = "l";
  left.ankle_moment["l"] = left.ankle_moment.at("r");
  StanceModel lmodel(left, o);
  const core::Model la = lmodel.build_model(o), lb = lmodel.build_model(moved);
  EXPECT_NEAR(lb.contacts[kHeelL + 1].center.x() - la.contacts[kHeelL + 1].center.x(), 0.02, 1e-15);
  for (int c = kHeelR; c < kHeelR + 3; ++c) EXPECT_EQ(lb.contacts[c].center, la.contacts[c].center);
  ModelOptions bad = o;
  apply_parameter(bad, "foot.toe.dlength", -1.0);
  EXPECT_FALSE(model.simulate(bad).ok()) << "a toe length <= 0 is a rejected point";
}

TEST(FootGeometry, HiddenRockerOffsetsAreRecovered) {
  // A synthetic barefoot trial whose foot has its heel 8 mm further back and its metatarsal heads
  // 20 mm further forward than the model's geometry (0.3 deg noise): the fit of the two offsets
  // must find them, with 95 % intervals that hold them. Over seeds 11-18 (a scratch sweep, noted on issue 4)
  // the heel offset came back within 2 mm in 8 of 8 and its interval held it in 6 of 8, the metatarsal
  // offset within 0.5 mm and held in 8 of 8.
  ModelOptions truth = base_options();
  truth.foot_heel_dx = -0.008;
  truth.foot_metatarsal_dx = 0.02;
  Trial trial = synthesize_trial(pattern_for(base_options()), truth, 0.3, 12, "test");
  auto model = std::make_shared<StanceModel>(trial, base_options());
  Objective obj({model}, ParameterTransform({{"foot.heel.dx", 0.0, -0.03, 0.03, false, false},
                                             {"foot.metatarsal.dx", 0.0, -0.04, 0.06, false, false}}));
  EXPECT_GT(obj.evaluate_values({0.0, 0.0}).cost, 0.6) << "the offsets matter: the model's own foot misses the trial";
  SearchOptions so;
  so.local = "lm";
  so.starts = 4;
  so.max_evals = 160;
  so.local_max_evals = 60;
  so.seed = 3;
  so.threads = 2;
  const SearchResult sr = run_search(obj, so);
  const FitReport rep = make_report(obj, sr);
  EXPECT_LT(rep.cost_final, 0.36);
  EXPECT_NEAR(rep.parameters[0].value, -0.008, 0.003);
  EXPECT_NEAR(rep.parameters[1].value, 0.02, 0.002);
  EXPECT_TRUE(rep.parameters[0].ci_lo <= -0.008 && -0.008 <= rep.parameters[0].ci_hi)
      << rep.parameters[0].ci_lo << " " << rep.parameters[0].ci_hi;
  EXPECT_TRUE(rep.parameters[1].ci_lo <= 0.02 && 0.02 <= rep.parameters[1].ci_hi)
      << rep.parameters[1].ci_lo << " " << rep.parameters[1].ci_hi;
}

TEST(PerTrialParameters, ASuffixedParameterActsOnItsTrialOnly) {
  // initial.ankle@1 offsets the heel-strike angle of trial 1 alone: its first sample (the initial
  // state) moves by exactly the offset, trial 0 does not move at all; an index past the trials and a
  // malformed suffix are errors that name the parameter.
  ModelOptions o = base_options();
  auto m0 = std::make_shared<StanceModel>(synthesize_trial(pattern_for(o), o, 0.0, 1, "test"), o);
  auto m1 = std::make_shared<StanceModel>(synthesize_trial(pattern_for(o), o, 0.0, 2, "test"), o);
  Objective obj({m0, m1}, ParameterTransform({{"initial.ankle@1", 0.0, -0.05, 0.05, false, false}}));
  const Evaluation a = obj.evaluate_values({0.0}), b = obj.evaluate_values({0.02});
  ASSERT_FALSE(a.failed || b.failed);
  const std::size_t n0 = m0->measured_ankle().size();
  for (std::size_t k = 0; k < n0; ++k) ASSERT_EQ(a.residuals[k], b.residuals[k]) << "trial 0, sample " << k;
  EXPECT_NEAR(b.residuals[n0] - a.residuals[n0], 0.02 * 180.0 / M_PI, 1e-9) << "trial 1's initial state";
  EXPECT_GT(std::abs(b.residuals[n0 + 10] - a.residuals[n0 + 10]), 1e-3);
  auto message = [&](const std::string& name) {
    try {
      Objective bad({m0, m1}, ParameterTransform({{name, 0.0, -0.05, 0.05, false, false}}));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("initial.ankle@2").find("parameters.initial.ankle@2: trial index 2, but the fit has 2 trial(s)"), std::string::npos);
  EXPECT_NE(message("initial.ankle@x").find("expected a trial index"), std::string::npos);
  EXPECT_NE(message("initial.ankel@0").find("did you mean 'initial.ankle'"), std::string::npos);
  try {
    Objective both({m0, m1}, ParameterTransform({{"initial.ankle", 0.0, -0.05, 0.05, false, false},
                                                 {"initial.ankle@0", 0.0, -0.05, 0.05, false, false}}));
    ADD_FAILURE() << "a shared and a per-trial initial.ankle for trial 0 must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("already set by parameters.initial.ankle"), std::string::npos) << e.what();
  }
  // The report simulates each trial with its own parameters too.
  SearchOptions so;
  so.global = "none";
  so.local = "lm";
  so.max_evals = 30;
  so.threads = 1;
  Objective fit({m0, m1}, ParameterTransform({{"initial.ankle@1", 0.01, -0.05, 0.05, false, false}}));
  const FitReport rep = make_report(fit, run_search(fit, so));
  ASSERT_EQ(rep.trials.size(), 2u);
  // Trial 0's residuals do not depend on initial.ankle@1: the fit must land where a fit of the shared
  // initial.ankle to trial 1 alone lands.
  Objective alone({m1}, ParameterTransform({{"initial.ankle", 0.01, -0.05, 0.05, false, false}}));
  const SearchResult ra = run_search(alone, so);
  EXPECT_NEAR(rep.parameters[0].value, ra.values_best[0], 5e-4);
  EXPECT_LT(std::abs(rep.parameters[0].value), 0.005) << "noise-free: near the measured state";
  EXPECT_NEAR(rep.trials[1].simulated_deg[0] - rep.trials[0].simulated_deg[0], rep.parameters[0].value * 180.0 / M_PI, 1e-9)
      << "the report's curve of trial 1 carries its own offset; trial 0's none";
}

TEST(Objective, FailedSimulationIsARejectedPointNotACrash) {
  ModelOptions truth = base_options();
  Trial trial = synthesize_trial(pattern_for(truth), truth, 0.3, 7, "test");
  ModelOptions o = base_options();
  o.integrator.max_steps = 20;  // cannot finish: every evaluation fails
  auto model = std::make_shared<StanceModel>(trial, o);
  Objective obj({model}, ParameterTransform({{"contact.heel.cN", 1e6, 1e5, 1e7, false, true}}));
  const Evaluation ev = obj.evaluate_values({1e6});
  EXPECT_TRUE(ev.failed);
  EXPECT_TRUE(std::isfinite(ev.cost));
  EXPECT_GT(ev.cost, 10.0);
  EXPECT_EQ(obj.failures(), 1);
}

TEST(Parameters, BadDeclarationsAreRejectedWithTheName) {
  auto msg = [](std::vector<ParameterSpec> s) {
    try {
      validate(s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(msg({{"afo.k", 5, 10, 1, false, false}}).find("above the upper"), std::string::npos);
  EXPECT_NE(msg({{"afo.k", 500, 1, 100, false, false}}).find("outside its bounds"), std::string::npos);
  EXPECT_NE(msg({{"afo.k", 5, 0, 100, false, true}}).find("log scale"), std::string::npos);
  EXPECT_NE(msg({{"afo.kk", 5, 1, 100, false, false}}).find("did you mean 'afo.k'"), std::string::npos);
  EXPECT_EQ(msg({{"afo.k", 5, 1, 100, false, true}}), "");
}

TEST(Report, IntervalFromJacobianMatchesRepeatSpread) {
  // The delta-method standard error of alpha should be of the order of the spread of alpha over
  // noise repeats (an independent estimate of the same quantity): within a factor of 3.
  std::vector<double> alphas;
  double se_mean = 0.0;
  for (unsigned seed : {21u, 22u, 23u, 24u, 25u}) {
    OrthosisFit f = fit_orthosis(50, 0.85, seed);
    alphas.push_back(f.alpha);
    se_mean += (f.a_hi - f.a_lo) / (2 * 1.96) / 5.0;
  }
  double mean = 0, var = 0;
  for (double a : alphas) mean += a / alphas.size();
  for (double a : alphas) var += (a - mean) * (a - mean) / (alphas.size() - 1);
  const double sd = std::sqrt(var);
  EXPECT_GT(se_mean, sd / 3.0);
  EXPECT_LT(se_mean, sd * 3.0);
}

TEST(MeasuredTruthBase, StartsOnASampleAndReproducesItself) {
  // A "measured" trial whose stance window starts between samples (the pattern at 100 Hz, window
  // from 5.3 ms): the base must start on the next sample (10 ms), and the truth simulated on it,
  // compared at its own samples, must give back its ankle angle (independently re-simulated here).
  ModelOptions truth = base_options();
  truth.afo = true;
  truth.afo_k = 50;
  truth.alpha = 0.85;
  Trial measured = pattern_for(truth);
  const double dt = measured.time[1] - measured.time[0];
  measured.stance_start = measured.time[0] + 0.53 * dt;
  const MeasuredTruthBase b = measured_truth_base(measured, truth);
  EXPECT_DOUBLE_EQ(b.trial.stance_start, measured.time[1]);
  EXPECT_DOUBLE_EQ(b.trial.stance_end, measured.stance_end);
  ModelOptions o = truth;
  o.output_dt = dt;
  const StanceModel m(b.trial, o);
  const StanceSimulation sim = m.simulate(o);
  ASSERT_TRUE(sim.ok()) << sim.message;
  const auto& A = b.trial.coordinate("ankle_r");
  double ss = 0.0, worst = 0.0;
  for (std::size_t k = 0; k < sim.t.size(); ++k) {
    const std::size_t i = static_cast<std::size_t>(std::lround((sim.t[k] - b.trial.time[0]) / dt));
    ASSERT_NEAR(b.trial.time[i], sim.t[k], 1e-9) << "comparison off the trial's samples";
    const double e = (sim.ankle[k] - A[i]) * 180.0 / M_PI;
    ss += e * e;
    worst = std::max(worst, std::abs(e));
  }
  const double rmse = std::sqrt(ss / static_cast<double>(sim.t.size()));
  EXPECT_LT(worst, 0.01) << "deg";
  EXPECT_NEAR(b.self_rmse_deg, rmse, 1e-6);
  // No sample inside the window: an error, not a trial.
  Trial empty = measured;
  empty.stance_start = empty.time.back() + dt;
  empty.stance_end = empty.stance_start + dt;
  EXPECT_THROW(measured_truth_base(empty, truth), std::runtime_error);
}

TEST(ProfileInterval, EndsWhereTheCostCrossesTheChiSquareThresholdAndMatchesTheJacobianOnASmoothFit) {
  // One free parameter (k; alpha fixed at the truth): the profile is the cost itself, so at each end
  // of the 95 % profile interval the residual sum of squares must equal rss_fit + chi2(1, 0.95) s^2
  // (checked by evaluating the objective there, independently of the bisection); on this trial the
  // cost is close to quadratic in log k, so the Wald (Jacobian) interval must nearly agree.
  ModelOptions truth = base_options();
  truth.afo = true;
  truth.afo_k = 60;
  truth.alpha = 0.8;
  const Trial trial = synthesize_trial(pattern_for(truth), truth, 0.3, 7, "test");
  ModelOptions start = base_options();
  start.afo = true;
  start.alpha = 0.8;
  auto model = std::make_shared<StanceModel>(trial, start);
  Objective obj({model}, ParameterTransform({{"afo.k", 20, 1, 300, false, true}}));
  SearchOptions so;
  so.starts = 4;
  so.max_evals = 80;
  so.local_max_evals = 40;
  so.seed = 7;
  so.threads = 2;
  const SearchResult sr = run_search(obj, so);
  ReportOptions ro;
  ro.profile_max_free = 1;
  const FitReport rep = make_report(obj, sr, ro);
  const ParameterReport& k = rep.parameters[0];
  ASSERT_TRUE(k.profiled);
  ASSERT_LT(k.profile_lo, k.value);
  ASSERT_GT(k.profile_hi, k.value);
  const double n = rep.n_residuals;
  const double rss_fit = rep.cost_final * rep.cost_final * n, threshold = rss_fit + 3.8415 * rep.s2;
  for (double v : {k.profile_lo, k.profile_hi}) {
    const double c = obj.evaluate_values({v}).cost;
    EXPECT_NEAR(c * c * n / threshold, 1.0, 0.01) << "k " << v;
  }
  EXPECT_NEAR(std::log(k.profile_hi / k.profile_lo) / std::log(k.ci_hi / k.ci_lo), 1.0, 0.2)
      << "profile [" << k.profile_lo << ", " << k.profile_hi << "] vs Jacobian [" << k.ci_lo << ", " << k.ci_hi << "]";
  EXPECT_LE(k.profile_lo, 60.0);
  EXPECT_GE(k.profile_hi, 60.0);
}

TEST(Parameters, ValuesAtTheBoxEdgesStayWithinTheBounds) {
  // A fitted value at a log-scaled upper bound restarts a new fit (diagnose's refits do): exp(log())
  // round-off must not put it outside the bounds it came from. The heel cN box of configs/subject01.yaml.
  const std::vector<ParameterSpec> specs{{"contact.heel.cN", 1e6, 1e5, 1e8, false, true}, {"contact.heel.e", 0.4, 0.1, 0.9, false, false}};
  const ParameterTransform tf(specs);
  for (double u : {0.0, 1.0}) {
    const std::vector<double> v = tf.to_values({u, u});
    EXPECT_GE(v[0], 1e5);
    EXPECT_LE(v[0], 1e8);
    EXPECT_GE(v[1], 0.1);
    EXPECT_LE(v[1], 0.9);
    std::vector<ParameterSpec> again = specs;
    again[0].initial = v[0];
    again[1].initial = v[1];
    EXPECT_NO_THROW(ParameterTransform{again}) << "restart at u = " << u;
  }
}
