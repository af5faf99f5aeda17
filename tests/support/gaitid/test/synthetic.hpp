#pragma once
// Synthetic trials the identify tests fit: gaitid's gait pattern (60 % of the body weight on the
// stance foot) with a known truth, simulated and noised by identify::synthesize_trial.
#include "gaitid/identify/search.hpp"
#include "gaitid/identify/synthetic.hpp"

namespace gaitid::test {

/// The synthetic reference model (identify::synthetic_reference_model).
inline identify::ModelOptions base_options() { return identify::synthetic_reference_model(); }

/// gaitid's gait pattern for that truth's contact.
inline identify::Trial pattern_for(const identify::ModelOptions& truth) {
  identify::GaitPatternSpec sp;
  sp.load_fraction = 0.6;
  sp.heel = truth.heel;
  sp.forefoot = truth.forefoot;
  return identify::make_gait_pattern(sp);
}

/// A synthetic orthosis trial made with AFO stiffness k and moment scale alpha (noise in deg, seeded).
inline identify::Trial orthosis_trial(double k_true, double alpha_true, double noise_deg, unsigned seed) {
  identify::ModelOptions truth = base_options();
  truth.afo = true;
  truth.afo_k = k_true;
  truth.alpha = alpha_true;
  return identify::synthesize_trial(pattern_for(truth), truth, noise_deg, seed, "test");
}

/// The model such a trial is fitted with: the AFO worn, the rest at the truth.
inline identify::ModelOptions orthosis_fit_model() {
  identify::ModelOptions start = base_options();
  start.afo = true;
  return start;
}

/// The diagnosis tests' hidden-effect truth: the AFO worn, k 50, alpha 0.85, integrated as tightly as the
/// diagnosis compares (1e-6 / 1e-5). A test switches its hidden effect on in it.
inline identify::ModelOptions hidden_truth_options() {
  identify::ModelOptions o = orthosis_fit_model();
  o.afo_k = 50;
  o.alpha = 0.85;
  o.integrator.rtol = 1e-6;
  o.integrator.atol = 1e-5;
  return o;
}

/// The model the diagnosis tests fit such a trial with: integrated at 1e-6 / 1e-5 (the diagnosis compares
/// RMSEs a few thousandths of a degree apart), trimmed 0.03 s before toe off, the initial state from the
/// last 0.05 s of swing.
inline identify::ModelOptions hidden_fit_options() {
  identify::ModelOptions o = orthosis_fit_model();
  o.integrator.rtol = 1e-6;
  o.integrator.atol = 1e-5;
  o.end_trim = 0.03;
  o.initial_window = 0.05;
  return o;
}

/// Their baseline parameters: afo.k (log) and alpha, and the stance ankle's initial angle and rate offsets
/// from the swing window as nuisances (configs/diagnose_orthosis.yaml). With the initial state taken
/// from the noisy last 50 ms of swing and not refitted, 3 of 20 null trials named an effect (heel_drop 2,
/// heel_pad_exponent 1) that absorbed that error; with the offsets fitted, 0 of 20
/// (gaitid_detection_limits --null --seeds 20 --seed0 2000).
inline std::vector<identify::ParameterSpec> hidden_baseline_parameters() {
  return {{"afo.k", 20, 1, 300, false, true},
          {"alpha", 1.0, 0.4, 1.2, false, false},
          {"initial.ankle", 0.0, -0.05, 0.05, false, false},
          {"initial.ankle_velocity", 0.0, -1.0, 1.0, false, false}};
}

/// Their baseline search: 4 LHS starts, Levenberg-Marquardt polishes (BOBYQA's stalled in other basins
/// of (k, alpha) on some of these trials), 120 evaluations, 2 threads.
inline identify::SearchOptions hidden_search_options(unsigned seed) {
  identify::SearchOptions so;
  so.starts = 4;
  so.max_evals = 120;
  so.local_max_evals = 60;
  so.local = "lm";
  so.seed = seed;
  so.threads = 2;
  return so;
}

}  // namespace gaitid::test
