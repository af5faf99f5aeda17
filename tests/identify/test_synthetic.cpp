// Synthetic trials from measured ones (identify/synthetic.hpp: measured_truth_base).
#include <gtest/gtest.h>

#include <cmath>

#include "gaitid/identify/forward_model.hpp"
#include "gaitid/test/synthetic.hpp"

using namespace gaitid;
using namespace gaitid::identify;
using gaitid::test::base_options;

TEST(MeasuredTruthBase, StartsOnASampleAndReproducesItself) {
  // A "measured" trial whose stance window starts between samples (the pattern at 100 Hz, window
  // from 5.3 ms): the base must start on the next sample (10 ms), and the truth simulated on it,
  // compared at its own samples, must give back its ankle angle (independently re-simulated here).
  ModelOptions truth = base_options();
  truth.afo = true;
  truth.afo_k = 50;
  truth.alpha = 0.85;
  Trial measured = gait_pattern_for(truth);
  const double dt = measured.time[1] - measured.time[0];
  measured.stance_start = measured.time[0] + 0.53 * dt;
  const MeasuredTruthBase b = measured_truth_base(measured, truth);
  EXPECT_DOUBLE_EQ(b.trial.stance_start, measured.time[1]);
  EXPECT_DOUBLE_EQ(b.trial.stance_end, measured.stance_end);
  ModelOptions o = truth;
  o.output_dt = dt;
  const StanceModel m(b.trial, o);
  const StanceSimulation sim = m.simulate(o);
  ASSERT_TRUE(sim.ok()) << sim.message;
  const auto& A = b.trial.coordinate("ankle_r");
  double ss = 0.0, worst = 0.0;
  for (std::size_t k = 0; k < sim.t.size(); ++k) {
    const std::size_t i = static_cast<std::size_t>(std::lround((sim.t[k] - b.trial.time[0]) / dt));
    ASSERT_NEAR(b.trial.time[i], sim.t[k], 1e-9) << "comparison off the trial's samples";
    const double e = (sim.ankle[k] - A[i]) * 180.0 / M_PI;
    ss += e * e;
    worst = std::max(worst, std::abs(e));
  }
  const double rmse = std::sqrt(ss / static_cast<double>(sim.t.size()));
  EXPECT_LT(worst, 0.01) << "deg";
  EXPECT_NEAR(b.self_rmse_deg, rmse, 1e-6);
  // No sample inside the window: an error, not a trial.
  Trial empty = measured;
  empty.stance_start = empty.time.back() + dt;
  empty.stance_end = empty.stance_start + dt;
  EXPECT_THROW(measured_truth_base(empty, truth), std::runtime_error);
}
