// tools/cli/plot: the tick algorithm and the number labels against hand-computed cases.
#include "plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace gaitid::cli::plot {
namespace {

void expect_values(const Ticks& t, const std::vector<double>& want) {
  ASSERT_EQ(t.values.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(t.values[i], want[i], 1e-12 * std::max(1.0, std::abs(want[i]))) << "tick " << i;
}

// The raw extremes of today's SVG axes (issue 17: 11.7, 6.7, 1.71, -3.29 deg).
TEST(NiceTicks, AnkleAngleRange) {
  // (11.7 + 3.29) / 5 = 2.998: the next of 1, 2, 5 x 10^n is 5; ends rounded out to -5 and 15.
  const Ticks t = nice_ticks(-3.29, 11.7, 5);
  EXPECT_DOUBLE_EQ(t.step, 5);
  EXPECT_DOUBLE_EQ(t.lo, -5);
  EXPECT_DOUBLE_EQ(t.hi, 15);
  expect_values(t, {-5, 0, 5, 10, 15});
}

TEST(NiceTicks, StepJustBelowADecade) {
  // (6.7 - 1.71) / 5 = 0.998 = 9.98 x 0.1: rounds up to 10 x 0.1 = 1.
  const Ticks t = nice_ticks(1.71, 6.7, 5);
  EXPECT_DOUBLE_EQ(t.step, 1);
  expect_values(t, {1, 2, 3, 4, 5, 6, 7});
}

TEST(NiceTicks, StepOfTwo) {
  // 0.68 / 5 = 0.136 = 1.36 x 0.1 -> 2 x 0.1.
  const Ticks t = nice_ticks(0, 0.68, 5);
  EXPECT_NEAR(t.step, 0.2, 1e-15);
  expect_values(t, {0, 0.2, 0.4, 0.6, 0.8});
}

TEST(NiceTicks, ForceInNewtons) {
  // 1800 / 5 = 360 = 3.6 x 100 -> 5 x 100.
  const Ticks t = nice_ticks(0, 1800, 5);
  EXPECT_DOUBLE_EQ(t.step, 500);
  expect_values(t, {0, 500, 1000, 1500, 2000});
}

TEST(NiceTicks, ExactStepIsKept) {
  // 1 / 5 = 0.2 exactly: the step is 0.2, not the next one up, and the ends are the data's.
  const Ticks t = nice_ticks(0, 1, 5);
  EXPECT_NEAR(t.step, 0.2, 1e-15);
  expect_values(t, {0, 0.2, 0.4, 0.6, 0.8, 1.0});
}

TEST(NiceTicks, NegativeRange) {
  // (-0.2 + 1.058) / 4 = 0.2145 -> 5 x 0.1 = 0.5; ends -1.5 and 0.
  const Ticks t = nice_ticks(-1.058, -0.2, 4);
  EXPECT_DOUBLE_EQ(t.step, 0.5);
  expect_values(t, {-1.5, -1.0, -0.5, 0.0});
  EXPECT_FALSE(std::signbit(t.values.back()));  // 0, not -0
}

TEST(NiceTicks, DegenerateRangeIsWidened) {
  // 5 .. 5 becomes 4.5 .. 5.5 (10 %): 1 / 5 = 0.2, ends 4.4 and 5.6.
  const Ticks t = nice_ticks(5, 5, 5);
  EXPECT_NEAR(t.step, 0.2, 1e-15);
  EXPECT_NEAR(t.lo, 4.4, 1e-12);
  EXPECT_NEAR(t.hi, 5.6, 1e-12);
  // 0 .. 0 becomes -1 .. 1: 2 / 5 = 0.4 -> 0.5.
  const Ticks z = nice_ticks(0, 0, 5);
  EXPECT_DOUBLE_EQ(z.step, 0.5);
  expect_values(z, {-1, -0.5, 0, 0.5, 1});
  const Ticks n = nice_ticks(std::numeric_limits<double>::quiet_NaN(), 1, 5);
  EXPECT_TRUE(std::isfinite(n.lo) && std::isfinite(n.hi) && n.hi > n.lo);
}

TEST(TightTicks, KeepTheDataRange) {
  // The same step as nice_ticks (0.2), the ends the data's, ticks only inside.
  const Ticks t = tight_ticks(0, 0.68, 5);
  EXPECT_DOUBLE_EQ(t.lo, 0);
  EXPECT_DOUBLE_EQ(t.hi, 0.68);
  expect_values(t, {0, 0.2, 0.4, 0.6});
  // 0 .. 0.86 with 4 ticks asked: 0.215 rounds up to a step of 0.5, which leaves 0 and 0.5 inside; the
  // next finer (8: 0.1075 -> 0.2) gives 0, 0.2, 0.4, 0.6, 0.8.
  const Ticks f = tight_ticks(0, 0.86, 4);
  EXPECT_NEAR(f.step, 0.2, 1e-15);
  expect_values(f, {0, 0.2, 0.4, 0.6, 0.8});
  // An end on a multiple of the step (up to rounding) is a tick.
  expect_values(tight_ticks(0, 0.6000000000000001, 3), {0, 0.2, 0.4, 0.6});
}

TEST(LogTicks, UnderThreeDecadesGetTwoAndFive) {
  // 1 .. 300: log10 300 = 2.48 decades, so 1, 2, 5 per decade, ends the enclosing ticks 1 and 500.
  const Ticks t = log_ticks(1, 300);
  EXPECT_TRUE(t.log);
  EXPECT_DOUBLE_EQ(t.lo, 1);
  EXPECT_DOUBLE_EQ(t.hi, 500);
  expect_values(t, {1, 2, 5, 10, 20, 50, 100, 200, 500});
}

TEST(LogTicks, WideRangeGetsDecades) {
  // 0.03 .. 2e4: 5.8 decades, decades only, 0.01 .. 1e5.
  const Ticks t = log_ticks(0.03, 2e4);
  expect_values(t, {0.01, 0.1, 1, 10, 100, 1e3, 1e4, 1e5});
}

TEST(TickLabel, DecimalsFollowTheStep) {
  const Ticks t = nice_ticks(0, 0.68, 5);  // step 0.2
  EXPECT_EQ(tick_label(0.6000000000000001, t), "0.6");
  EXPECT_EQ(tick_label(0, t), "0");
  const Ticks a = nice_ticks(-3.29, 11.7, 5);  // step 5
  EXPECT_EQ(tick_label(-5, a), "\xe2\x88\x92" "5");  // U+2212, not a hyphen
  EXPECT_EQ(tick_label(15, a), "15");
  const Ticks s = nice_ticks(0, 0.03, 3);  // step 0.01
  EXPECT_EQ(tick_label(0.02, s), "0.02");
}

TEST(TickLabel, LargeValuesScientific) {
  // 0 .. 3e5, step 1e5: 2 x 10^5 written with a superscript exponent.
  const Ticks t = nice_ticks(0, 3e5, 3);
  EXPECT_DOUBLE_EQ(t.step, 1e5);
  EXPECT_EQ(tick_label(2e5, t), "2\xc3\x97" "10\xe2\x81\xb5");
  EXPECT_EQ(tick_label(1e5, t), "10\xe2\x81\xb5");
  // 0 .. 1e9, step 2e8: the last tick is 10^9, not 1.0 x 10^9.
  const Ticks g = nice_ticks(0, 1e9, 5);
  EXPECT_EQ(tick_label(1e9, g), "10\xe2\x81\xb9");
  EXPECT_EQ(tick_label(4e8, g), "4\xc3\x97" "10\xe2\x81\xb8");
  const Ticks l = log_ticks(1e-5, 1e-3);
  EXPECT_EQ(tick_label(1e-4, l), "10\xe2\x81\xbb\xe2\x81\xb4");
  EXPECT_EQ(tick_label(0.5, log_ticks(0.1, 10)), "0.5");
}

TEST(Number, SignificantDigits) {
  EXPECT_EQ(number(47.2912, 4), "47.29");
  EXPECT_EQ(number(-0.32551, 4), "\xe2\x88\x92" "0.3255");
  EXPECT_EQ(number(0.85, 4), "0.85");  // trailing zeros dropped
  EXPECT_EQ(number(300, 4), "300");
  EXPECT_EQ(number(123456, 3), "1.23\xc3\x97" "10\xe2\x81\xb5");
  EXPECT_EQ(number(std::numeric_limits<double>::quiet_NaN()), "\xe2\x80\x93");
  EXPECT_EQ(number(std::numeric_limits<double>::infinity()), "\xe2\x88\x9e");
}

TEST(Escape, MarkupCharacters) { EXPECT_EQ(escape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;"); }

TEST(Axis, TitleCarriesTheUnit) {
  EXPECT_EQ((Axis{"ankle angle", "deg", {}}).title(), "ankle angle (deg)");
  EXPECT_EQ((Axis{"correlation r", "1", {}}).title(), "correlation r (\xe2\x80\x93)");
}

// The legend is laid out above the plotting area: every legend text sits above the first panel's frame.
TEST(Render, LegendAboveThePanels) {
  Chart c;
  c.title = "t";
  c.x = {"time", "s", {}};
  Panel p;
  p.y = {"angle", "deg", {}};
  for (int k = 0; k < 6; ++k) p.lines.push_back(Line("series number " + std::to_string(k), "#000", {0, 1, 2}, {0, 1, 0}));
  c.panels.push_back(p);
  const std::string svg = render(c);
  // The panel frame: the first <rect ... fill="none" stroke="#444"/> after the legend.
  const auto frame = svg.find("fill=\"none\" stroke=\"#444\"");
  ASSERT_NE(frame, std::string::npos);
  const auto ypos = svg.rfind(" y=\"", frame);
  const double frame_top = std::stod(svg.substr(ypos + 4));
  std::size_t at = 0;
  int seen = 0;
  while ((at = svg.find("font-size=\"11\">series number", at)) != std::string::npos) {
    const auto y = svg.rfind(" y=\"", at);
    EXPECT_LT(std::stod(svg.substr(y + 4)), frame_top);
    ++seen;
    ++at;
  }
  EXPECT_EQ(seen, 6);
}

}  // namespace
}  // namespace gaitid::cli::plot
