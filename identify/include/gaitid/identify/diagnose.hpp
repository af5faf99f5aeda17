#pragma once
/// \file diagnose.hpp
/// Diagnosis of a fit: what the simulation gets wrong (residual statistics per stance sub-phase,
/// randomness tests against the noise level, correlation with physical regressors), which named
/// model extension most likely explains it (a score test along each extension's sensitivity, then a
/// warm-started refit of each), and what it buys (RMSE before -> after, Delta BIC / AIC, a
/// likelihood-ratio test, held-out trials). Knows nothing of files.
#include <algorithm>
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gaitid/core/model.hpp"
#include "gaitid/identify/objective.hpp"
#include "gaitid/identify/parameter_registry.hpp"
#include "gaitid/identify/parameters.hpp"
#include "gaitid/identify/report.hpp"
#include "gaitid/identify/search.hpp"

namespace gaitid::identify {

// The catalogue (Extension, extension_catalogue(), find_extension, ...) is derived from the parameter
// table: parameter_registry.hpp.

/// Randomness and size of a residual (deg) against the noise level.
struct ResidualStats {
  int n = 0;
  double rmse_deg = 0, bias_deg = 0;
  double lag1_autocorrelation = 0;
  double durbin_watson = 0;
  int runs = 0;             ///< sign runs about zero
  double runs_expected = 0, runs_z = 0, runs_p = 1;  ///< one-sided: too few runs = systematic
  double noise_deg = 0;     ///< the noise level compared against (given, or estimated)
  bool noise_estimated = false;  ///< from second differences (an upper bound when the residual is smooth)
  bool systematic = false;  ///< runs test rejects randomness (p < 0.001) and RMSE exceeds 1.5 x noise
};
ResidualStats residual_stats(const std::vector<double>& residual_deg, double noise_deg = 0.0);

struct RegressorCorrelation {
  std::string name, unit;
  double r = 0;             ///< Pearson correlation with the residual
  double slope = 0;         ///< least-squares deg per unit
};

/// How a baseline parameter moves when a candidate is included at its fitted value, and at the ends of
/// the candidate's own 95 % interval.
struct ParameterShift {
  std::string name;
  double baseline = 0, with_candidate = 0;  ///< model units
  double half_width = 0;   ///< the baseline's own 95 % interval on the side of the shift (profile interval where computed)
  double ratio = 0;        ///< |with_candidate - baseline| / half_width
  /// The parameter's value with the candidate held at its interval's lower and upper end (interpolated
  /// between the profile points that bracket the end; each point's baseline parameters were refitted
  /// there), and the larger of the two shifts against the interval on its side.
  double at_ci_lo = 0, at_ci_hi = 0;
  double ratio_ends = 0;
};

/// A headline parameter's range over the models the data cannot rule out (issue 13: a damper the data
/// cannot tell from none, absorbed into a stiffer spring, left the baseline's interval far from the
/// truth with a clean verdict). The baseline's 95 % interval assumes the baseline model; this range
/// widens it to every candidate model the catalogue holds, read off each candidate's profile: at every
/// profile point whose RSS lies below the candidate's own interval line (RSS_min + chi2(1, 0.95) s^2)
/// the parameter's refitted value there, widened by the baseline's half-width scaled by the square root
/// of the room left under the line (a quadratic approximation of the extended model's profile for the
/// parameter; ratio-wise for a log-scaled parameter), and the values where the profile crosses the line.
/// The union over candidates is the range of the parameter over all the fits the data cannot reject.
/// A candidate that changes what the parameter means (Extension::redefines: afo_bilinear's afo.k is the
/// dorsiflexion side only) is left out of that parameter's range.
struct RobustRange {
  std::string name;
  double value = 0, lo = 0, hi = 0;         ///< the baseline's value and 95 % interval (model units)
  double robust_lo = 0, robust_hi = 0;      ///< the range over the candidates not ruled out
  std::string lo_by, hi_by;                 ///< the candidate that set each end; empty: the baseline's own interval
  /// How much wider than the baseline's interval: (robust_hi - robust_lo) / (hi - lo).
  double widening() const { return hi > lo ? (robust_hi - robust_lo) / (hi - lo) : 1.0; }
};

/// Widen `r` by one candidate model's profile: per point, the residual sum of squares there and the
/// parameter's value refitted there. The candidate's line is min(rss) + rise (rise = chi2(1, 0.95) s^2);
/// a point at RSS q below it widens by the baseline's half-width (r.value - r.lo, r.hi - r.value; ratios
/// when `log_scale`) times sqrt((line - q) / rise), exact where the RSS is quadratic with the baseline's
/// curvature in the parameter. `by` names the candidate at the ends it moves.
void widen_robust_range(RobustRange& r, const std::vector<double>& rss, const std::vector<double>& values, double rise, bool log_scale,
                        const std::string& by);

/// The verdict's threshold calibrated by a parametric bootstrap (diagnose_bootstrap.cpp): null trials
/// simulated from the baseline fit (its simulation plus noise of the residual's level and lag-1
/// autocorrelation, per channel: an AR(1) series per trial and channel), each refitted by the baseline
/// and by every candidate along its profile points (Gauss-Newton from each point's own refit, with the
/// residual's Jacobian there, and the candidate's parameter free within the point's cell), and the
/// largest likelihood-ratio statistic over the catalogue taken per null trial. Its (1 - false_alarm)
/// quantile is the statistic a candidate must exceed: over the whole catalogue a trial without any of
/// the effects is named at that rate.
struct Calibration {
  int trials = 0;              ///< bootstrap null trials; 0 = not run (the fixed Delta BIC rule decides)
  unsigned seed = 0;
  double false_alarm = 0.05;   ///< stated family-wise rate of a verdict other than none on a null trial
  /// Likelihood-ratio statistic a candidate must exceed to be named: the quantile of the null trials'
  /// largest statistic over the catalogue.
  double threshold = 0;
  /// ... and to be flagged ('inconclusive') when it would move a headline parameter by more than its
  /// interval: the same quantile of the largest statistic among the candidates that move one that far in
  /// the null trials. Both quantiles are taken at one level, the largest at which the null trials alarm
  /// (named or flagged) no more often than false_alarm.
  double flag_threshold = 0;
  double level = 0;            ///< that level
  double threshold_named_only = 0;  ///< the (1 - false_alarm) quantile itself (no flag tier)
  double null_alarm_rate = 0;  ///< fraction of the null trials the two thresholds alarm on (<= false_alarm)
  double null_shift_rate = 0;  ///< fraction of the null trials in which some candidate moves a headline parameter past its interval
  std::vector<double> quantiles;           ///< largest statistic's 50, 90, 95 and 99 % quantiles
  std::vector<std::string> channels;       ///< the noise model, per channel: name,
  std::vector<double> noise_sigma, noise_lag1;  ///< level (deg; body weights for forces) and lag-1 autocorrelation
  std::vector<std::string> candidates;     ///< the candidates calibrated over
  std::vector<int> largest_count;          ///< per candidate: null trials in which its statistic was the largest
  std::vector<double> null_largest;        ///< the null trials' largest statistic, sorted (for p values)
  long evaluations = 0;        ///< simulations for the linearisations (the null trials themselves need none)
  double wall_s = 0;
};

/// Loading-unloading asymmetry of the stance ankle's moment-angle curve (diagnose_loop.cpp), evidence
/// for a damper the baseline lacks: the work W = integral of M d(theta) over each stance (the loop's area
/// where the curve closes), M the moment the baseline model applies at the ankle (alpha times the
/// measured moment, delayed as the model delays it, plus the baseline's AFO spring-damper at the
/// angle and its rate), once along the measured angle and once along the baseline's simulated angle.
/// Elastic elements do work that depends only on a stance's end angles; a damper c missing from the
/// model leaves measured minus simulated W near the energy it dissipates, c * integral of
/// theta_dot^2 dt (+: the measured angle took more work than the model's). Its null range: the same
/// difference with the measured angle replaced by the baseline's simulation plus AR(1) noise of the
/// ankle residual's level and lag-1 autocorrelation (the bootstrap's noise model). Evidence, not a verdict.
struct MomentLoop {
  bool computed = false;
  double work_measured_J = 0, work_simulated_J = 0;  ///< summed over the fit trials (J = N m rad)
  double difference_J = 0;                           ///< measured - simulated
  double null_lo_J = 0, null_hi_J = 0;              ///< the difference's 2.5 and 97.5 % on the null draws
  double null_mean_J = 0, null_sd_J = 0;
  double p_two_sided = 1;                            ///< rank of |difference - null mean| among the null draws
  bool outside = false;                              ///< difference outside [null_lo, null_hi]
  /// Integral of the simulated theta_dot^2 dt over the stances (rad^2/s), and the damping that would
  /// dissipate the difference along it: difference / that (N m s/rad).
  double rate_squared_integral = 0, equivalent_damping = 0;
  std::vector<double> trial_difference_J;
  double angle_loop_rad2 = 0, angle_loop_null_lo = 0, angle_loop_null_hi = 0;
  int draws = 0;
  double noise_sigma_deg = 0, noise_lag1 = 0;
};

/// The stance metatarsal joint against the trial's measured angle (from markers), which no fit uses
/// (diagnose_metatarsal.cpp): evidence for what the model's toes get wrong, no verdict rule of its own.
/// Where every fit trial measures its stance metatarsal angle and the joint is free in its model: the
/// simulated joint against the measured one (RMSE and largest angle over the stances, + dorsiflexion)
/// at the baseline fit and at each candidate's best profile point; and the baseline refitted with that
/// joint driven by the measured angle (Levenberg-Marquardt from the baseline fit; the metatarsal
/// spring's parameters fixed where no metatarsal joint is left free, since they then act on nothing).
/// The two models are not nested: the comparison is by BIC alone, the likelihood ratio over the AR(1)
/// inflation along the driven refit's effect on a measured trial (as the candidates'). On subject01 the
/// named metatarsal damper held the joint near its heel-strike angle where the markers show it
/// dorsiflexing 28 deg at push-off, and a fit with the joint driven by the markers reached an ankle
/// RMSE of 0.55 deg where the damper reached 0.91 (README).
struct MetatarsalCheck {
  bool computed = false;
  std::string note;                   ///< why not, where not computed
  double measured_peak_deg = 0;       ///< the measured joint's largest angle over the stances
  double baseline_rmse_deg = 0, baseline_peak_deg = 0;  ///< the baseline's simulated joint: RMSE against the measured, largest angle
  struct Candidate {
    std::string name;
    double rmse_deg = -1, peak_deg = 0;  ///< at its best profile point; rmse < 0: not simulated
  };
  std::vector<Candidate> candidates;  ///< the refitted candidates, catalogue order
  bool driven_ok = false;             ///< the driven refit simulated
  std::string driven_note;            ///< why not, where it did not
  std::vector<std::string> driven_fixed;  ///< baseline parameters fixed in it
  std::vector<std::string> driven_free;   ///< the first fit trial's free coordinates there (model.free of DIR/metatarsal_driven.yaml)
  std::vector<std::string> driven_names;
  std::vector<double> driven_values;  ///< its parameters (model units)
  double driven_ankle_rmse_deg = 0, baseline_ankle_rmse_deg = 0;
  std::vector<double> driven_channel_rmse, baseline_channel_rmse;  ///< deg, N, N (NaN: channel not fitted)
  double driven_lrt = 0;              ///< 2 (ln L_driven - ln L_baseline), raw; < 0: the driven fit is worse
  double driven_inflation = 1;        ///< the AR(1) variance inflation along its effect (1: white residual)
  double driven_delta_bic = 0;        ///< -lrt / inflation - (parameters fixed) ln n
  /// Ankle RMSE on the held-out trials (their joints driven by their own measured angle) at the driven
  /// refit; < 0 where there are none, or one does not measure its angle. Diagnosis::heldout_rmse_deg is the baseline's.
  double driven_heldout_rmse_deg = -1;
  /// The driven refit's BIC lies below the verdict's candidate's (named or flagged) by more than
  /// DiagnoseOptions::alternative_delta_bic: the measured joint's motion explains more than the named
  /// entry, which then stands in for it. The verdict's statement says so (the cause stands). On gaitid's
  /// synthetic trial with the truth's toes driven by a prescribed angle (tests/identify/
  /// test_diagnose_metatarsal.cpp) the catalogue named metatarsal_damping (dBIC -11.8) where the driven
  /// refit reached the noise (dBIC -245).
  bool contradicts_verdict = false;
  /// The verdict is none and the driven refit lowers BIC by more than DiagnoseOptions::min_delta_bic (the
  /// fixed rule's "very strong"): the statement says that the model's toes move otherwise than measured.
  bool unexplained = false;
  long evaluations = 0;
  double wall_s = 0;
};

/// A candidate refitted with each fit trial (stride) left out in turn (DiagnoseOptions::stride_check):
/// the stride-to-stride scatter of its value, which no model of the residual within a stride sees (on
/// Moore 2015, single strides 4-7 gave metatarsal damping c 11.9 [5.6, 22.2], 5.0 [2.8, 5.8], 45.5
/// [42.0, 47.1] and 42.9 [38.5, 47.2] N m s/rad, each interval AR(1)-adjusted). Each left-out refit is
/// the candidate's profile on the other strides, warm-started from the full baseline fit. In the
/// profile's coordinate (log space for a log-scaled parameter): the jackknife standard error se_jk
/// about the full fit's value (sqrt((n - 1)/n sum (u_(j) - u)^2): Tukey's where the estimate is smooth in
/// the data, larger where leaving out any stride moves it to another basin), and the heterogeneity statistic Q = (n - 1) se_jk^2 / se_profile^2, se_profile the full
/// profile interval's half-width over 1.96: if the strides are alike, se_jk^2 estimates se_profile^2
/// with n - 1 degrees of freedom and Q is a chi2(n - 1) variable (exactly so for equally informative
/// strides and an estimate smooth in the data; the subsets' refits' own numerical scatter adds to se_jk,
/// so Q tests the profile interval's residual model as much as the strides). Where Q exceeds its 95 %
/// quantile the strides disagree, the verdict's interval takes in the jackknife's (value +- t(n - 1)
/// se_jk), and where that holds the extension's off value the candidate does not earn its parameter.
/// Where Q does not, the profile interval stands: with three alike strides the jackknife alone (t(2) =
/// 4.3 on two degrees of freedom) held the off value of a damper twice its detection limit in 6 of 10
/// seeds. (The fit report's stride_jackknife centres on the left-out values' mean, Tukey's; here the
/// shift of that mean from the full fit is part of the disagreement.)
struct StrideCheck {
  bool done = false;
  std::vector<double> value, ci_lo, ci_hi;  ///< per left-out stride: the refit on the others (user units)
  std::vector<double> lrt, delta_bic;       ///< ... its likelihood-ratio statistic (raw) and the fixed rule's Delta BIC there
  double se_u = 0;                          ///< jackknife standard error about the full fit's value, profile coordinate
  double se_profile_u = 0;                  ///< the full profile interval's half-width / 1.96, same coordinate
  double q = 0, q_threshold = 0;            ///< heterogeneity statistic and chi2(n - 1) 0.95 quantile
  bool disagree = false;                    ///< q > q_threshold: the strides disagree beyond the profile's interval
  double t_quantile = 0;                    ///< t(n - 1) at 0.975
  double lo = 0, hi = 0;                    ///< the full fit's value +- t se_jk (user units), within the catalogue's range
  bool lo_at_bound = false, hi_at_bound = false;  ///< that end is the range's bound (not the off value): the data allow more
  double off = 0;                           ///< the extension's off value (user units)
  bool holds_off = false;                   ///< [lo, hi] holds it
  long evaluations = 0;  ///< over the left-out refits reported (value.size() of them)
  double wall_s = 0;
  /// The fit trials (strides). Fewer left-out values than this: the check stopped at the first strides
  /// (in order) whose values already reject, since every further one can only add to the jackknife's sum
  /// of squares, and so to Q and to the interval's width (stride_statistics with n_strides): the
  /// rejection is the full check's, se_u, q and [lo, hi] are lower bounds of its. The diagnosis runs the
  /// rest for the candidate its final verdict takes (its interval may take in the jackknife's).
  std::size_t strides = 0;
  bool stopped_early() const { return done && value.size() < strides; }
  /// The candidate does not earn its parameter: the strides disagree and the jackknife interval holds the off value.
  bool rejects() const { return done && disagree && holds_off; }
};

/// The check's statistics of `s` from its left-out values `s.value` and off value `s.off`: se_u,
/// se_profile_u, q, disagree, the jackknife interval and holds_off. `value`, `ci_lo`, `ci_hi` are the
/// full refit's (user units) and `lo_open`/`hi_open` say which of its ends is the refit's bound (its
/// half-width is then taken from the other side). A value that is not finite makes the strides disagree.
/// `n_strides`: the fit trials, where `s.value` holds the first of them only (0: s.value.size()); the
/// jackknife's n is then n_strides and the sum of squares the values' (a lower bound of the full one's).
/// Sets s.strides to that n.
void stride_statistics(StrideCheck& s, double value, double ci_lo, double ci_hi, bool lo_open, bool hi_open, const Extension& e,
                       std::size_t n_strides = 0);

struct CandidateResult {
  std::string name, description;
  std::string key, unit;    ///< the fitted parameter (user units)
  double score = 0;         ///< fraction of the residual sum of squares along the sensitivity (Frisch-Waugh)
  double score_chi2 = 0;    ///< score (Lagrange-multiplier) statistic against the noise level
  bool refit_ok = false;
  std::string note;
  double value = 0, stderr_ = -1, ci_lo = 0, ci_hi = 0;  ///< fitted parameter, user units
  /// The interval line's rise (chi2(1, 0.95) s^2) is multiplied by this, and delta_bic, delta_aic and
  /// lrt_p are computed from lrt divided by it (the sandwich-adjusted likelihood ratio): 1 on synthetic
  /// trials (white noise); on measured ones the AR(1) sandwich variance along the candidate's effect (the
  /// residual's change from the baseline fit to its best profile point) over the white-noise variance
  /// (the residual is model error, correlated over tens of samples), as the fit report's ar1 intervals.
  /// `lrt` itself stays the raw statistic (the bootstrap rule's).
  double interval_inflation = 1;
  std::string at_bound = "no";
  /// no | lower | upper | both: that end of the interval is where the profile stops (the catalogue's
  /// outer limit), not a crossing of the interval's line (the data allow values beyond it).
  std::string ci_open = "no";
  std::vector<ParameterReport> parameters;  ///< all refit parameters (model units)
  double rmse_deg = 0, rss = 0;
  double delta_bic = 0, delta_aic = 0, lrt = 0, lrt_p = 1;  ///< lrt: the likelihood-ratio statistic (2 Delta ln L); see interval_inflation
  /// Bootstrap p value of its statistic against the null trials' largest over the catalogue (family-wise); -1 not run.
  double bootstrap_p = -1;
  double heldout_rmse_deg = -1;   ///< < 0 when no held-out trials
  long evaluations = 0;
  double wall_s = 0;
  ResidualStats residual;
  std::vector<double> profile_values, profile_rmse_deg;  ///< the refit's profile (user units, deg)
  /// per profile point: its polish stopped far above the interval's line (16 line-rises over the best
  /// point then known) and not coming down fast enough to reach it, so its RMSE is an upper bound there
  std::vector<bool> profile_stopped;
  std::vector<double> residual_deg;                      ///< ankle residual at the refit (as Diagnosis::residual_deg)
  /// The headline parameters (every free baseline parameter but the initial.* nuisance offsets) with
  /// the candidate included at its fitted value, against the baseline and its interval.
  std::vector<ParameterShift> shifts;
  double max_shift_ratio = 0;
  std::string max_shift_parameter;
  StrideCheck strides;  ///< run for the candidate a verdict takes (DiagnoseOptions::stride_check)
};

struct Verdict {
  /// A catalogue name, "none", or "inconclusive": no candidate earns its parameter by the verdict's
  /// criterion, but one that the data favour (likelihood-ratio p below lrt_alpha shared among the
  /// candidates refitted: Bonferroni, a family-wise level) moves a headline
  /// parameter by more than that parameter's own 95 % interval, so the baseline's value cannot be read
  /// as it stands (the case issue 13 measured: hidden AFO damping c = 7 fitted as k = 114 with a clean
  /// verdict). `flagged` names that candidate; key, value, interval and RMSE after are its.
  std::string cause = "none";     ///< ... or "interrupted": the run was stopped (a signal) before its end
  std::string flagged;
  std::string statement;           ///< one sentence
  std::string key, unit;
  double value = 0, ci_lo = 0, ci_hi = 0;
  std::string ci_open = "no";      ///< as CandidateResult::ci_open
  double rmse_before_deg = 0, rmse_after_deg = 0, delta_bic = 0, lrt_p = 1;
  double lrt = 0, threshold = 0;   ///< its likelihood-ratio statistic and the one it had to exceed
  std::string rule;                ///< "bootstrap" (calibrated) or "delta_bic" (fixed)
  double heldout_before_deg = -1, heldout_after_deg = -1;
  bool systematic_left = false;    ///< the residual after the verdict is still systematic
  /// Where a candidate is named: the others that earn their parameter by the same criterion and whose
  /// Delta BIC lies within DiagnoseOptions::alternative_delta_bic of the named one's (the data do not tell
  /// them apart; best first).
  std::vector<std::string> alternatives;
  /// Candidates that earn their parameter on the fit trials together but not across strides
  /// (StrideCheck::rejects): not named. Where the verdict's own candidate was checked and its strides
  /// disagree, the interval above takes in its jackknife interval (ci_open too).
  std::vector<std::string> stride_rejected;
  /// The verdict names `entry`, or is inconclusive flagging it: either way not a clean none about it.
  bool names_or_flags(const std::string& entry) const { return cause == entry || (cause == "inconclusive" && flagged == entry); }
  /// ... or lists it among the alternatives the data do not tell from the named one.
  bool names_flags_or_lists(const std::string& entry) const {
    return names_or_flags(entry) || std::find(alternatives.begin(), alternatives.end(), entry) != alternatives.end();
  }
};

struct DiagnoseOptions {
  std::vector<std::string> candidates;  ///< empty = every applicable catalogue entry
  /// threads; local_max_evals = Levenberg-Marquardt iterations per profile point
  SearchOptions refit = [] { SearchOptions s; s.local_max_evals = 8; return s; }();
  int profile_points = 7;               ///< coarse grid of the extension parameter over its bounds (plus its off value)
  /// The fixed rule (bootstrap_trials 0): a candidate must lower BIC by more than this (Kass-Raftery
  /// "very strong") and pass the likelihood-ratio test at lrt_alpha; inconclusive at lrt_alpha shared
  /// among the candidates (Bonferroni).
  double min_delta_bic = 10.0;
  double lrt_alpha = 0.01;
  /// A named candidate's alternatives: the others that also earn their parameter, within this much of its
  /// Delta BIC (6: the upper end of Kass and Raftery's "positive" evidence; beyond it "strong").
  double alternative_delta_bic = 6.0;
  double noise_deg = 0.0;               ///< known angle noise; 0 = estimate from second differences
  /// The candidates' profile intervals and the fixed rule's statistic: "white" (the line chi2(1, 0.95) s^2
  /// above the minimum, the raw likelihood ratio), "ar1" (that rise times, and the ratio over, the AR(1)
  /// sandwich's variance inflation along the candidate's effect: CandidateResult::interval_inflation; a
  /// residual correlated in time), or "auto": white on trials gaitid synthesised, ar1 where a fit trial
  /// is measured (as the fit report's ReportOptions::uncertainty).
  std::string uncertainty = "auto";
  /// The leave-one-stride-out check of the candidate a verdict names or flags (StrideCheck): "auto"
  /// (where a fit trial is measured and there are at least 3 fit trials), "on" (at least 3 fit
  /// trials, else std::invalid_argument) or "off". A candidate the check rejects (its strides disagree
  /// and its jackknife interval holds its off value) is not named; the verdict then falls to the next,
  /// checked in turn, until one passes or none is left (each check costs about n - 1 of its refits on n
  /// strides; search.max_time_s counts them).
  std::string stride_check = "auto";
  /// A check stops at the first strides that already reject (StrideCheck::strides); false: every check
  /// refits every stride (each left-out value to read, at the cost of the refits a rejection did not need).
  bool stride_check_early_stop = true;
  /// The calibrated rule: null trials simulated from the baseline fit (Calibration); 0 = the fixed rule.
  int bootstrap_trials = 0;
  unsigned bootstrap_seed = 1;
  double false_alarm = 0.05;            ///< family-wise rate of a verdict other than none on null trials
  /// Rounds of "include the named extension and diagnose again" (diagnose_chain); 1 = one diagnosis.
  int max_rounds = 1;
  /// The metatarsal check (MetatarsalCheck): "auto" (where every fit trial measures its stance metatarsal
  /// angle and the joint is free) or "off" (not run: no evaluations, the note says so).
  std::string metatarsal_check = "auto";
};

struct Diagnosis {
  FitReport baseline;
  SearchResult baseline_search;
  std::vector<double> t, residual_deg;           ///< fit trials concatenated (simulated - measured)
  std::vector<int> trial_of_sample;
  ResidualStats residual;
  std::vector<std::vector<PhaseReport>> phases;  ///< per fit trial
  std::vector<RegressorCorrelation> regressors;
  std::vector<CandidateResult> candidates;       ///< ranked by score, highest first
  double heldout_rmse_deg = -1;                  ///< baseline on held-out trials; < 0 = none
  int n_residuals = 0, n_baseline_parameters = 0;
  Verdict verdict;
  Calibration calibration;
  MomentLoop loop;                               ///< evidence for damping: the moment-angle loop
  MetatarsalCheck metatarsal;                    ///< evidence about the toes: the metatarsal joint against its measured angle
  std::vector<RobustRange> robust;               ///< headline parameters over the candidates not ruled out
  std::vector<ParameterSpec> baseline_specs;     ///< the baseline's parameters as fitted (initial = fitted value)
  double wall_s = 0;
  long evaluations = 0;
};

/// What the chain includes where the metatarsal check finds the measured toe angle explains more than the
/// verdict's entry (MetatarsalCheck::contradicts_verdict) or than the baseline under a none verdict
/// (MetatarsalCheck::unexplained): the stance metatarsal joint driven by its measured angle, not an entry.
inline constexpr const char* kMetatarsalDriven = "metatarsal_driven";

/// The baseline's parameters of `d` at the metatarsal check's driven refit (MetatarsalCheck::driven_values
/// as initial values; the metatarsal spring and damper it fixed, driven_fixed, fixed there): the start of
/// the model with the stance metatarsal joint driven (the chain's next round, DIR/metatarsal_driven.yaml).
/// Empty where the check did not refit (not computed, or its refit's simulation failed).
std::vector<ParameterSpec> metatarsal_driven_specs(const Diagnosis& d);

/// Include the named extension and diagnose again, until nothing more earns its place.
struct DiagnosisChain {
  std::vector<Diagnosis> rounds;                 ///< the first is the diagnosis of the given baseline
  /// The extension each later round added (catalogue entry names; kMetatarsalDriven for the driven joint).
  std::vector<std::string> included;
  /// Per included step, its gain as the round that chose it measured it: ankle RMSE on the fit trials and
  /// held out (< 0: none) with it, and its Delta BIC (the verdict's refit, or the metatarsal check's driven refit).
  struct Gain {
    double rmse_after_deg = -1, heldout_after_deg = -1, delta_bic = 0;
  };
  std::vector<Gain> gains;
  std::vector<ParameterSpec> extended;           ///< the last round's parameters with their fitted values as initial
  /// The extended model's free coordinates where the chain drove the stance metatarsal joint (model.free
  /// of DIR/extended.yaml); empty: the given models' own.
  std::vector<std::string> extended_free;
  std::string stop;                              ///< why the chain stopped
};

/// Baseline fit with `baseline` parameters (search `baseline_search`), residual analysis, candidate
/// ranking and refits. `heldout` trials (may be empty) are only evaluated, never fitted.
/// `log` (may be empty) receives one line per stage.
Diagnosis diagnose(const std::vector<std::shared_ptr<const StanceModel>>& fit,
                   const std::vector<std::shared_ptr<const StanceModel>>& heldout,
                   const std::vector<ParameterSpec>& baseline, const SearchOptions& baseline_search,
                   const ObjectiveOptions& objective_options, const DiagnoseOptions& options,
                   const std::atomic<bool>* cancel = nullptr,
                   const std::function<void(const std::string&)>& log = {});

/// The verdict from a diagnosis' refits, by the rule its calibration says (calibration.trials > 0: the
/// bootstrap thresholds; 0: the fixed Delta BIC rule), with the inconclusive flag. diagnose() calls it;
/// a study may call it on a copy with calibration.trials = 0 to see what the fixed rule would have said.
void decide_verdict(Diagnosis& d, const DiagnoseOptions& opt, bool have_heldout);

/// diagnose, then while the verdict names an extension (and max_rounds allows): its parameter is added
/// to the baseline (free, within the catalogue's bounds, started at its fitted value, the other
/// parameters at the candidate's refit) and the trials are diagnosed again. Where the round's metatarsal
/// check calls the verdict's entry a stand-in for the measured toe motion (contradicts_verdict), or finds
/// that motion unexplained under a none verdict (unexplained), the next round drives the stance
/// metatarsal joint of every fit and held-out trial by its measured angle instead (kMetatarsalDriven;
/// the check's driven refit as its start) and includes no entry. The baseline search of a later round
/// starts from there (Levenberg-Marquardt, one start).
DiagnosisChain diagnose_chain(const std::vector<std::shared_ptr<const StanceModel>>& fit,
                              const std::vector<std::shared_ptr<const StanceModel>>& heldout,
                              const std::vector<ParameterSpec>& baseline, const SearchOptions& baseline_search,
                              const ObjectiveOptions& objective_options, const DiagnoseOptions& options,
                              const std::atomic<bool>* cancel = nullptr,
                              const std::function<void(const std::string&)>& log = {});

/// The moment-angle loop (MomentLoop) of `baseline`'s trials at its parameter `values`; `draws` null
/// draws of the noise, seeded by `seed`.
MomentLoop moment_loop(const Objective& baseline, const std::vector<double>& values, int draws, unsigned seed);
/// W = integral of M d(theta) by the trapezoid rule, M[k] = applied[k] + the AFO's moment at theta[k] and
/// its central-difference rate (one-sided at the ends); `afo` null for none. theta rad, M N m, W J.
double moment_angle_work(const std::vector<double>& t, const std::vector<double>& theta, const std::vector<double>& applied,
                         const core::JointSpring* afo);

/// Human-readable diagnosis (residual, regressors, candidates table, verdict).
std::string diagnosis_text(const Diagnosis& d);
/// The chain's rounds and gains, one line each.
std::string chain_text(const DiagnosisChain& c);

}  // namespace gaitid::identify
