// The search (identify/search.hpp): reproducible for a seed whatever the threads, and its
// Levenberg-Marquardt polish reaches a noise-free minimum.
#include <gtest/gtest.h>

#include <cmath>

#include "gaitid/identify/search.hpp"
#include "gaitid/test/synthetic.hpp"

using namespace gaitid;
using namespace gaitid::identify;
using gaitid::test::base_options;

namespace {
std::shared_ptr<StanceModel> orthosis_model(double k_true, double alpha_true, double noise_deg, unsigned seed) {
  return std::make_shared<StanceModel>(test::orthosis_trial(k_true, alpha_true, noise_deg, seed), test::orthosis_fit_model());
}
}  // namespace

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
