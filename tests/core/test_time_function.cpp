// Time functions (core/time_function.hpp): the first-order lag against the closed-form responses of
// tau y' = u - y to a ramp and a step, and against a fine Runge-Kutta integration for a smooth input;
// the cubic spline's interval lookup on evenly spaced knots against the binary search.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "gaitid/core/time_function.hpp"

using namespace gaitid::core;

namespace {
/// u = 0 before t1, 1 from t1 on: piecewise constant, its one breakpoint at t1.
class Step final : public TimeFunction {
 public:
  explicit Step(double t1) : t1_(t1) {}
  TimeSample eval(double t) const override { return {t >= t1_ ? 1.0 : 0.0, 0.0, 0.0}; }
 private:
  double t1_;
};
}  // namespace

TEST(FirstOrderLag, RampResponseIsTheClosedForm) {
  // u = a + b (t - t0) sampled at 100 Hz (the spline reproduces a line), y(t0) = u(t0):
  // y = u - b tau (1 - exp(-(t - t0) / tau)).
  const double a = 2.0, b = -30.0, tau = 0.04, t0 = 0.13;
  std::vector<double> ts, xs, breaks{t0};
  for (int i = 0; i <= 100; ++i) {
    ts.push_back(0.01 * i);
    xs.push_back(a + b * (0.01 * i - t0));
    if (0.01 * i > t0) breaks.push_back(0.01 * i);
  }
  const FirstOrderLag y(std::make_shared<CubicSpline>(ts, xs), tau, breaks);
  for (double t = t0; t < 1.2; t += 0.0037) {
    const double e = std::exp(-(t - t0) / tau);
    const double u = a + b * (t - t0);
    const TimeSample s = y.eval(t);
    EXPECT_NEAR(s.x, u - b * tau * (1.0 - e), 1e-10) << t;
    EXPECT_NEAR(s.xd, b - b * e, 1e-8) << t;
    EXPECT_NEAR(s.xdd, b * e / tau, 1e-6) << t;
  }
  EXPECT_NEAR(y.value(t0 - 0.05), a + b * (-0.05), 1e-12) << "before t0: the input";
}

TEST(FirstOrderLag, StepResponseIsTheClosedForm) {
  // u = 0 then 1 at t1; y(t0) = 0: y = 1 - exp(-(t - t1) / tau) from t1 on.
  const double tau = 0.025, t0 = 0.0, t1 = 0.1;
  const FirstOrderLag y(std::make_shared<Step>(t1), tau, {t0, t1});
  EXPECT_EQ(y.value(0.05), 0.0);
  for (double t : {0.1, 0.11, 0.125, 0.2, 0.4})
    EXPECT_NEAR(y.value(t), 1.0 - std::exp(-(t - t1) / tau), 1e-14) << t;
  EXPECT_NEAR(y.value(t1 + tau), 1.0 - std::exp(-1.0), 1e-14) << "63 % after one time constant";
}

TEST(FirstOrderLag, ShiftedSplineMatchesARungeKuttaIntegration) {
  // A smooth moment-like input (two harmonics) sampled at 100 Hz, splined, shifted by 20 ms (the
  // moment_delay composition: the lag's breakpoints move with the knots), lagged by 30 ms; reference:
  // RK4 at 1e-5 s on tau y' = u(t) - y with the same spline.
  std::vector<double> ts, xs;
  for (int i = 0; i <= 120; ++i) {
    const double t = 0.01 * i;
    ts.push_back(t);
    xs.push_back(40.0 * std::sin(2 * M_PI * t / 1.1) + 15.0 * std::cos(4 * M_PI * t / 1.1 + 0.3));
  }
  const double d = 0.02, tau = 0.03, t0 = 0.205;
  auto u = std::make_shared<ShiftedFunction>(std::make_shared<CubicSpline>(ts, xs), d);
  std::vector<double> breaks{t0};
  for (double tk : ts)
    if (tk + d > t0) breaks.push_back(tk + d);
  const FirstOrderLag y(u, tau, breaks);
  double t = t0, yr = u->value(t0);
  const double h = 1e-5;
  auto f = [&](double tt, double yy) { return (u->value(tt) - yy) / tau; };
  double worst = 0.0;
  for (int k = 1; k <= 90000; ++k) {
    const double k1 = f(t, yr), k2 = f(t + h / 2, yr + h / 2 * k1), k3 = f(t + h / 2, yr + h / 2 * k2), k4 = f(t + h, yr + h * k3);
    yr += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t = t0 + k * h;
    if (k % 1000 == 0) worst = std::max(worst, std::abs(y.value(t) - yr));
  }
  EXPECT_LT(worst, 1e-8) << "N m, on an input of about 50 N m";
  EXPECT_GT(std::abs(y.value(0.6) - u->value(0.6)), 0.5) << "and the lag does something";
}

