#include "gaitid/identify/fit.hpp"

#include <stdexcept>
#include <string>

#include "gaitid/identify/stride_jackknife.hpp"

namespace gaitid::identify {

Fit::Fit(FitSetup setup) : setup_(std::move(setup)) {
  if (setup_.report.uncertainty == "stride_jackknife" && setup_.trials.size() < 3)
    throw std::invalid_argument("report.uncertainty: stride_jackknife needs at least 3 strides (trials) in the fit, found " +
                                std::to_string(setup_.trials.size()));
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
  const bool jackknife = ro.uncertainty == "stride_jackknife";
  if (jackknife) ro.uncertainty = "ar1";  // the correlations and any per-stride parameters keep the sandwich
  const Objective final_objective(models_, objective_->transform(), out.objective);
  out.report = make_report(final_objective, out.search, ro);
  if (jackknife && !out.search.interrupted && objective_->transform().n_free() > 0) {
    const StrideJackknife jk =
        stride_jackknife(models_, objective_->transform(), out.objective, out.search, setup_.search, cancel);
    apply_stride_jackknife(out.report, objective_->transform(), out.search, jk);
  }
  return out;
}

}  // namespace gaitid::identify
