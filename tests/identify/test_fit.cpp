// The one fit pipeline (identify/fit.hpp) against hidden truth: synthetic trials made with known
// parameters and 0.3 deg noise must give those parameters back, with 95 % intervals that cover them.
#include <gtest/gtest.h>

#include <cmath>

#include "gaitid/identify/fit.hpp"
#include "gaitid/test/synthetic.hpp"

using namespace gaitid;
using namespace gaitid::identify;
using gaitid::test::base_options;

namespace {
struct OrthosisFit {
  double k, alpha, k_lo, k_hi, a_lo, a_hi, rmse;
};
/// (k, alpha) fitted by the one fit pipeline.
OrthosisFit fit_orthosis(double k_true, double alpha_true, unsigned seed) {
  FitSetup setup;
  setup.trials = {test::orthosis_trial(k_true, alpha_true, 0.3, seed)};
  setup.model = test::orthosis_fit_model();
  setup.parameters = {{"afo.k", 20, 1, 300, false, true}, {"alpha", 1.0, 0.4, 1.2, false, false}};
  setup.search.starts = 4;
  setup.search.max_evals = 120;
  setup.search.local_max_evals = 60;
  setup.search.seed = seed;
  setup.search.threads = 2;
  const FitReport rep = Fit(setup).run().report;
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

TEST(FootGeometry, HiddenRockerOffsetsAreRecovered) {
  // A synthetic barefoot trial whose foot has its heel 8 mm further back and its metatarsal heads
  // 20 mm further forward than the model's geometry (0.3 deg noise): the fit of the two offsets
  // must find them, with 95 % intervals that hold them. Over seeds 11-18 (a scratch sweep, noted on issue 4)
  // the heel offset came back within 2 mm in 8 of 8 and its interval held it in 6 of 8, the metatarsal
  // offset within 0.5 mm and held in 8 of 8.
  ModelOptions truth = base_options();
  truth.foot_heel_dx = -0.008;
  truth.foot_metatarsal_dx = 0.02;
  Trial trial = synthesize_trial(gait_pattern_for(base_options()), truth, 0.3, 12, "test");
  FitSetup setup;
  setup.trials = {trial};
  setup.model = base_options();
  setup.parameters = {{"foot.heel.dx", 0.0, -0.03, 0.03, false, false}, {"foot.metatarsal.dx", 0.0, -0.04, 0.06, false, false}};
  setup.search.local = "lm";
  setup.search.starts = 4;
  setup.search.max_evals = 160;
  setup.search.local_max_evals = 60;
  setup.search.seed = 3;
  setup.search.threads = 2;
  const Fit fit(setup);
  EXPECT_GT(fit.objective().evaluate_values({0.0, 0.0}).cost, 0.6) << "the offsets matter: the model's own foot misses the trial";
  const FitReport rep = fit.run().report;
  EXPECT_LT(rep.cost_final, 0.36);
  EXPECT_NEAR(rep.parameters[0].value, -0.008, 0.003);
  EXPECT_NEAR(rep.parameters[1].value, 0.02, 0.002);
  EXPECT_TRUE(rep.parameters[0].ci_lo <= -0.008 && -0.008 <= rep.parameters[0].ci_hi)
      << rep.parameters[0].ci_lo << " " << rep.parameters[0].ci_hi;
  EXPECT_TRUE(rep.parameters[1].ci_lo <= 0.02 && 0.02 <= rep.parameters[1].ci_hi)
      << rep.parameters[1].ci_lo << " " << rep.parameters[1].ci_hi;
}

TEST(Fit, PipelineChecksItsInputAndReportsTheSearchsBestPoint) {
  // A parameter past the trials and an unknown one are refused when the fit is built, naming it; the
  // report of run() is taken at the search's best point (its cost is the search's final cost, and its
  // parameter values are the search's).
  FitSetup setup;
  setup.trials = {test::orthosis_trial(50, 0.85, 0.3, 4)};
  setup.model = test::orthosis_fit_model();
  setup.parameters = {{"initial.ankle@1", 0.0, -0.05, 0.05, false, false}};
  try {
    Fit bad(setup);
    ADD_FAILURE() << "a trial index past the fit's trials must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("parameters.initial.ankle@1: trial index 1, but the fit has 1 trial(s)"), std::string::npos) << e.what();
  }
  setup.parameters = {{"afo.kk", 20, 1, 300, false, true}};
  EXPECT_THROW(Fit{setup}, std::invalid_argument);
  setup.parameters = {{"alpha", 1.0, 0.4, 1.2, false, false}};
  setup.search.global = "none";
  setup.search.local = "lm";
  setup.search.max_evals = 40;
  setup.search.threads = 1;
  const Fit fit(setup);
  const FitOutcome out = fit.run();
  EXPECT_EQ(out.report.cost_final, out.search.cost_final);
  EXPECT_EQ(out.report.parameters[0].value, out.search.values_best[0]);
  EXPECT_NEAR(fit.objective().evaluate_values(out.search.values_best).cost, out.search.cost_final, 1e-12);
  EXPECT_LT(out.search.cost_final, out.search.cost_initial);
}

// Issue 18: a fit whose every simulation fails did not happen. A trial without the other hip's angle
// cannot drive it (forward_model: "coordinate 'hip_l' is driven but the trial does not measure it"),
// so every evaluation fails: the outcome says failed, quotes that message, and makes no report.
TEST(Fit, AFitWhoseBestPointFailsSaysSoAndQuotesTheFirstFailure) {
  FitSetup setup;
  Trial trial = test::orthosis_trial(50.0, 0.85, 0.3, 5);
  trial.coordinates.erase("hip_l");
  setup.trials = {trial};
  setup.model = test::orthosis_fit_model();
  setup.parameters = {{"afo.k", 20, 1, 300, false, true}};
  setup.search.starts = 2;
  setup.search.max_evals = 12;
  setup.search.local_max_evals = 5;
  setup.search.threads = 1;
  const FitOutcome out = Fit(setup).run();
  EXPECT_TRUE(out.failed);
  EXPECT_EQ(out.search.failures, out.search.evaluations);
  EXPECT_NE(out.failure.find("hip_l"), std::string::npos) << out.failure;
  EXPECT_TRUE(out.report.parameters.empty()) << "no report for a fit that did not happen";
}

// The stance ankle must be free: with it driven the fit would follow the measured angle (RMSE 0).
TEST(Fit, ADrivenStanceAnkleIsRejectedBeforeAnySimulation) {
  FitSetup setup;
  setup.trials = {test::orthosis_trial(50.0, 0.85, 0.3, 5)};
  setup.model = test::orthosis_fit_model();
  setup.model.free_coordinates = {"ankle_l", "mtp_r"};  // the trial's stance is right
  setup.parameters = {{"afo.k", 20, 1, 300, false, true}};
  try {
    Fit f(setup);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("model.free"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[ankle_l, mtp_r]"), std::string::npos) << e.what();
  }
}

TEST(OrthosisFit, LevenbergMarquardtOnSensitivityJacobiansReachesTheMinimumTheDifferencesReach) {
  // search.jacobian: sensitivities against differences on the same trial (k 50, alpha 0.85, 0.3 deg
  // noise, the heel-strike offsets as nuisance): both must recover the truth, and land on the same
  // minimum (measured: RMSE 0.29514 against 0.29516 deg on configs/orthosis.yaml).
  double rmse[2], k[2], a[2];
  for (int s = 0; s < 2; ++s) {
    FitSetup setup;
    setup.trials = {test::orthosis_trial(50, 0.85, 0.3, 4)};
    setup.model = test::orthosis_fit_model();
    setup.parameters = {{"afo.k", 20, 1, 300, false, true}, {"alpha", 1.0, 0.4, 1.2, false, false},
                        {"initial.ankle", 0.0, -0.05, 0.05, false, false}, {"initial.ankle_velocity", 0.0, -1.0, 1.0, false, false}};
    setup.search.local = "lm";
    setup.search.starts = 4;
    setup.search.max_evals = 160;
    setup.search.local_max_evals = 60;
    setup.search.seed = 4;
    setup.search.threads = 2;
    setup.search.jacobian = s == 0 ? "differences" : "sensitivities";
    const FitOutcome r = Fit(setup).run();
    rmse[s] = r.report.cost_final;
    k[s] = r.report.parameters[0].value;
    a[s] = r.report.parameters[1].value;
    std::printf("%s: k %.3f alpha %.4f RMSE %.5f deg, %ld evaluations\n", setup.search.jacobian.c_str(), k[s], a[s], rmse[s], r.search.evaluations);
    EXPECT_NEAR(k[s] / 50.0, 1.0, 0.10) << setup.search.jacobian;
    if (s == 0) EXPECT_EQ(r.search.sensitivity_jacobians, 0);
    else EXPECT_GT(r.search.sensitivity_jacobians, 0) << "the option must reach the polishes";
    EXPECT_NEAR(a[s], 0.85, 0.03) << setup.search.jacobian;
  }
  EXPECT_NEAR(rmse[1], rmse[0], 2e-3);
  EXPECT_NEAR(k[1], k[0], 0.02 * k[0]);
}
