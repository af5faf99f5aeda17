#pragma once
/// \file residual_covariance.hpp
/// The long-run covariance of a fit's scores where the residual is correlated in time (measured trials:
/// model error, lag-1 autocorrelation 0.87-0.94 on Moore 2015 and subject01): the meat of the sandwich
/// (J^T J)^-1 S (J^T J)^-1 that the fit report's intervals use, and the variance inflation along a
/// candidate's effect that the diagnosis' profile intervals use. Internal to identify.
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "gaitid/identify/objective.hpp"

namespace gaitid::identify::detail {

/// Whether any of `models` fits a measured trial (not one gaitid synthesised, whose noise is white):
/// the rule of uncertainty "auto" in the fit report and the diagnosis.
inline bool any_measured(const std::vector<std::shared_ptr<const StanceModel>>& models) {
  for (const auto& m : models)
    if (!m->trial().synthetic) return true;
  return false;
}

struct NeweyWest {
  Eigen::MatrixXd S;            ///< p x p: the score's long-run covariance
  std::vector<double> lag1;     ///< per channel (NaN: not used)
  std::vector<int> bandwidth;   ///< per channel: lags with nonzero Bartlett weight
};

/// Residual lag-1 autocorrelation per channel and, when `sandwich`, the meat S: with `ar1` each (trial,
/// channel) block's residual an AR(1) series with the channel's lag-1 autocorrelation (bias-corrected,
/// Kendall 1954) and variance, S = J^T Sigma J; otherwise Newey-West with Bartlett weights and Andrews'
/// AR(1) plug-in bandwidth. J: residuals x free parameters (empty: the autocorrelations only).
NeweyWest newey_west(const Evaluation& e, const Eigen::MatrixXd& J, bool sandwich, bool ar1 = false);

/// Variance of free parameter `k`'s estimate under the AR(1) sandwich over its white-noise variance
/// s^2 [(J^T J)^-1]_kk (s^2 = RSS / (n - p)), at least 1: how much higher a profile's interval line
/// must rise (chi2(1, 0.95) s^2 times it, the sandwich-adjusted profile likelihood) when the residual is
/// correlated. With J one column d (a direction in residual space: the diagnosis passes a candidate's
/// effect) it is d' Sigma d / (s^2 d'd). 1 where J is empty or rank-deficient, or the residual white.
double ar1_variance_inflation(const Evaluation& e, const Eigen::MatrixXd& J, int k);

}  // namespace gaitid::identify::detail
