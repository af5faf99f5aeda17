#include "gaitid/identify/fit.hpp"

namespace gaitid::identify {

Fit::Fit(FitSetup setup) : setup_(std::move(setup)) {
  for (const auto& t : setup_.trials) models_.push_back(std::make_shared<StanceModel>(t, setup_.model));
  objective_ = std::make_unique<Objective>(models_, ParameterTransform(setup_.parameters), setup_.objective);
}

FitOutcome Fit::run(const std::atomic<bool>* cancel, const std::function<void(const Progress&)>& progress) const {
  FitOutcome out;
  ChannelFit cf = fit_channels(models_, objective_->transform(), setup_.objective, setup_.search, cancel, progress);
  out.search = std::move(cf.search);
  out.objective = cf.options;
  ReportOptions ro = setup_.report;
  if (ro.threads <= 0) ro.threads = setup_.search.threads;
  const Objective final_objective(models_, objective_->transform(), out.objective);
  out.report = make_report(final_objective, out.search, ro);
  return out;
}

}  // namespace gaitid::identify
