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
