// The moment-angle loop (diagnose.hpp, MomentLoop): the work of the ankle moment over stance against
// a linear damper's closed form, and on synthetic orthosis trials with and without hidden AFO damping.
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
/// The hidden-effect truth with AFO damping c (0: none).
ModelOptions orthosis(double c) {
  ModelOptions o = hidden_effect_truth();
  o.afo_c = c;
  return o;
}

struct LoopCase {
  MomentLoop loop;
  double dissipated = 0;  ///< c * integral of theta_dot^2 dt along the noise-free true simulation (J)
  double k = 0, alpha = 0;
  MomentLoop at_truth;    ///< the loop with the baseline's k and alpha at the truth (no absorption)
};

/// A trial with hidden AFO damping c (0: none), 0.3 deg noise, the baseline (k, alpha) fitted without
/// the damping as diagnose's baseline would be, and the loop at that fit.
LoopCase run(double c, unsigned seed) {
  const ModelOptions truth = orthosis(c);
  const Trial pat = gait_pattern_for(truth);
  LoopCase out;
  {
    // The closed form along the true (noise-free) motion.
    const StanceModel clean(synthesize_trial(pat, truth, 0.0, seed, "clean"), truth);
    const StanceSimulation s = clean.simulate(truth);
    EXPECT_TRUE(s.ok());
    for (std::size_t k = 0; k + 1 < s.t.size(); ++k)
      out.dissipated += c * 0.5 * (s.ankle_velocity[k] * s.ankle_velocity[k] + s.ankle_velocity[k + 1] * s.ankle_velocity[k + 1]) *
                        (s.t[k + 1] - s.t[k]);
  }
  auto model = std::make_shared<StanceModel>(synthesize_trial(pat, truth, 0.3, seed, "hidden damping"), hidden_effect_fit_model());
  const std::vector<ParameterSpec> specs = hidden_effect_baseline(false);
  const Objective obj({model}, ParameterTransform(specs));
  const SearchResult r = run_search(obj, hidden_effect_search(seed));
  out.k = r.values_best[0];
  out.alpha = r.values_best[1];
  out.loop = moment_loop(obj, r.values_best, 400, 1);
  out.at_truth = moment_loop(obj, {50.0, 0.85}, 400, 1);
  std::printf("c %.1f seed %u: baseline k %.1f alpha %.3f; work measured %.4f simulated %.4f J, difference %.4f J, null 95 %% [%.4f, %.4f] "
              "(p %.3f), equivalent c %.2f; closed form c int theta_dot^2 dt %.4f J\n",
              c, seed, out.k, out.alpha, out.loop.work_measured_J, out.loop.work_simulated_J, out.loop.difference_J, out.loop.null_lo_J,
              out.loop.null_hi_J, out.loop.p_two_sided, out.loop.equivalent_damping, out.dissipated);
  std::printf("  at the true k, alpha: difference %.4f J, null 95 %% [%.4f, %.4f]\n", out.at_truth.difference_J, out.at_truth.null_lo_J,
              out.at_truth.null_hi_J);
  std::printf("  angle loop %.4g rad^2 null [%.4g, %.4g]; k x loop %.4f J; int theta_dot^2 %.4f\n", out.loop.angle_loop_rad2,
              out.loop.angle_loop_null_lo, out.loop.angle_loop_null_hi, out.k * out.loop.angle_loop_rad2, out.loop.rate_squared_integral);
  return out;
}
}  // namespace

TEST(DiagnoseLoop, LinearDamperWorkIsMinusCTimesTheIntegralOfTheRateSquared) {
  // theta = A sin(w t) over one period: a spring's work closes to zero, a damper's is -c A^2 w pi.
  const double A = 0.2, w = 2 * M_PI / 0.7, c = 3.0, k = 50.0;
  std::vector<double> t, th, zero;
  for (int i = 0; i <= 700; ++i) {
    t.push_back(0.7 * i / 700.0);
    th.push_back(A * std::sin(w * t.back()));
    zero.push_back(0.0);
  }
  core::JointSpring spring;
  spring.k = k;
  EXPECT_NEAR(moment_angle_work(t, th, zero, &spring), 0.0, 1e-9);
  core::JointSpring damper;
  damper.c = c;
  const double closed = -c * A * A * w * M_PI;
  EXPECT_NEAR(moment_angle_work(t, th, zero, &damper), closed, 1e-3 * std::abs(closed));
  // An applied moment in phase with the rate (M = m cos(w t)) does work m A w T / 2.
  std::vector<double> m;
  for (double x : t) m.push_back(2.0 * std::cos(w * x));
  EXPECT_NEAR(moment_angle_work(t, th, m, nullptr), 2.0 * A * w * 0.35, 1e-3 * 2.0 * A * w * 0.35);
}

TEST(DiagnoseLoop, HiddenAfoDampingLeavesTheLoopsOutsideTheirNullRangesAndANullTrialInside) {
  // Issue 13's absorbed case: hidden AFO damping c = 7 N m s/rad (truth k 50, alpha 0.85), seed 700.
  // Measured: the baseline absorbs the damping (k 119.8, alpha 0.771); measured - simulated work
  // -0.608 J against the null's [-0.463, 0.412] (p 0.007): outside, but NEGATIVE and nowhere near the
  // 6.90 J the damper dissipates along the true motion (c * integral of theta_dot^2 dt): the stance foot
  // on the floor sets most of the ankle's motion, so the work of the baseline's moment along the measured
  // and the simulated angle differs little even with k and alpha at the truth (0.34 J). The angle loop,
  // integral of (simulated - measured) d(measured), is +0.00109 rad^2 against [-0.00104, 0.00090]: the
  // measured angle lags as a damper makes it. Null trial (seed 101): work 0.121 J in [-0.456, 0.447],
  // angle loop -0.00035 in [-0.00122, 0.00133].
  const LoopCase damped = run(7.0, 700);
  EXPECT_TRUE(damped.loop.outside);
  EXPECT_GT(damped.loop.angle_loop_rad2, damped.loop.angle_loop_null_hi);
  EXPECT_LT(std::abs(damped.loop.difference_J), 0.5 * damped.dissipated) << "the work difference does not recover the dissipated energy";
  const LoopCase null = run(0.0, 101);
  EXPECT_FALSE(null.loop.outside);
  EXPECT_GT(null.loop.angle_loop_rad2, null.loop.angle_loop_null_lo);
  EXPECT_LT(null.loop.angle_loop_rad2, null.loop.angle_loop_null_hi);
}
