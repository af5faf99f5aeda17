#pragma once
/// \file fit.hpp
/// One fit pipeline (PINTS' controller): trials and settings -> one StanceModel per trial -> the
/// Objective -> the search -> the report's numbers (FitReport, the Summary; report.hpp formats it).
/// Used by `gaitid fit`, gaitid_coverage and the tests; the diagnosis runs its own baseline (it
/// polishes the search's best point before reporting).
#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include "gaitid/identify/objective.hpp"
#include "gaitid/identify/report.hpp"
#include "gaitid/identify/search.hpp"
#include "gaitid/identify/trial.hpp"

namespace gaitid::identify {

/// Everything a fit needs, as plain data (the config reader or a study fills it).
struct FitSetup {
  std::vector<Trial> trials;              ///< fitted together: their residuals in one objective
  ModelOptions model;                     ///< each trial's model (the parameters are set on top)
  std::vector<ParameterSpec> parameters;  ///< name@j acts on trial j only
  ObjectiveOptions objective;
  SearchOptions search;
  ReportOptions report;                   ///< report.threads <= 0: the search's threads
};

/// What a fit gives back.
struct FitOutcome {
  SearchResult search;
  FitReport report;
  ObjectiveOptions objective;  ///< the channel weights the fit ended with (weighting: likelihood re-estimates them)
  /// The best point's simulation failed on some trial (every evaluation failed, or the best cost is a
  /// failure penalty): nothing was fitted and `report` is not computed (its default values).
  bool failed = false;
  /// Why, when failed: "trial '<name>': <the simulation's message>" at the best point.
  std::string failure;
  /// Failed evaluations above this share of all make a warning in the report (and on gaitid's stderr).
  static constexpr double kFailureShareWarning = 0.2;
};

/// A fit's models and objective, built and validated once; run() searches and reports.
class Fit {
 public:
  /// Builds the models and the objective. Throws std::invalid_argument naming the parameter (unknown,
  /// bad bounds, a trial index past the trials), the trial (Trial::validate) or a model value outside
  /// its physical range (model_option_problems with each trial's stance side: a stance ankle that is
  /// not free, e = 1.5, rtol 0, ...).
  explicit Fit(FitSetup setup);
  /// The search from the parameters' initial values (with weighting "likelihood", identify::fit_channels:
  /// rounds until each channel's sigma is its RMSE), then the report at its best point with the final
  /// weights. `cancel` (may be null) stops the search early, keeping its best point; `progress` (may be
  /// empty) as run_search.
  FitOutcome run(const std::atomic<bool>* cancel = nullptr, const std::function<void(const Progress&)>& progress = {}) const;
  const Objective& objective() const { return *objective_; }
  const std::vector<std::shared_ptr<const StanceModel>>& models() const { return models_; }
  const FitSetup& setup() const { return setup_; }

 private:
  FitSetup setup_;
  std::vector<std::shared_ptr<const StanceModel>> models_;
  std::unique_ptr<Objective> objective_;
};

}  // namespace gaitid::identify
