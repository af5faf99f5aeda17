#pragma once
/// \file report.hpp
/// The fitted-parameter report, modelled on Ceres' Summary::FullReport(): settings, cost, each
/// parameter with its standard error and 95 % interval from the residual Jacobian
/// (s^2 = r^T r / (n - p)), correlations, identifiability, fit quality per stance sub-phase,
/// toe-off timing, ankle work of the muscles and energy stored and returned by the AFO.
#include <limits>
#include <atomic>
#include <cmath>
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

/// A local extremum of the vertical force: its value and when (percent of stance).
struct GrfPeak {
  double value_N = std::numeric_limits<double>::quiet_NaN();
  double time_pct = std::numeric_limits<double>::quiet_NaN();
};

/// Simulated against measured ground reaction force of the stance foot, one direction.
struct GrfComparison {
  bool measured = false;
  double rmse_N = std::numeric_limits<double>::quiet_NaN(), rmse_bw = std::numeric_limits<double>::quiet_NaN();
  double r = std::numeric_limits<double>::quiet_NaN();              ///< correlation over the window
  double bias_N = std::numeric_limits<double>::quiet_NaN();         ///< mean of simulated - measured
  double impulse_ratio = std::numeric_limits<double>::quiet_NaN();  ///< simulated / measured integral (vertical)
  /// Vertical only: first peak (max of the first half), valley (min between the peaks), second peak.
  GrfPeak peak1_measured, valley_measured, peak2_measured, peak1_simulated, valley_simulated, peak2_simulated;
};

struct SphereFit {
  std::string name;
  double radius = 0, max_depth = 0;  ///< m
  double ratio() const { return radius > 0 ? max_depth / radius : 0.0; }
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
  double body_weight_N = 0;
  std::vector<double> grf_y_measured, grf_y_simulated, grf_x_measured, grf_x_simulated;  ///< N; empty where not measured
  std::vector<std::string> sphere_names;
  std::vector<std::vector<double>> sphere_fn;  ///< per sphere and output time: normal force (N)
  std::vector<std::vector<SphereContact>> sphere_contact;  ///< per sphere and output time: free, stick, slide
  double alpha = 1.0;                          ///< the muscle-moment scale this trial was simulated with
  GrfComparison vertical, fore_aft;
  std::vector<SphereFit> spheres;
  double max_penetration_ratio = 0;            ///< largest penetration over its sphere's radius
  std::vector<std::string> warnings;           ///< physics that does not look like a person walking
};

/// The residual of one channel at the best point.
struct ChannelReport {
  std::string name, unit;  ///< ankle (deg), grf_y / grf_x (N)
  double sigma = 0;        ///< the scale its residuals were divided by (deg, N), as fitted
  double rmse = 0;         ///< over all trials, in unit
  double lag1 = 0;         ///< lag-1 autocorrelation of its residuals (pooled over trials)
  int bandwidth = 0;       ///< Newey-West lags used (0 with white-noise intervals)
  int samples = 0;
};

/// A start of the search that ended in another minimum of near-equal cost.
struct MinimumReport {
  double cost = 0;              ///< in the fit's cost units
  double delta_rss = 0;         ///< residual sum of squares above the best (s^2 units: compare with chi2(1, 0.95) = 3.84)
  std::vector<double> values;   ///< all parameters, in spec order
};

