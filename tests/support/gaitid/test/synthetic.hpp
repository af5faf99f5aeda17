#pragma once
// Synthetic trials the identify tests fit: gaitid's gait pattern (identify::gait_pattern_for) with a
// known truth, simulated and noised by identify::synthesize_trial. The diagnosis tests' hidden-effect
// protocol is identify::hidden_effect_* (synthetic.hpp), shared with the studies.
#include "gaitid/identify/search.hpp"
#include "gaitid/identify/synthetic.hpp"

namespace gaitid::test {

/// The synthetic reference model (identify::synthetic_reference_model).
inline identify::ModelOptions base_options() { return identify::synthetic_reference_model(); }

/// A synthetic orthosis trial made with AFO stiffness k and moment scale alpha (noise in deg, seeded).
inline identify::Trial orthosis_trial(double k_true, double alpha_true, double noise_deg, unsigned seed) {
  identify::ModelOptions truth = base_options();
  truth.afo = true;
  truth.afo_k = k_true;
  truth.alpha = alpha_true;
  return identify::synthesize_trial(identify::gait_pattern_for(truth), truth, noise_deg, seed, "test");
}

/// The model such a trial is fitted with: the AFO worn, the rest at the truth.
inline identify::ModelOptions orthosis_fit_model() {
  identify::ModelOptions start = base_options();
  start.afo = true;
  return start;
}

}  // namespace gaitid::test
