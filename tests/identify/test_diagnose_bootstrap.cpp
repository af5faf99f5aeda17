// The diagnosis' threshold calibrated by a parametric bootstrap (diagnose_bootstrap.cpp), against
// trials with known truth: synthetic orthosis trials (truth k 50, alpha 0.85, 0.3 deg white noise),
// null (no effect) or with AFO damping hidden well above its limit, diagnosed over the whole catalogue.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "gaitid/identify/diagnose.hpp"
#include "gaitid/identify/search.hpp"
#include "gaitid/identify/synthetic.hpp"
#include "gaitid/test/synthetic.hpp"

using namespace gaitid;
using namespace gaitid::identify;

namespace {
Diagnosis run(double afo_c, unsigned seed) {
  ModelOptions truth = hidden_effect_truth();
  if (afo_c > 0) enable_extension(truth, find_extension("afo_damping"), afo_c);
  const Trial trial = synthesize_trial(gait_pattern_for(truth), truth, 0.3, seed, "bootstrap");
  const ModelOptions fit_opts = hidden_effect_fit_model();
  const SearchOptions so = hidden_effect_search(seed);
  DiagnoseOptions dopt;
  // The entries that compete for a velocity- or timing-like residual (the whole catalogue: test_diagnose).
  dopt.candidates = {"afo_damping", "moment_delay", "afo_neutral_angle"};
  dopt.refit = so;
  dopt.refit.local_max_evals = 8;
  dopt.bootstrap_trials = 200;
  dopt.bootstrap_seed = seed;
  const std::vector<ParameterSpec> specs = hidden_effect_baseline();
  Diagnosis d = diagnose({std::make_shared<StanceModel>(trial, fit_opts)}, {}, specs, so, ObjectiveOptions{}, dopt);
  std::printf("[afo c %.3g, seed %u] noise %.3f deg (lag-1 %.2f), threshold %.2f (flag %.2f), null alarms %.3f; verdict %s: %s\n", afo_c, seed,
              d.calibration.noise_sigma.empty() ? 0.0 : d.calibration.noise_sigma.front(),
              d.calibration.noise_lag1.empty() ? 0.0 : d.calibration.noise_lag1.front(), d.calibration.threshold, d.calibration.flag_threshold, d.calibration.null_alarm_rate, d.verdict.cause.c_str(),
              d.verdict.statement.c_str());
  return d;
}

void expect_calibrated(const Diagnosis& d) {
  const Calibration& c = d.calibration;
  ASSERT_EQ(c.trials, 200);
  EXPECT_EQ(d.verdict.rule, "bootstrap");
  // The largest of several candidates' statistics: its family-wise 95 % quantile lies above one
  // chi2(1) statistic's (3.84); the simulated noise is the white 0.3 deg the trials were made with,
  // with or without an effect the baseline lacks.
  EXPECT_GT(c.threshold, 3.84);
  EXPECT_LE(c.null_alarm_rate, c.false_alarm);
  ASSERT_FALSE(c.noise_sigma.empty());
  EXPECT_NEAR(c.noise_sigma.front(), 0.3, 0.03);
  EXPECT_LT(c.noise_lag1.front(), 0.2);
}
}  // namespace

TEST(DiagnoseBootstrap, NullTrialsGiveNone) {
  for (unsigned seed : {131u, 132u}) {
    const Diagnosis d = run(0.0, seed);
    expect_calibrated(d);
    EXPECT_EQ(d.verdict.cause, "none") << "seed " << seed << ": " << d.verdict.statement;
  }
}

TEST(DiagnoseBootstrap, HiddenDampingWellAboveItsLimitIsNamed) {
  // AFO damping c = 9 N m s/rad, three times its limit of 3 (the catalogue refits c up to 10); the
  // fixed Delta BIC rule named c = 7 in 1 of 5 seeds (issue 13).
  const double truth = 9.0;
  const Diagnosis d = run(truth, 703);
  expect_calibrated(d);
  EXPECT_EQ(d.verdict.cause, "afo_damping") << d.verdict.statement;
  EXPECT_GT(d.verdict.lrt, d.calibration.threshold);
  EXPECT_LE(d.verdict.ci_lo, truth);
  EXPECT_GE(d.verdict.ci_hi, truth);
}
