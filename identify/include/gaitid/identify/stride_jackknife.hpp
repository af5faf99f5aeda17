#pragma once
/// \file stride_jackknife.hpp
/// Intervals from the scatter between strides (report.uncertainty: stride_jackknife). On measured data
/// the residual is model error: correlated within a stride (which the AR(1) sandwich accounts for) and
/// different from stride to stride (which nothing within one stride can see: single-stride fits of Moore
/// 2015 scatter 1.4-5.9 times their AR(1) or profile standard errors). A fit of n >= 3 strides is refitted
/// n times with one stride left out (the fit's own search, its first start at the full fit's best point,
/// the full fit's channel weights fixed: n times the search's cost); Tukey's jackknife variance (n - 1)/n sum (theta_(j) - mean)^2 per parameter, in the
/// search's coordinates (log space for log-scaled ones), with Student's t(n - 1) quantile for the interval.
#include <atomic>
#include <memory>
#include <vector>

#include "gaitid/identify/objective.hpp"
#include "gaitid/identify/report.hpp"
#include "gaitid/identify/search.hpp"

namespace gaitid::identify {

struct StrideJackknife {
  bool done = false, interrupted = false;
  std::vector<std::vector<double>> u_left_out;       ///< per left-out stride: the refit in the full fit's unit coordinates
  std::vector<std::vector<double>> values_left_out;  ///< ... and its parameter values (spec order)
  std::vector<double> se_u;                          ///< per free parameter: jackknife standard error, unit coordinates
  std::vector<bool> per_trial_only;                  ///< per free parameter: acts on one stride (@j): no jackknife
  double t_quantile = 0.0;                           ///< t(n - 1) at 0.975
  long evaluations = 0;
  double wall_s = 0.0;
};

/// Student's t distribution's 0.975 quantile for `dof` degrees of freedom (1.96 past 30).
double student_t975(int dof);
/// The chi-square distribution's 0.95 quantile for `dof` degrees of freedom (Wilson-Hilferty past 30).
double chi2_95(int dof);

/// The n leave-one-out refits. Throws std::invalid_argument with fewer than 3 trials. `cancel` stops it
/// (interrupted = true, done = false).
StrideJackknife stride_jackknife(const std::vector<std::shared_ptr<const StanceModel>>& models,
                                 const ParameterTransform& transform, const ObjectiveOptions& objective,
                                 const SearchResult& full, const SearchOptions& search,
                                 const std::atomic<bool>* cancel = nullptr);

/// Replace the report's standard errors and intervals of the shared free parameters by the jackknife's
/// (the method and note say so). Nothing when jk.done is false.
void apply_stride_jackknife(FitReport& report, const ParameterTransform& transform, const SearchResult& full,
                            const StrideJackknife& jk);

}  // namespace gaitid::identify