struct FitReport {
  std::vector<TrialFit> trials;
  std::vector<ParameterReport> parameters;
  std::vector<std::pair<std::string, std::string>> settings;  ///< "name", "given | used"
  std::vector<std::pair<std::string, double>> strong_correlations_values;
  std::vector<std::string> correlated_pairs;    ///< "a ~ b: r = 0.97"
  /// Correlation matrix of the free parameters' estimates (from the covariance the intervals use), in
  /// the order of `correlation_names`; NaN where a variance is zero or not finite.
  std::vector<std::string> correlation_names;
  std::vector<std::vector<double>> correlation;
  std::vector<std::string> unidentifiable;  ///< null directions of the Jacobian, or 95 % interval wider than the box
  std::vector<double> singular_values;          ///< of the scaled (unit-box) Jacobian
  std::vector<double> jacobian_steps;           ///< unit-box difference step per free parameter (the last pass: ~1 SE)
  std::vector<int> jacobian_jumps;              ///< per free parameter: +1 / -1 the cost jumps above / below within the step, 0 none
  int n_residuals = 0, n_free = 0;
  double s2 = 0;                                ///< residual variance (deg^2; sigma units with force channels)
  std::string weighting = "fixed";              ///< objective.weighting
  std::vector<ChannelReport> channels;          ///< per channel used
  /// How the intervals were computed: "white" (s^2 (J^T J)^-1: independent residuals), "ar1" (the
  /// sandwich (J^T J)^-1 J^T Sigma J (J^T J)^-1, Sigma of each trial's and channel's residual an AR(1)
  /// series with that channel's lag-1 autocorrelation, Kendall's bias correction) or "newey_west" (the
  /// same sandwich with J^T Sigma J from the scores' autocovariances, Bartlett weights, Andrews' AR(1)
  /// bandwidth; on 69-sample stances with lag-1 0.9 it stayed 1.9x too narrow, tests/identify/test_uncertainty).
  std::string uncertainty_method = "white";
  std::string uncertainty_note;
  std::vector<MinimumReport> minima;            ///< other starts' minima within chi2(1, 0.95) s^2 of the best, distinct
  std::vector<std::string> warnings;            ///< parameters at a bound, physics warnings of every trial
  double cost_initial = 0, cost_final = 0;      ///< RMSE (deg) with the ankle alone; else in sigma units
  double ankle_rmse_deg = 0;                    ///< stance ankle angle RMSE over all trials (deg)
  double ankle_rmse_initial_deg = -1;           ///< the same at the initial point (SearchResult); < 0: not known
  /// Whether the cost is the ankle angle's RMSE in deg: the ankle the one channel, fixed weighting, sigma 1
  /// deg (else the cost is in sigma units).
  bool cost_in_deg() const {
    return weighting != "likelihood" && channels.size() <= 1 && (channels.empty() || std::abs(channels.front().sigma - 1.0) < 1e-12);
  }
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
  /// Interval method: "white", "ar1", "newey_west", or "auto": white for trials gaitid synthesised (their
  /// noise is white by construction), ar1 for measured ones (the residual is model error, correlated over
  /// tens of samples: lag-1 autocorrelation 0.87-0.94 on Moore 2015 and subject01).
  std::string uncertainty = "auto";
  /// Wall time the profile may take (s); 0 = none. Fit::run gives it what search.max_time_s left.
  /// A side not finished within it, or after `cancel` is set, leaves its parameter unprofiled (noted).
  double max_time_s = 0.0;
  const std::atomic<bool>* cancel = nullptr;
};

/// A parameter's row before any interval: its spec, its value, and for a free one whether it sits at a
/// bound, judged where the search moves (`u`, its unit-box coordinate: log space for log-scaled
/// parameters, so metatarsal.k = 3.56 in [1, 3000] is 16 % of the way up, not at the lower bound).
/// `u` is not read for a fixed parameter. make_report and the diagnosis' refits share it.
ParameterReport parameter_row(const ParameterSpec& spec, double value, double u);

/// Build the report at the search's best point (adds 12 p simulations for the Jacobian, and the
/// profiles when options.profile_max_free >= p).
FitReport make_report(const Objective& objective, const SearchResult& search, const ReportOptions& options = {});
/// The Ceres-like text.
std::string full_report(const FitReport& r);
/// The source study's hand-tuned value of a parameter, or < 0.
double source_hand_tuned(const std::string& name);

}  // namespace gaitid::identify
