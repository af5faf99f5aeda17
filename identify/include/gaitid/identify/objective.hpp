#pragma once
/// \file objective.hpp
/// Error measures over one or more trials: the stance ankle angle and, where the trial measured
/// them, the stance foot's vertical and fore-aft ground reaction force, each residual divided by its
/// channel's scale sigma, with a finite penalty for simulations that fail (a rejected point, never a
/// crash). With the ankle alone (sigma 1 deg) the cost is the RMSE of the angle in degrees.
#include <Eigen/Core>
#include <atomic>
#include <memory>
#include <vector>

#include "gaitid/identify/forward_model.hpp"
#include "gaitid/identify/parameter_registry.hpp"
#include "gaitid/identify/parameters.hpp"

namespace gaitid::identify {

/// A measured series compared with the simulation at the output times.
struct ChannelOptions {
  bool use = false;
  /// Scale of its residuals: deg for the ankle angle, a fraction of body weight for forces. The
  /// residual is (simulated - measured) / sigma. With `weighting: likelihood` only the starting value.
  double sigma = 1.0;
};

enum class Channel : int { Ankle = 0, GrfY, GrfX, kCount };
const char* channel_name(Channel c);

struct ObjectiveOptions {
  double failure_penalty_deg = 45.0;  ///< residual (in sigma units) of every sample a failed simulation did not reach
  ChannelOptions ankle{true, 1.0};    ///< stance ankle angle, sigma in deg
  ChannelOptions grf_y;               ///< vertical GRF of the stance foot, sigma in body weights (where the trial has it)
  ChannelOptions grf_x;               ///< fore-aft GRF of the stance foot, sigma in body weights (where the trial has it)
  /// How the channels are weighted. "fixed": by the sigmas given. "likelihood": maximum likelihood with
  /// an unknown noise variance per channel (minimises sum_c n_c / 2 ln RSS_c), reached by refitting with
  /// each sigma set to its channel's RMSE at the last fit until they settle (identify::fit_channels):
  /// no hand weight decides how many degrees a newton is worth.
  std::string weighting = "fixed";
  const ChannelOptions& channel(Channel c) const { return c == Channel::Ankle ? ankle : c == Channel::GrfY ? grf_y : grf_x; }
  ChannelOptions& channel(Channel c) { return c == Channel::Ankle ? ankle : c == Channel::GrfY ? grf_y : grf_x; }
};

/// Where one trial's samples of one channel lie in the residual vector.
struct ResidualBlock {
  Channel channel = Channel::Ankle;
  std::size_t trial = 0, begin = 0, count = 0;
  double scale = 1.0;  ///< residual * scale = simulated - measured in the channel's unit (deg, N)
};

struct Evaluation {
  /// Root mean square of the residuals (deg for the ankle alone), penalties included; with weighting
  /// "likelihood" the channels' RMSEs' geometric mean weighted by their sample counts (exp of the
  /// profiled negative log-likelihood over N), which no choice of sigma changes but by a constant factor.
  double cost = 0.0;
  bool failed = false;            ///< at least one simulation failed
  /// In units of each channel's sigma; every trial's ankle angle first (so the angle residuals are a
  /// prefix, deg when its sigma is 1), then every trial's vertical, then fore-aft GRF.
  std::vector<double> residuals;
  std::vector<ResidualBlock> blocks;
};

/// RMSE per channel in its own unit (deg, N) over all trials' samples; NaN for a channel not used.
std::vector<double> channel_rmse(const Evaluation& e);
/// The stance ankle angle's RMSE over all trials (deg): channel_rmse's Ankle entry.
double ankle_rmse_deg(const Evaluation& e);

class Objective {
 public:
  Objective(std::vector<std::shared_ptr<const StanceModel>> models, ParameterTransform transform,
            ObjectiveOptions options = {});
  /// Evaluate at unit coordinates (free parameters). Thread-safe. `threads` > 1 simulates the trials
  /// (strides) on that many threads, for a caller with idle cores; the result does not depend on it.
  Evaluation evaluate_unit(const std::vector<double>& u, int threads = 1) const;
  /// Evaluate at each of `us` (unit coordinates), in the order given, the points on up to `threads`
  /// threads (<= 0: all cores; 1: one after another; a single point simulates its strides on them).
  std::vector<Evaluation> evaluate_units(const std::vector<std::vector<double>>& us, int threads) const;
  /// Evaluate at unit coordinates u and the residuals' Jacobian there (J: residuals x free
  /// parameters, d residual / d unit coordinate) from one simulation per trial with forward
  /// sensitivities (StanceModel::simulate_sensitivities) along each unit coordinate, moved by eps (or
  /// -eps at the upper bound) in the right-hand sides' differences. A penalised or clamped residual has
  /// a zero row. The evaluation is the sensitivity run's own (within the integrator's tolerance of
  /// evaluate_unit's). `threads` as evaluate_unit.
  Evaluation evaluate_unit_jacobian(const std::vector<double>& u, Eigen::MatrixXd& J, int threads = 1, double eps = 1e-7) const;
  /// Evaluate at full parameter values (all specs).
  Evaluation evaluate_values(const std::vector<double>& values, int threads = 1) const;
  const ParameterTransform& transform() const { return transform_; }
  const ObjectiveOptions& options() const { return options_; }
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
  /// Residuals and cost from the trials' simulations; with `ds` (their derivatives along the unit
  /// coordinates `cols[j]` of trial j) also the Jacobian J (p columns).
  Evaluation assemble(const std::vector<StanceSimulation>& sims, const std::vector<StanceDerivatives>* ds,
                      const std::vector<std::vector<int>>* cols, int p, Eigen::MatrixXd* J) const;
  mutable std::atomic<long> evals_{0}, failures_{0};
};

/// Jacobian of the residuals with respect to the unit coordinates of the free parameters at u
/// (central differences with step 2e-3, one-sided at a bound); r0 = the residuals at u.
/// `threads` (<= 0: all cores) evaluate the columns' points in parallel; the result does not depend on it.
Eigen::MatrixXd unit_jacobian(const Objective& objective, const std::vector<double>& u, const std::vector<double>& r0, int threads = 1);

/// Jacobian for intervals on a cost that may jump: a contact's stick-slip state or a touch-down
/// that happens or not (a grazing event) changes the rest of a stance discontinuously with the
/// parameters, so one side of a difference can straddle a jump. Per free parameter, one-sided
/// differences at the step and at a quarter of it on both sides; where the two full-step ones agree
/// (|f - b| <= 0.5 max(|f|, |b|)) the column is their mean (the central difference), otherwise the
/// difference with the smallest norm (the smooth side) and `jump[k]` = +1 (the jump lies above) or
/// -1 (below); 0 where they agree.
Eigen::MatrixXd jump_aware_unit_jacobian(const Objective& objective, const std::vector<double>& u, const std::vector<double>& r0,
                                         const std::vector<double>& steps, std::vector<int>& jump, int threads = 1);

}  // namespace gaitid::identify
