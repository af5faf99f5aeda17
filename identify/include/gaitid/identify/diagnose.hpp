#pragma once
/// \file diagnose.hpp
/// Diagnosis of a fit: what the simulation gets wrong (residual statistics per stance sub-phase,
/// randomness tests against the noise level, correlation with physical regressors), which named
/// model extension most likely explains it (a score test along each extension's sensitivity, then a
/// warm-started refit of each), and what it buys (RMSE before -> after, Delta BIC / AIC, a
/// likelihood-ratio test, held-out trials). Knows nothing of files.
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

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

/// How a baseline parameter moves when a candidate is included at its fitted value.
struct ParameterShift {
  std::string name;
  double baseline = 0, with_candidate = 0;  ///< model units
  double half_width = 0;   ///< the baseline's own 95 % interval on the side of the shift (profile interval where computed)
  double ratio = 0;        ///< |with_candidate - baseline| / half_width
};

struct CandidateResult {
  std::string name, description;
  std::string key, unit;    ///< the fitted parameter (user units)
  double score = 0;         ///< fraction of the residual sum of squares along the sensitivity (Frisch-Waugh)
  double score_chi2 = 0;    ///< score (Lagrange-multiplier) statistic against the noise level
  bool refit_ok = false;
  std::string note;
  double value = 0, stderr_ = -1, ci_lo = 0, ci_hi = 0;  ///< fitted parameter, user units
  std::string at_bound = "no";
  std::vector<ParameterReport> parameters;  ///< all refit parameters (model units)
  double rmse_deg = 0, rss = 0;
  double delta_bic = 0, delta_aic = 0, lrt = 0, lrt_p = 1;
  double heldout_rmse_deg = -1;   ///< < 0 when no held-out trials
  long evaluations = 0;
  double wall_s = 0;
  ResidualStats residual;
  std::vector<double> profile_values, profile_rmse_deg;  ///< the refit's profile (user units, deg)
  std::vector<double> residual_deg;                      ///< ankle residual at the refit (as Diagnosis::residual_deg)
  /// The headline parameters (every free baseline parameter but the initial.* nuisance offsets) with
  /// the candidate included at its fitted value, against the baseline and its interval.
  std::vector<ParameterShift> shifts;
  double max_shift_ratio = 0;
  std::string max_shift_parameter;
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
  double rmse_before_deg = 0, rmse_after_deg = 0, delta_bic = 0, lrt_p = 1;
  double heldout_before_deg = -1, heldout_after_deg = -1;
  bool systematic_left = false;    ///< the residual after the verdict is still systematic
};

struct DiagnoseOptions {
  std::vector<std::string> candidates;  ///< empty = every applicable catalogue entry
  /// threads; local_max_evals = Levenberg-Marquardt iterations per profile point
  SearchOptions refit = [] { SearchOptions s; s.local_max_evals = 8; return s; }();
  int profile_points = 7;               ///< coarse grid of the extension parameter over its bounds (plus its off value)
  double min_delta_bic = 10.0;          ///< a candidate must lower BIC by more than this (Kass-Raftery "very strong")
  double lrt_alpha = 0.01;              ///< and pass the likelihood-ratio test at this level
  double noise_deg = 0.0;               ///< known angle noise; 0 = estimate from second differences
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
  double wall_s = 0;
  long evaluations = 0;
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

/// Human-readable diagnosis (residual, regressors, candidates table, verdict).
std::string diagnosis_text(const Diagnosis& d);

}  // namespace gaitid::identify
