#include "gaitid/identify/objective.hpp"

#include <cmath>

namespace gaitid::identify {

Objective::Objective(std::vector<std::shared_ptr<const StanceModel>> models, ParameterTransform transform,
                     ObjectiveOptions options)
    : models_(std::move(models)), transform_(std::move(transform)), options_(options) {
  for (const auto& s : transform_.specs()) names_.push_back(s.name);
}

Evaluation Objective::evaluate_unit(const std::vector<double>& u) const { return evaluate_values(transform_.to_values(u)); }

Evaluation Objective::evaluate_values(const std::vector<double>& values) const {
  ++evals_;
  Evaluation ev;
  const std::vector<std::string>& nm = names_;
  for (const auto& model : models_) {
    StanceSimulation sim = model->simulate(nm, values);
    const auto& meas = model->measured_ankle();
    const std::size_t n = meas.size();
    if (!sim.ok()) ev.failed = true;
    for (std::size_t k = 0; k < n; ++k) {
      double r = options_.failure_penalty_deg;
      if (k < sim.ankle.size() && std::isfinite(sim.ankle[k])) {
        r = (sim.ankle[k] - meas[k]) * 180.0 / M_PI;
        if (!std::isfinite(r) || std::abs(r) > options_.failure_penalty_deg)
          r = r >= 0 ? options_.failure_penalty_deg : -options_.failure_penalty_deg;
      }
      ev.residuals.push_back(r);
    }
    if (options_.grf_weight > 0.0 && !model->measured_grf().empty()) {
      for (std::size_t k = 0; k < n; ++k) {
        const double s = k < sim.grf_y.size() ? sim.grf_y[k] : 0.0;
        ev.residuals.push_back(options_.grf_weight * (s - model->measured_grf()[k]));
      }
    }
  }
  if (ev.failed) ++failures_;
  double ss = 0.0;
  for (double r : ev.residuals) ss += r * r;
  ev.cost = ev.residuals.empty() ? 0.0 : std::sqrt(ss / static_cast<double>(ev.residuals.size()));
  return ev;
}

}  // namespace gaitid::identify
