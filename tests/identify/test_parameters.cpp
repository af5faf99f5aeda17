// Parameter declarations and the unit-box transform (identify/parameters.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "gaitid/identify/parameters.hpp"
#include "gaitid/test/synthetic.hpp"

using namespace gaitid;
using namespace gaitid::identify;
using gaitid::test::base_options;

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

TEST(Parameters, LeavingATrialOutDropsItsOwnParametersAndRenumbersTheLaterOnes) {
  // Three trials: a shared stiffness, each trial's heel-strike offset, and a delay of trial 2 alone.
  const std::vector<ParameterSpec> s = {{"afo.k", 50, 1, 300, false, true},  {"initial.ankle@0", 0.01, -0.05, 0.05, false, false},
                                        {"initial.ankle@1", 0.02, -0.05, 0.05, false, false}, {"alpha", 0.8, 0.4, 1.2, false, false},
                                        {"initial.ankle@2", 0.03, -0.05, 0.05, false, false}, {"moment_delay@2", 0.01, -0.06, 0.06, false, false}};
  const std::vector<double> v = {50, 0.01, 0.02, 0.8, 0.03, 0.01};
  auto names = [](const TrialSubset& t) {
    std::vector<std::string> n;
    for (const auto& p : t.specs) n.push_back(p.name);
    return n;
  };
  const TrialSubset a = leave_trial_out(s, 1);
  EXPECT_EQ(names(a), (std::vector<std::string>{"afo.k", "initial.ankle@0", "alpha", "initial.ankle@1", "moment_delay@1"}));
  EXPECT_EQ(a.kept, (std::vector<std::size_t>{0, 1, 3, 4, 5}));
  EXPECT_EQ(a.values(v), (std::vector<double>{50, 0.01, 0.8, 0.03, 0.01}));
  EXPECT_EQ(a.specs[3].initial, 0.03) << "a renumbered parameter keeps its declaration";
  const TrialSubset b = leave_trial_out(s, 2);
  EXPECT_EQ(names(b), (std::vector<std::string>{"afo.k", "initial.ankle@0", "initial.ankle@1", "alpha"}));
  const TrialSubset c = leave_trial_out(s, 0);
  EXPECT_EQ(names(c), (std::vector<std::string>{"afo.k", "initial.ankle@0", "alpha", "initial.ankle@1", "moment_delay@1"}));
  EXPECT_EQ(c.values(v), (std::vector<double>{50, 0.02, 0.8, 0.03, 0.01}));
  const TrialSubset h = shared_parameters(s);
  EXPECT_EQ(names(h), (std::vector<std::string>{"afo.k", "alpha"}));
  EXPECT_EQ(h.values(v), (std::vector<double>{50, 0.8}));
}
