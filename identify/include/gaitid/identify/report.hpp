#pragma once
/// \file report.hpp
/// The fitted-parameter report, modelled on Ceres' Summary::FullReport(): settings, cost, each
/// parameter with its standard error and 95 % interval from the residual Jacobian
/// (s^2 = r^T r / (n - p)), correlations, identifiability, fit quality per stance sub-phase,
/// toe-off timing, ankle work of the muscles and energy stored and returned by the AFO.
#include <string>
#include <vector>

#include "gaitid/identify/objective.hpp"
#include "gaitid/identify/search.hpp"

namespace gaitid::identify {

struct ParameterReport {
  std::string name;
  double value = 0, initial = 0, lower = 0, upper = 0;
  bool fixed = false, log_scale = false;
  std::string at_bound = "no";                ///< no | lower | upper
  double stderr_ = -1.0;                      ///< standard error (value units); < 0 = not identifiable
  double ci_lo = 0, ci_hi = 0;                ///< 95 % interval (infinite when not identifiable)
  bool identifiable = true;
  double source_value = -1.0;                 ///< the source's hand-tuned value; < 0 = none
  bool profiled = false;                      ///< a profile-likelihood interval was computed
  double profile_lo = 0, profile_hi = 0;      ///< 95 % profile-likelihood interval (a bound where it reaches one)
  std::string profile_note;                   ///< e.g. "reaches the upper bound", "lower cost found at ..."
};

struct PhaseReport {
  std::string name;
  double from, to;    ///< fraction of stance
  double rmse_deg, bias_deg;
  int samples;
};

struct TrialFit {
  std::string name, provenance;
  bool synthetic = false, orthosis = false;
  double stance_start = 0, stance_end = 0;
  std::vector<double> t, measured_deg, simulated_deg, moment, ankle_rad, ankle_velocity, afo_moment;
  double rmse_deg = 0;
  std::vector<PhaseReport> phases;
  double toe_off_measured = 0, toe_off_simulated = -1;  ///< s; -1: no toe off inside the window
  double muscle_work_pos = 0, muscle_work_neg = 0;      ///< J: positive / negative work of alpha*M
  double muscle_work_unscaled_pos = 0, muscle_work_unscaled_neg = 0;  ///< J: same with alpha = 1
  double afo_stored = 0, afo_returned = 0;              ///< J
  bool simulation_ok = true;
  std::string simulation_message;
};

struct FitReport {
  std::vector<TrialFit> trials;
  std::vector<ParameterReport> parameters;
  std::vector<std::pair<std::string, std::string>> settings;  ///< "name", "given | used"
  std::vector<std::pair<std::string, double>> strong_correlations_values;
  std::vector<std::string> correlated_pairs;    ///< "a ~ b: r = 0.97"
  std::vector<std::string> unidentifiable;  ///< null directions of the Jacobian, or 95 % interval wider than the box
  std::vector<double> singular_values;          ///< of the scaled (unit-box) Jacobian
  std::vector<double> jacobian_steps;           ///< unit-box difference step per free parameter (the last pass: ~1 SE)
  std::vector<int> jacobian_jumps;              ///< per free parameter: +1 / -1 the cost jumps above / below within the step, 0 none
  int n_residuals = 0, n_free = 0;
  double s2 = 0;                                ///< residual variance (deg^2)
  double cost_initial = 0, cost_final = 0;      ///< RMSE (deg)
  long evaluations = 0, failures = 0;
  double wall_s = 0;
  std::string termination;
  bool interrupted = false;
  unsigned seed = 0;
  long profile_evaluations = 0;                 ///< simulations spent on profile-likelihood intervals
};

struct ReportOptions {
  /// Profile-likelihood intervals too when the fit has at most this many free parameters (0: never).
  /// The stance cost jumps where a contact event appears or vanishes, so the Jacobian's interval is
  /// the curvature of one smooth piece; the profile (each other parameter re-fitted at every value,
  /// the interval where the residual sum of squares stays within chi2(1, 0.95) s^2 of the fit's)
  /// follows the cost across the pieces.
  int profile_max_free = 0;
  int profile_inner_evals = 30;  ///< BOBYQA budget to re-fit the other parameters at one profile value
  int threads = 0;               ///< 0: all cores
};

/// Build the report at the search's best point (adds 12 p simulations for the Jacobian, and the
/// profiles when options.profile_max_free >= p).
FitReport make_report(const Objective& objective, const SearchResult& search, const ReportOptions& options = {});
/// The Ceres-like text.
std::string full_report(const FitReport& r);
/// One line: cost initial -> final, evaluations, time, termination.
std::string brief_report(const FitReport& r);
/// The source study's hand-tuned value of a parameter, or < 0.
double source_hand_tuned(const std::string& name);

}  // namespace gaitid::identify
