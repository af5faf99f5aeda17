#include "gaitid/identify/fit.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "gaitid/identify/parameter_registry.hpp"
#include "gaitid/identify/stride_jackknife.hpp"

namespace gaitid::identify {

Fit::Fit(FitSetup setup) : setup_(std::move(setup)) {
  if (setup_.report.uncertainty == "stride_jackknife" && setup_.trials.size() < 3)
    throw std::invalid_argument("report.uncertainty: stride_jackknife needs at least 3 strides (trials) in the fit, found " +
                                std::to_string(setup_.trials.size()));
  for (const auto& t : setup_.trials) {
    const auto problems = model_option_problems(setup_.model, t.stance_side);
    if (!problems.empty()) throw std::invalid_argument("trial '" + t.name + "': " + problems.front().text());
  }
  for (const auto& t : setup_.trials) models_.push_back(std::make_shared<StanceModel>(t, setup_.model));
  objective_ = std::make_unique<Objective>(models_, ParameterTransform(setup_.parameters), setup_.objective);
}

FitOutcome Fit::run(const std::atomic<bool>* cancel, const std::function<void(const Progress&)>& progress) const {
  FitOutcome out;
  ChannelFit cf = fit_channels(models_, objective_->transform(), setup_.objective, setup_.search, cancel, progress);
  out.search = std::move(cf.search);
  out.objective = cf.options;
  // The best point must be a simulation, not a penalty: otherwise nothing was fitted.
  if (out.search.values_best.empty()) {
    out.failed = true;
    out.failure = "the search evaluated no point";
    return out;
  }
  for (std::size_t j = 0; j < models_.size() && !out.failed; ++j) {
    const StanceSimulation sim = objective_->simulate_trial(j, out.search.values_best);
    if (sim.ok()) continue;
    out.failed = true;
    out.failure = "trial '" + models_[j]->trial().name + "': " + std::string(core::to_string(sim.status)) + (sim.message.empty() ? "" : ": " + sim.message);
  }
  if (out.failed) return out;
  ReportOptions ro = setup_.report;
  if (ro.threads <= 0) ro.threads = setup_.search.threads;
  const bool jackknife = ro.uncertainty == "stride_jackknife";
  if (jackknife) ro.uncertainty = "ar1";  // the correlations and any per-stride parameters keep the sandwich
  ro.cancel = cancel;
  // search.max_time_s bounds the whole fit: the profile gets what the search left (at least a moment,
  // so that a budget the search used up cuts the profile at its first point).
  if (setup_.search.max_time_s > 0.0) ro.max_time_s = std::max(1e-9, setup_.search.max_time_s - out.search.wall_s);
  const Objective final_objective(models_, objective_->transform(), out.objective);
  out.report = make_report(final_objective, out.search, ro);
  if (jackknife && !out.search.interrupted && objective_->transform().n_free() > 0) {
    const StrideJackknife jk =
        stride_jackknife(models_, objective_->transform(), out.objective, out.search, setup_.search, cancel);
    apply_stride_jackknife(out.report, objective_->transform(), out.search, jk);
  }
  const long n = out.search.evaluations, f = out.search.failures;
  if (n > 0 && static_cast<double>(f) > FitOutcome::kFailureShareWarning * static_cast<double>(n)) {
    char b[200];
    std::snprintf(b, sizeof b, "%ld of %ld evaluations (%.0f %%) failed to simulate: the search saw a penalty, not the model, over much of the box",
                  f, n, 100.0 * static_cast<double>(f) / static_cast<double>(n));
    out.report.warnings.insert(out.report.warnings.begin(), b);
  }
  return out;
}

}  // namespace gaitid::identify
