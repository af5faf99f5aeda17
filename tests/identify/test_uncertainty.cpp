// Intervals against the spread over seeded repeats: on residuals correlated in time (the model error of
// a real trial), the white-noise interval s^2 (J^T J)^-1 is too narrow and the AR(1) sandwich is not.
// The truth is known (synthetic orthosis trials), the noise a white or an AR(1) series.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "gaitid/identify/fit.hpp"
#include "gaitid/identify/report.hpp"
#include "gaitid/identify/search.hpp"
#include "gaitid/identify/stride_jackknife.hpp"
#include "gaitid/identify/synthetic.hpp"

using namespace gaitid;
using namespace gaitid::identify;

namespace {
struct SeedFit {
  double k;
  double se_white, se_newey_west, se_ar1;
  double lag1;
};

SeedFit fit_once(double rho, unsigned seed) {
  ModelOptions truth = synthetic_reference_model();
  truth.afo = true;
  truth.afo_k = 50;
  truth.alpha = 0.85;
  GaitPatternSpec sp;
  sp.load_fraction = 0.6;
  sp.heel = truth.heel;
  sp.forefoot = truth.forefoot;
  const Trial trial = synthesize_trial(make_gait_pattern(sp), truth, 0.3, seed, "test: AR(1) noise", rho);
  ModelOptions start = synthetic_reference_model();
  start.afo = true;
  auto model = std::make_shared<StanceModel>(trial, start);
  const Objective obj({model}, ParameterTransform({{"afo.k", 20, 1, 300, false, true}, {"alpha", 1.0, 0.4, 1.2, false, false}}));
  SearchOptions so;
  so.local = "lm";
  so.starts = 4;
  so.max_evals = 160;
  so.local_max_evals = 60;
  so.seed = seed;
  so.threads = 2;
  const SearchResult sr = run_search(obj, so);
  ReportOptions w, nw, ar;
  w.uncertainty = "white";
  nw.uncertainty = "newey_west";
  ar.uncertainty = "ar1";
  const FitReport a = make_report(obj, sr, w), b = make_report(obj, sr, nw), c = make_report(obj, sr, ar);
  EXPECT_EQ(a.uncertainty_method, "white");
  EXPECT_EQ(c.uncertainty_method, "ar1");
  return {a.parameters[0].value, a.parameters[0].stderr_, b.parameters[0].stderr_, c.parameters[0].stderr_, c.channels.at(0).lag1};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return 0.5 * (v[(v.size() - 1) / 2] + v[v.size() / 2]);
}
}  // namespace

TEST(Uncertainty, Ar1SandwichMatchesTheSpreadOnAutocorrelatedResidualsWhereWhiteIntervalsAreTooNarrow) {
  // AR(1) noise of 0.3 deg with lag-1 autocorrelation 0.9 per 0.01 s sample (the real trials' residual:
  // 0.87-0.94), 16 seeds. The spread of k over the seeds divided by the median reported standard error
  // is about 1 for an honest method (the issue's stride criterion asks 0.5-2). Measured: the spread is
  // 6.0 N m/rad; white 3.3x too narrow, Newey-West (Bartlett, Andrews' bandwidth) still 1.9x: with 69
  // samples and lags of 11-23 it underestimates the long-run variance; the AR(1) sandwich 1.1x.
  std::vector<double> k, sw, snw, sar;
  int covered_w = 0, covered_ar = 0;
  for (unsigned seed = 401; seed < 417; ++seed) {
    const SeedFit f = fit_once(0.9, seed);
    EXPECT_GT(f.lag1, 0.3) << "seed " << seed << ": the residual of an AR(1) trial is correlated (0.49-0.91 measured)";
    k.push_back(f.k);
    sw.push_back(f.se_white);
    snw.push_back(f.se_newey_west);
    sar.push_back(f.se_ar1);
    covered_w += std::abs(f.k - 50) <= 1.96 * f.se_white;
    covered_ar += std::abs(f.k - 50) <= 1.96 * f.se_ar1;
  }
  double mean = 0, var = 0;
  for (double x : k) mean += x / k.size();
  for (double x : k) var += (x - mean) * (x - mean) / (k.size() - 1);
  const double sd = std::sqrt(var);
  const double rw = sd / median(sw), rnw = sd / median(snw), rar = sd / median(sar);
  std::printf("k spread %.3f; spread / median SE: white %.3f, Newey-West %.3f, AR(1) %.3f; 95 %% intervals covering 50: white %d/16, AR(1) %d/16\n",
              sd, rw, rnw, rar, covered_w, covered_ar);
  EXPECT_GT(rw, 2.0) << "white-noise intervals on correlated residuals should be far too narrow";
  EXPECT_GT(rar, 0.6);
  EXPECT_LT(rar, 1.6) << "AR(1) standard errors should match the spread over seeds";
  EXPECT_GE(covered_ar, 11);
  EXPECT_GT(covered_ar, covered_w);
}

TEST(Uncertainty, OnWhiteNoiseTheSandwichesAgreeWithTheWhiteInterval) {
  // With a white residual both sandwiches reduce to s^2 (J^T J)^-1 up to their own estimation noise:
  // within a factor 1.5, and not bitwise equal (a sandwich that returned the white interval unchanged
  // would pass a test that only compared them).
  for (unsigned seed : {501u, 502u, 503u}) {
    const SeedFit f = fit_once(0.0, seed);
    EXPECT_LT(std::abs(f.lag1), 0.3) << "seed " << seed;
    for (double se : {f.se_newey_west, f.se_ar1}) {
      EXPECT_GT(se / f.se_white, 1.0 / 1.5) << "seed " << seed;
      EXPECT_LT(se / f.se_white, 1.5) << "seed " << seed;
      EXPECT_NE(se, f.se_white);
    }
  }
}

