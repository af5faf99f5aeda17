// The report's numbers (identify/report.hpp, profile_likelihood.cpp): the profile interval's ends lie
// where the cost crosses the chi-square line, checked by evaluating the objective there.
#include <gtest/gtest.h>

#include <cmath>

#include "gaitid/identify/optimizer.hpp"
#include "gaitid/identify/report.hpp"
#include "gaitid/identify/search.hpp"
#include "gaitid/identify/synthetic.hpp"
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

TEST(ProfileInterval, WithOtherParametersRefittedItsEndsLieWhereAnIndependentRefitCrossesTheLine) {
  // Four free parameters (k, alpha and the two heel-strike offsets, as configs/orthosis.yaml): at each
  // end of k's and alpha's 95 % profile intervals the other three are refitted independently of the
  // report's inner polish (NLopt's SBPLX from the fit, tolerance 1e-7, at most 600 evaluations), and
  // that refit's residual sum of squares must lie on the interval's line, rss_fit + chi2(1, 0.95) s^2,
  // to 7 % of the line's rise over the fit. Measured (independent RSS - fit) / rise at k's and alpha's
  // ends with the shipped inner polish (BOBYQA, 30 evaluations a point): 0.949, 0.996, 0.994, 0.973
  // (1116 evaluations). The cost is rugged along the heel-strike rate (contact events): an inner polish
  // by Levenberg-Marquardt from the last point moved along the covariance path took half the
  // evaluations here with ends 0.948-0.998, but on the five synthetic Moore strides of cli.real_trials
  // it gave k [43.03, 50.08] (with a walk aimed at the crossing a parabola predicts, 399 evaluations
  // here, [42.97, 48.94]) where BOBYQA gives [42.38, 50.08] and an 8-start fit of alpha at each k puts
  // the line's crossings near 42.3 and 50.0 (issue 16's note). A profile whose others were not
  // refitted (a slice through the fit) ends well inside, where the refit lies far below the line
  // (0.26-0.29).
  ModelOptions truth = hidden_effect_truth();
  const Trial trial = synthesize_trial(gait_pattern_for(truth), truth, 0.3, 12, "profile test");
  auto model = std::make_shared<StanceModel>(trial, hidden_effect_fit_model());
  const Objective obj({model}, ParameterTransform(hidden_effect_baseline()));
  const SearchResult sr = run_search(obj, hidden_effect_search(12));
  ReportOptions ro;
  ro.profile_max_free = 4;
  ro.threads = 2;
  const FitReport rep = make_report(obj, sr, ro);
  const double n = rep.n_residuals;
  const double rss_fit = rep.cost_final * rep.cost_final * n, rise = 3.8415 * rep.s2;
  std::printf("fit RSS %.5f, line rise %.5f; %ld profile evaluations\n", rss_fit, rise, rep.profile_evaluations);
  const std::vector<ParameterSpec> specs = hidden_effect_baseline();
  for (int k = 0; k < 2; ++k) {
    const ParameterReport& pr = rep.parameters[static_cast<std::size_t>(k)];
    ASSERT_TRUE(pr.profiled) << pr.name;
    for (double end : {pr.profile_lo, pr.profile_hi}) {
      if (pr.profile_note.find("reaches") != std::string::npos) continue;
      std::vector<ParameterSpec> s = specs;
      for (std::size_t j = 0; j < s.size(); ++j) s[j].initial = sr.values_best[j];
      s[static_cast<std::size_t>(k)].initial = s[static_cast<std::size_t>(k)].lower = s[static_cast<std::size_t>(k)].upper = end;
      s[static_cast<std::size_t>(k)].fixed = true;
      const ParameterTransform tf(s);
      const Objective held({model}, tf);
      LocalProblem problem;
      problem.dimension = tf.n_free();
      problem.evaluate = [&](const std::vector<double>& u) { return held.evaluate_unit(u); };
      NloptSettings ns;
      ns.max_evaluations = 600;
      ns.xtol_rel = 1e-7;
      ns.initial_step = 0.02;
      const LocalResult r = NloptLocal("sbplx", ns).minimize(problem, tf.initial_unit());
      const double rss = r.cost_best * r.cost_best * n;
      std::printf("  %s end %.5g: independent refit RSS %.5f, (RSS - fit) / rise %.4f (%ld evaluations)\n", pr.name.c_str(), end, rss,
                  (rss - rss_fit) / rise, r.evaluations);
      EXPECT_NEAR((rss - rss_fit) / rise, 1.0, 0.07) << pr.name << " end " << end;
    }
  }
}
