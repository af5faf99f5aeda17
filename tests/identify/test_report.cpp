// The report's numbers (identify/report.hpp, profile_likelihood.cpp): the profile interval's ends lie
// where the cost crosses the chi-square line, checked by evaluating the objective there.
#include <gtest/gtest.h>

#include <cmath>

#include "gaitid/identify/report.hpp"
#include "gaitid/identify/search.hpp"
#include "gaitid/test/synthetic.hpp"

using namespace gaitid;
using namespace gaitid::identify;
using gaitid::test::base_options;

TEST(ProfileInterval, EndsWhereTheCostCrossesTheChiSquareThresholdAndMatchesTheJacobianOnASmoothFit) {
  // One free parameter (k; alpha fixed at the truth): the profile is the cost itself, so at each end
  // of the 95 % profile interval the residual sum of squares must equal rss_fit + chi2(1, 0.95) s^2
  // (checked by evaluating the objective there, independently of the bisection); on this trial the
  // cost is close to quadratic in log k, so the Wald (Jacobian) interval must nearly agree.
  ModelOptions truth = base_options();
  truth.afo = true;
  truth.afo_k = 60;
  truth.alpha = 0.8;
  const Trial trial = synthesize_trial(gait_pattern_for(truth), truth, 0.3, 7, "test");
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