TEST(CubicSpline, EvenKnotsFindTheIntervalTheBinarySearchFinds) {
  // Evenly spaced knots take the step's index (corrected against the knots); the same knots with the
  // last one moved by a thousandth of a step take the binary search. Far from that end the two splines
  // are the same function (the end condition's influence decays by about 0.27 per knot), so at random
  // times, at the knots and a rounding error either side of them, they must agree; an interval off by
  // one evaluates a neighbouring piece, a different cubic (the data's third derivative jumps at every knot).
  const std::size_t n = 201;
  const double h = 0.01, t0 = 1.7;
  std::vector<double> t(n), x(n);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = t0 + static_cast<double>(i) * h;
    x[i] = std::sin(3.0 * t[i]) + 0.05 * u(rng);
  }
  std::vector<double> t_moved = t;
  t_moved.back() += 1e-3 * h;
  const CubicSpline even(t, x), searched(t_moved, x);
  std::vector<double> at;
  for (int k = 0; k < 2000; ++k) at.push_back(t0 - 0.05 + (100.0 * h + 0.05) * 0.5 * (1.0 + u(rng)));
  for (std::size_t i = 0; i <= 100; ++i)
    for (double e : {-1e-15, 0.0, 1e-15}) at.push_back(t[i] + e);
  for (double s : at) {
    const TimeSample a = even.eval(s), b = searched.eval(s);
    ASSERT_NEAR(a.x, b.x, 1e-9) << "t " << s;
    ASSERT_NEAR(a.xd, b.xd, 1e-7) << "t " << s;
    ASSERT_NEAR(a.xdd, b.xdd, 1e-5) << "t " << s;
  }
  // The far end and past it: the last piece, then linear extrapolation.
  EXPECT_NEAR(even.eval(t.back()).x, x.back(), 1e-12);
  EXPECT_NEAR(even.eval(t.back() + 0.1).x, x.back() + 0.1 * even.eval(t.back()).xd, 1e-9);
}

TEST(CubicSpline, NotAKnotSplineReproducesACubicOnUnevenKnots) {
  // The not-a-knot end conditions make the interpolating spline of a cubic polynomial that polynomial
  // (its third derivative is one constant): value, slope and curvature must be the closed form's at
  // random times between uneven knots, and the extrapolation past either end the tangent line.
  auto p = [](double t) { return 0.3 - 1.2 * t + 0.7 * t * t - 2.1 * t * t * t; };
  auto dp = [](double t) { return -1.2 + 1.4 * t - 6.3 * t * t; };
  auto ddp = [](double t) { return 1.4 - 12.6 * t; };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> t{-0.4}, x;
  for (int i = 0; i < 30; ++i) t.push_back(t.back() + 0.01 + 0.05 * u(rng));
  for (double ti : t) x.push_back(p(ti));
  const CubicSpline s(t, x);
  for (int k = 0; k < 500; ++k) {
    const double at = t.front() + (t.back() - t.front()) * u(rng);
    const TimeSample e = s.eval(at);
    ASSERT_NEAR(e.x, p(at), 1e-11) << "t " << at;
    ASSERT_NEAR(e.xd, dp(at), 1e-9) << "t " << at;
    ASSERT_NEAR(e.xdd, ddp(at), 1e-7) << "t " << at;
  }
  for (double end : {t.front(), t.back()}) {
    const double past = end + (end == t.front() ? -0.2 : 0.2);
    const TimeSample e = s.eval(past);
    EXPECT_NEAR(e.x, p(end) + dp(end) * (past - end), 1e-10);
    EXPECT_NEAR(e.xd, dp(end), 1e-9);
    EXPECT_EQ(e.xdd, 0.0);
  }
}