TEST(Uncertainty, StrideJackknifeSeesTheScatterBetweenStridesThatNoWithinStrideIntervalSees) {
  // Four synthetic strides whose orthosis differs from stride to stride (truth k 35, 45, 55, 65 N m/rad:
  // the "model error" of a shared parameter that is not the same in every stride), each with white
  // noise of 0.1 deg. The fitted shared k is about their mean, whose standard error over strides is
  // sd / sqrt(4) = 12.91 / 2 = 6.45 (analytic); the within-stride (white) interval sees only the noise
  // and is several times narrower. The leave-one-stride-out jackknife must find the between-stride one.
  const double truths[] = {35.0, 45.0, 55.0, 65.0};
  FitSetup setup;
  for (int j = 0; j < 4; ++j) {
    ModelOptions truth = synthetic_reference_model();
    truth.afo = true;
    truth.afo_k = truths[j];
    truth.alpha = 0.85;
    GaitPatternSpec sp;
    sp.load_fraction = 0.6;
    sp.heel = truth.heel;
    sp.forefoot = truth.forefoot;
    setup.trials.push_back(synthesize_trial(make_gait_pattern(sp), truth, 0.1, 900u + static_cast<unsigned>(j), "test: k per stride"));
  }
  setup.model = synthetic_reference_model();
  setup.model.afo = true;
  setup.parameters = {{"afo.k", 20, 1, 300, false, false}, {"alpha", 1.0, 0.4, 1.2, false, false}};
  setup.search.local = "lm";
  setup.search.starts = 4;
  setup.search.max_evals = 160;
  setup.search.local_max_evals = 60;
  setup.search.threads = 2;
  FitSetup white = setup;
  white.report.uncertainty = "white";
  setup.report.uncertainty = "stride_jackknife";
  const FitOutcome a = identify::Fit(white).run(), b = identify::Fit(setup).run();
  ASSERT_EQ(b.report.uncertainty_method, "stride_jackknife");
  const ParameterReport &kw = a.report.parameters[0], &kj = b.report.parameters[0];
  EXPECT_EQ(kw.value, kj.value) << "the same fit: only the interval differs";
  EXPECT_NEAR(kj.value, 50.0, 6.0) << "about the strides' mean";
  std::printf("k %.3f; SE white %.3f, stride jackknife %.3f (between-stride analytic 6.45)\n", kj.value, kw.stderr_, kj.stderr_);
  EXPECT_GT(kj.stderr_, 0.6 * 6.45);
  EXPECT_LT(kj.stderr_, 1.6 * 6.45);
  EXPECT_GT(kj.stderr_, 3.0 * kw.stderr_) << "the within-stride interval sees only the noise";
  // The interval uses Student's t with 3 degrees of freedom (3.182), not 1.96.
  EXPECT_NEAR((kj.ci_hi - kj.ci_lo) / (2.0 * kj.stderr_), 3.182, 1e-3);
  // With each stride's own heel-strike offset (initial.ankle@j, truth 0) every left-out refit drops the
  // left-out stride's and renumbers the later ones: the shared k's interval is the between-stride one
  // still, and the per-stride offsets keep the sandwich's.
  FitSetup nuis = setup;
  for (int j = 0; j < 4; ++j) nuis.parameters.push_back({"initial.ankle@" + std::to_string(j), 0.0, -0.05, 0.05, false, false});
  const FitOutcome c = identify::Fit(nuis).run();
  ASSERT_EQ(c.report.uncertainty_method, "stride_jackknife");
  const ParameterReport& kn = c.report.parameters[0];
  std::printf("with per-stride offsets: k %.3f, SE %.3f\n", kn.value, kn.stderr_);
  EXPECT_NEAR(kn.value, 50.0, 6.0);
  EXPECT_GT(kn.stderr_, 0.6 * 6.45);
  EXPECT_LT(kn.stderr_, 1.6 * 6.45);
  // Fewer than three strides is an error before anything runs.
  FitSetup two = setup;
  two.trials.resize(2);
  EXPECT_THROW(identify::Fit{two}, std::invalid_argument);
}

TEST(Uncertainty, QuantilesOfTheJackknifeAndHeterogeneityTestsMatchAnalyticAndPublishedValues) {
  // chi2(1): the square of the normal's 0.975 quantile; chi2(2): exponential with mean 2, -2 ln 0.05;
  // past the table (Wilson-Hilferty): published 0.95 quantiles 55.758 (40) and 124.342 (100).
  EXPECT_NEAR(chi2_95(1), 1.959964 * 1.959964, 1e-3);
  EXPECT_NEAR(chi2_95(2), -2.0 * std::log(0.05), 1e-3);
  EXPECT_NEAR(chi2_95(40), 55.758, 0.05);
  EXPECT_NEAR(chi2_95(100), 124.342, 0.05);
  // t(1): tan(0.475 pi), the Cauchy's quantile; t(2): sqrt(2) q / sqrt(1 - q^2) with q = 2 * 0.975 - 1.
  EXPECT_NEAR(student_t975(1), std::tan(0.475 * M_PI), 1e-3);
  const double q = 0.95;
  EXPECT_NEAR(student_t975(2), q * std::sqrt(2.0 / (1.0 - q * q)), 1e-3);
}
