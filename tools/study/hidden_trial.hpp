#pragma once
/// \file hidden_trial.hpp
/// The hidden-effect trials of the diagnosis studies (gaitid_detection_limits, gaitid_lr_calibration),
/// as in tests/identify/test_diagnose.cpp: gaitid's gait pattern with the AFO worn (k = 50,
/// alpha = 0.85), one catalogue extension on at a given magnitude, integrated at 1e-6 / 1e-5; the fit
/// model trims 0.03 s before toe off and takes the initial state from the last 0.05 s of swing.
#include <string>

#include "gaitid/identify/diagnose.hpp"
#include "gaitid/identify/synthetic.hpp"

namespace gaitid::study {

/// The synthetic reference model with the AFO worn, integrated as tightly as the diagnosis compares.
inline identify::ModelOptions hidden_base_options() {
  identify::ModelOptions o = identify::synthetic_reference_model();
  o.afo = true;
  o.integrator.rtol = 1e-6;
  o.integrator.atol = 1e-5;
  return o;
}

/// The truth: AFO k = 50, alpha = 0.85, `e` on at `magnitude` (user units).
inline identify::ModelOptions hidden_truth(const identify::Extension& e, double magnitude) {
  identify::ModelOptions truth = hidden_base_options();
  truth.afo_k = 50;
  truth.alpha = 0.85;
  identify::enable_extension(truth, e, magnitude);
  return truth;
}

/// gaitid's gait pattern for that truth's contact (60 % of the body weight on the stance foot).
inline identify::Trial hidden_pattern(const identify::ModelOptions& truth) {
  identify::GaitPatternSpec sp;
  sp.load_fraction = 0.6;
  sp.heel = truth.heel;
  sp.forefoot = truth.forefoot;
  return identify::make_gait_pattern(sp);
}

/// The model the diagnosis fits the trial with.
inline identify::ModelOptions hidden_fit_options() {
  identify::ModelOptions fo = hidden_base_options();
  fo.end_trim = 0.03;
  fo.initial_window = 0.05;
  return fo;
}

}  // namespace gaitid::study
