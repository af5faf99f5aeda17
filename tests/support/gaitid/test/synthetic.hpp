#pragma once
// Synthetic trials the identify tests fit: gaitid's gait pattern (60 % of the body weight on the
// stance foot) with a known truth, simulated and noised by identify::synthesize_trial.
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

}  // namespace gaitid::test
