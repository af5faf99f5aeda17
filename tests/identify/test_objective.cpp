// The objective (identify/objective.hpp): per-trial parameters act on their trial alone, and a failed
// simulation is a penalised point, not a crash.
#include <gtest/gtest.h>

#include <cmath>

#include "gaitid/identify/objective.hpp"
#include "gaitid/identify/report.hpp"
#include "gaitid/identify/search.hpp"
#include "gaitid/test/synthetic.hpp"

using namespace gaitid;
using namespace gaitid::identify;
using gaitid::test::base_options;

TEST(PerTrialParameters, ASuffixedParameterActsOnItsTrialOnly) {
  // initial.ankle@1 offsets the heel-strike angle of trial 1 alone: its first sample (the initial
  // state) moves by exactly the offset, trial 0 does not move at all; an index past the trials and a
  // malformed suffix are errors that name the parameter.
  ModelOptions o = base_options();
  auto m0 = std::make_shared<StanceModel>(synthesize_trial(gait_pattern_for(o), o, 0.0, 1, "test"), o);
  auto m1 = std::make_shared<StanceModel>(synthesize_trial(gait_pattern_for(o), o, 0.0, 2, "test"), o);
  Objective obj({m0, m1}, ParameterTransform({{"initial.ankle@1", 0.0, -0.05, 0.05, false, false}}));
  const Evaluation a = obj.evaluate_values({0.0}), b = obj.evaluate_values({0.02});
  ASSERT_FALSE(a.failed || b.failed);
  const std::size_t n0 = m0->measured_ankle().size();
  for (std::size_t k = 0; k < n0; ++k) ASSERT_EQ(a.residuals[k], b.residuals[k]) << "trial 0, sample " << k;
  EXPECT_NEAR(b.residuals[n0] - a.residuals[n0], 0.02 * 180.0 / M_PI, 1e-9) << "trial 1's initial state";
  EXPECT_GT(std::abs(b.residuals[n0 + 10] - a.residuals[n0 + 10]), 1e-3);
  auto message = [&](const std::string& name) {
    try {
      Objective bad({m0, m1}, ParameterTransform({{name, 0.0, -0.05, 0.05, false, false}}));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("initial.ankle@2").find("parameters.initial.ankle@2: trial index 2, but the fit has 2 trial(s)"), std::string::npos);
  EXPECT_NE(message("initial.ankle@x").find("expected a trial index"), std::string::npos);
  EXPECT_NE(message("initial.ankel@0").find("did you mean 'initial.ankle'"), std::string::npos);
  try {
    Objective both({m0, m1}, ParameterTransform({{"initial.ankle", 0.0, -0.05, 0.05, false, false},
                                                 {"initial.ankle@0", 0.0, -0.05, 0.05, false, false}}));
    ADD_FAILURE() << "a shared and a per-trial initial.ankle for trial 0 must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("already set by parameters.initial.ankle"), std::string::npos) << e.what();
  }
  // The report simulates each trial with its own parameters too.
  SearchOptions so;
  so.global = "none";
  so.local = "lm";
  so.max_evals = 30;
  so.threads = 1;
  Objective fit({m0, m1}, ParameterTransform({{"initial.ankle@1", 0.01, -0.05, 0.05, false, false}}));
  const FitReport rep = make_report(fit, run_search(fit, so));
  ASSERT_EQ(rep.trials.size(), 2u);
  // Trial 0's residuals do not depend on initial.ankle@1: the fit must land where a fit of the shared
  // initial.ankle to trial 1 alone lands.
  Objective alone({m1}, ParameterTransform({{"initial.ankle", 0.01, -0.05, 0.05, false, false}}));
  const SearchResult ra = run_search(alone, so);
  EXPECT_NEAR(rep.parameters[0].value, ra.values_best[0], 5e-4);
  EXPECT_LT(std::abs(rep.parameters[0].value), 0.005) << "noise-free: near the measured state";
  EXPECT_NEAR(rep.trials[1].simulated_deg[0] - rep.trials[0].simulated_deg[0], rep.parameters[0].value * 180.0 / M_PI, 1e-9)
      << "the report's curve of trial 1 carries its own offset; trial 0's none";
}

TEST(Objective, FailedSimulationIsARejectedPointNotACrash) {
  ModelOptions truth = base_options();
  Trial trial = synthesize_trial(gait_pattern_for(truth), truth, 0.3, 7, "test");
  ModelOptions o = base_options();
  o.integrator.max_steps = 20;  // cannot finish: every evaluation fails
  auto model = std::make_shared<StanceModel>(trial, o);
  Objective obj({model}, ParameterTransform({{"contact.heel.cN", 1e6, 1e5, 1e7, false, true}}));
  const Evaluation ev = obj.evaluate_values({1e6});
  EXPECT_TRUE(ev.failed);
  EXPECT_TRUE(std::isfinite(ev.cost));
  EXPECT_GT(ev.cost, 10.0);
  EXPECT_EQ(obj.failures(), 1);
}

TEST(Objective, StridesSimulatedOnThreadsGiveEachStrideAloneInTrialOrder) {
  // evaluate_unit(u, threads) simulates the strides side by side: its residuals must be, bit for bit,
  // each stride's own objective's residuals one after another, as the serial call gives them.
  ModelOptions o = base_options();
  std::vector<std::shared_ptr<const StanceModel>> ms;
  for (unsigned s : {1u, 2u, 3u}) ms.push_back(std::make_shared<StanceModel>(synthesize_trial(gait_pattern_for(o), o, 0.2, s, "test"), o));
  const std::vector<ParameterSpec> specs{{"contact.heel.cN", 2e6, 1e5, 1e8, false, true}, {"initial.ankle", 0.01, -0.05, 0.05, false, false}};
  const Objective all(ms, ParameterTransform(specs));
  const std::vector<double> u = all.transform().initial_unit();
  const Evaluation serial = all.evaluate_unit(u), threaded = all.evaluate_unit(u, 3);
  std::vector<double> concatenated;
  for (const auto& m : ms) {
    const Evaluation e = Objective({m}, ParameterTransform(specs)).evaluate_unit(u);
    ASSERT_FALSE(e.failed);
    concatenated.insert(concatenated.end(), e.residuals.begin(), e.residuals.end());
  }
  ASSERT_EQ(threaded.residuals.size(), concatenated.size());
  for (std::size_t i = 0; i < concatenated.size(); ++i) {
    ASSERT_EQ(threaded.residuals[i], concatenated[i]) << "residual " << i;
    ASSERT_EQ(serial.residuals[i], concatenated[i]) << "residual " << i;
  }
  EXPECT_EQ(threaded.cost, serial.cost);
  EXPECT_EQ(threaded.blocks.size(), 3u);
}

TEST(Objective, AnkleRmseIsTheSimulatedMinusMeasuredAngleInDegreesPooledOverTrialsWhateverItsSigma) {
  // ankle_rmse_deg (channel_rmse's ankle entry) against the RMS of each trial's own simulation minus
  // its measured angle, in degrees, pooled over two strides: with sigma 2 deg the residuals are half
  // those degrees and the cost is in sigma units, the RMSE still in degrees.
  ModelOptions o = base_options();
  std::vector<std::shared_ptr<const StanceModel>> ms;
  for (unsigned s : {4u, 5u}) ms.push_back(std::make_shared<StanceModel>(synthesize_trial(gait_pattern_for(o), o, 0.5, s, "test"), o));
  ObjectiveOptions oo;
  oo.ankle.sigma = 2.0;
  const std::vector<ParameterSpec> specs{{"afo.k", 35.0, 1.0, 300.0, false, true}};
  const Objective obj(ms, ParameterTransform(specs), oo);
  const Evaluation e = obj.evaluate_values({35.0});
  ASSERT_FALSE(e.failed);
  double ss = 0.0;
  std::size_t n = 0;
  for (const auto& m : ms) {
    const StanceSimulation sim = m->simulate({"afo.k"}, {35.0});
    ASSERT_TRUE(sim.ok());
    ASSERT_EQ(sim.ankle.size(), m->measured_ankle().size());
    for (std::size_t k = 0; k < sim.ankle.size(); ++k) {
      const double d = (sim.ankle[k] - m->measured_ankle()[k]) * 180.0 / M_PI;
      ss += d * d;
      ++n;
    }
  }
  const double expected = std::sqrt(ss / static_cast<double>(n));
  EXPECT_GT(expected, 0.3) << "0.5 deg noise on the angle";
  EXPECT_NEAR(ankle_rmse_deg(e), expected, 1e-9 * expected);
  EXPECT_NEAR(e.cost, expected / 2.0, 1e-9 * expected) << "the cost in sigma units";
  const std::vector<double> c = channel_rmse(e);
  EXPECT_TRUE(std::isnan(c[static_cast<std::size_t>(Channel::GrfY)])) << "a channel not in the objective";
}

TEST(Objective, SensitivityJacobianMatchesCentralDifferencesOfTheResiduals) {
  // The Jacobian from one simulation per stride with forward sensitivities against central
  // differences of whole evaluations (step 1e-4 on the unit box, no contact event gained or lost over
  // it on these points): two strides of the hidden-effect orthosis trial (0.3 deg noise), the baseline
  // (afo.k, alpha and the heel-strike offsets, stride 1's own), the floor offset (its events' times
  // move with it) and the AFO damper; the ankle angle and the vertical force.
  const ModelOptions truth = hidden_effect_truth();
  ModelOptions fit = hidden_effect_fit_model();
  fit.integrator.rtol = 1e-8;  // both sides tight: at the default 1e-5 the differences' own noise is
  fit.integrator.atol = 1e-9;  // about 2 (ankle) and 25 (force) per unit coordinate at this step
  fit.integrator.atol_tangential = 1e-11;
  std::vector<std::shared_ptr<const StanceModel>> ms;
  for (unsigned s : {11u, 12u}) ms.push_back(std::make_shared<StanceModel>(synthesize_trial(gait_pattern_for(truth), truth, 0.3, s, "test"), fit));
  std::vector<ParameterSpec> specs = hidden_effect_baseline(false);
  specs.push_back({"initial.ankle@0", -0.005, -0.05, 0.05, false, false});
  specs.push_back({"initial.ankle@1", 0.01, -0.05, 0.05, false, false});
  specs.push_back({"initial.ankle_velocity", 0.1, -1.0, 1.0, false, false});
  specs.push_back({"ground_offset", -0.002, -0.02, 0.02, false, false});
  specs.push_back({"afo.c", 1.0, 0.0, 10.0, false, false});
  ObjectiveOptions oo;
  oo.grf_y = {true, 0.05};
  oo.grf_x = {true, 0.05};
  Objective obj(ms, ParameterTransform(specs), oo);
  const std::vector<double> u = obj.transform().initial_unit();
  Eigen::MatrixXd J;
  const Evaluation e = obj.evaluate_unit_jacobian(u, J, 2);
  const Evaluation plain = obj.evaluate_unit(u);
  ASSERT_FALSE(e.failed || plain.failed);
  ASSERT_EQ(e.residuals.size(), plain.residuals.size());
  ASSERT_EQ(J.rows(), static_cast<Eigen::Index>(plain.residuals.size()));
  ASSERT_EQ(J.cols(), obj.transform().n_free());
  bool grf = false;
  for (const auto& b : e.blocks) grf = grf || b.channel != Channel::Ankle;
  EXPECT_TRUE(grf) << "the synthetic strides measure the forces";
  double dr = 0;
  for (std::size_t i = 0; i < e.residuals.size(); ++i) dr = std::max(dr, std::abs(e.residuals[i] - plain.residuals[i]));
  std::printf("sensitivity run against a plain one: max |residual difference| %.3g sigma\n", dr);
  EXPECT_LT(dr, 1e-3);
  const double h = 1e-4;
  for (int k = 0; k < J.cols(); ++k) {
    std::vector<double> up = u, um = u;
    up[static_cast<std::size_t>(k)] += h;
    um[static_cast<std::size_t>(k)] -= h;
    const Evaluation a = obj.evaluate_unit(up), b = obj.evaluate_unit(um);
    Eigen::VectorXd fd(J.rows());
    for (Eigen::Index i = 0; i < J.rows(); ++i) fd(i) = (a.residuals[static_cast<std::size_t>(i)] - b.residuals[static_cast<std::size_t>(i)]) / (2 * h);
    const double err = (J.col(k) - fd).norm() / fd.norm();
    std::printf("%-22s |J| %.4g  relative difference %.3g\n", specs[static_cast<std::size_t>(obj.transform().free_indices()[static_cast<std::size_t>(k)])].name.c_str(),
                fd.norm(), err);
    // Measured: 3e-4 to 1e-3 where the column is large; the differences' own noise in the force
    // channel (about 0.1 to 0.2 per stride at rtol 1e-8) dominates the small ones (initial.ankle_velocity
    // |J| 2.7: 0.15).
    ASSERT_GT(fd.norm(), 2.0) << "column " << k << ": a column this small would pass on the slack alone";
    EXPECT_LT((J.col(k) - fd).norm(), 1e-2 * fd.norm() + 0.3) << "column " << k << ", relative difference " << err;
  }
}
