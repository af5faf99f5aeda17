#pragma once
/// \file search.hpp
/// Global search (seeded Latin-hypercube multi-start, or NLopt's CRS2 / MLSL / ISRES) followed by a
/// local polish (BOBYQA or SBPLX), starts in parallel threads; same options and seed, same result.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "gaitid/identify/objective.hpp"

namespace gaitid::identify {

struct SearchOptions {
  std::string global = "lhs";     ///< lhs | crs2 | mlsl | isres | none
  std::string local = "bobyqa";   ///< bobyqa | sbplx | neldermead | lm (Levenberg-Marquardt on the residuals)
  int starts = 8;                 ///< multi-start points (lhs), including the initial point
  int max_evals = 2000;           ///< total evaluation budget
  int local_max_evals = 200;      ///< per local polish
  double max_time_s = 0.0;        ///< wall-time budget; 0 = none (a binding time budget breaks reproducibility)
  double xtol_rel = 1e-4;         ///< on the unit-box coordinates
  double ftol_abs = 1e-6;         ///< deg
  unsigned seed = 1;
  int threads = 0;                ///< 0 = hardware concurrency
  /// Levenberg-Marquardt's Jacobian (the search's polishes with local lm, the diagnosis' refits):
  /// "differences" (forward differences, one simulation per free parameter) or "sensitivities" (one
  /// simulation with forward sensitivities, Objective::evaluate_unit_jacobian).
  std::string jacobian = "differences";
};

struct StartResult {
  std::vector<double> u_start, u_best;
  double cost_start = 0.0, cost_best = 0.0;
  int evaluations = 0;
  int sensitivity_jacobians = 0;   ///< Levenberg-Marquardt Jacobians from sensitivity runs (search.jacobian)
  std::string termination;
};

struct SearchResult {
  std::vector<double> u_best;      ///< unit coordinates of the best point
  std::vector<double> values_best; ///< all parameter values at the best point
  double cost_initial = 0.0, cost_final = 0.0;
  /// The stance ankle angle's RMSE over all trials at the initial point (deg; the cost's deg only
  /// where the ankle is the one channel); < 0: not known.
  double ankle_rmse_initial_deg = -1.0;
  long evaluations = 0, failures = 0;
  long sensitivity_jacobians = 0;  ///< over all polishes (StartResult::sensitivity_jacobians)
  double wall_s = 0.0;
  std::string termination;         ///< e.g. "CONVERGENCE (xtol_rel reached in the best start)"
  bool interrupted = false;
  std::vector<StartResult> starts;
  SearchOptions options_used;
};

struct Progress {
  long evaluations;
  double best_cost;
  double rate;      ///< evaluations per second
  double elapsed_s;
  double budget_left_s;  ///< < 0 when no time budget
};

/// Run the search. `cancel` (may be null) stops it early, keeping the best point found.
/// `progress` (may be empty) is called from worker threads at most a few times a second.
SearchResult run_search(const Objective& objective, const SearchOptions& options,
                        const std::atomic<bool>* cancel = nullptr,
                        const std::function<void(const Progress&)>& progress = {});

/// A fit whose channels are weighted by likelihood (ObjectiveOptions::weighting == "likelihood").
struct ChannelFit {
  SearchResult search;             ///< the last round's result (evaluations summed over the rounds)
  ObjectiveOptions options;        ///< the sigmas the fit ended with (each channel's RMSE at the best point)
  std::vector<std::vector<double>> sigma_rounds;  ///< per round, the sigma of each channel (kCount entries; NaN unused)
  bool settled = false;            ///< the last round changed no sigma by more than 2 %
};

/// Maximum likelihood with an unknown noise variance per channel: run the search with the options'
/// sigmas (their starting values), set each channel's sigma to its RMSE at the best point, polish
/// (Levenberg-Marquardt from the best point) with the new sigmas, and repeat until no sigma changes
/// by more than 2 % (at most `max_rounds` polishes). The fixed point minimises sum_c n_c / 2 ln RSS_c:
/// its stationarity condition is the weighted least squares one with weights n_c / RSS_c. With
/// weighting "fixed" this is run_search with the options as given.
ChannelFit fit_channels(const std::vector<std::shared_ptr<const StanceModel>>& models, const ParameterTransform& transform,
                        const ObjectiveOptions& objective, const SearchOptions& options,
                        const std::atomic<bool>* cancel = nullptr,
                        const std::function<void(const Progress&)>& progress = {}, int max_rounds = 6);

}  // namespace gaitid::identify
