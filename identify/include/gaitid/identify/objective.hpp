#pragma once
/// \file objective.hpp
/// Error measures over one or more trials: RMSE of the stance ankle angle (deg), with a finite
/// penalty for simulations that fail (a rejected point, never a crash).
#include <Eigen/Core>
#include <atomic>
#include <memory>
#include <vector>

#include "gaitid/identify/forward_model.hpp"
#include "gaitid/identify/parameter_registry.hpp"
#include "gaitid/identify/parameters.hpp"

namespace gaitid::identify {

struct ObjectiveOptions {
  double failure_penalty_deg = 45.0;  ///< residual of every sample a failed simulation did not reach
  double grf_weight = 0.0;            ///< weight of vertical GRF residuals (deg per N) where measured
};

struct Evaluation {
  double cost = 0.0;              ///< RMSE in degrees over all trials' samples (with penalties)
  bool failed = false;            ///< at least one simulation failed
  std::vector<double> residuals;  ///< deg, all trials concatenated
};

class Objective {
 public:
  Objective(std::vector<std::shared_ptr<const StanceModel>> models, ParameterTransform transform,
            ObjectiveOptions options = {});
  /// Evaluate at unit coordinates (free parameters). Thread-safe.
  Evaluation evaluate_unit(const std::vector<double>& u) const;
  /// Evaluate at full parameter values (all specs).
  Evaluation evaluate_values(const std::vector<double>& values) const;
  const ParameterTransform& transform() const { return transform_; }
  const std::vector<std::shared_ptr<const StanceModel>>& models() const { return models_; }
  const std::vector<std::string>& names() const { return names_; }
  /// Trial j's simulation at full parameter values: the parameters without a trial suffix and those
  /// ending in "@j" (the suffix removed). Thread-safe.
  StanceSimulation simulate_trial(std::size_t j, const std::vector<double>& values) const;
  /// Trial j's model options at full parameter values (the same selection).
  ModelOptions trial_options(std::size_t j, const std::vector<double>& values) const;
  long evaluations() const { return evals_.load(); }
  long failures() const { return failures_.load(); }
 private:
  std::vector<std::shared_ptr<const StanceModel>> models_;
  ParameterTransform transform_;
  ObjectiveOptions options_;
  std::vector<std::string> names_;  ///< all parameter names, in spec order
  /// Per trial: the indices of the specs that apply to it and their names without the trial suffix,
  /// resolved to the parameter table once (trial_bindings_).
  std::vector<std::vector<std::size_t>> trial_specs_;
  std::vector<std::vector<std::string>> trial_names_;
  std::vector<ParameterBinding> trial_bindings_;
  std::vector<double> trial_values(std::size_t j, const std::vector<double>& values) const;
  mutable std::atomic<long> evals_{0}, failures_{0};
};

/// Jacobian of the residuals with respect to the unit coordinates of the free parameters at u
/// (central differences with step 2e-3, one-sided at a bound); r0 = the residuals at u.
Eigen::MatrixXd unit_jacobian(const Objective& objective, const std::vector<double>& u, const std::vector<double>& r0);

/// Jacobian for intervals on a cost that may jump: a contact's stick-slip state or a touch-down
/// that happens or not (a grazing event) changes the rest of a stance discontinuously with the
/// parameters, so one side of a difference can straddle a jump. Per free parameter, one-sided
/// differences at the step and at a quarter of it on both sides; where the two full-step ones agree
/// (|f - b| <= 0.5 max(|f|, |b|)) the column is their mean (the central difference), otherwise the
/// difference with the smallest norm (the smooth side) and `jump[k]` = +1 (the jump lies above) or
/// -1 (below); 0 where they agree.
Eigen::MatrixXd jump_aware_unit_jacobian(const Objective& objective, const std::vector<double>& u, const std::vector<double>& r0,
                                         const std::vector<double>& steps, std::vector<int>& jump);

}  // namespace gaitid::identify
