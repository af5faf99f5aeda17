#pragma once
/// \file diagnose_detail.hpp
/// What diagnose.cpp, diagnose_refit.cpp and diagnose_text.cpp share (internal).
#include <Eigen/Core>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "gaitid/identify/diagnose.hpp"
#include "gaitid/identify/optimizer.hpp"

namespace gaitid::identify::detail {

constexpr double kDeg = M_PI / 180.0;

inline double sumsq(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return s;
}
inline double rms(const std::vector<double>& v) { return v.empty() ? 0.0 : std::sqrt(sumsq(v) / static_cast<double>(v.size())); }

inline std::string fmt(double v, int prec = 4) {
  char b[64];
  if (!std::isfinite(v)) return v > 0 ? "inf" : (v < 0 ? "-inf" : "nan");
  if (v != 0.0 && (std::abs(v) >= 1e5 || std::abs(v) < 1e-3)) std::snprintf(b, sizeof b, "%.*g", prec, v);
  else std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

/// The inner polish of the profile and of the baseline (Levenberg-Marquardt, optimizer.hpp).
/// `threads` > 1: the Jacobian's columns in parallel, and a single evaluation's strides (no effect on the result).
/// `hint` (may be null): the first Jacobian, a neighbouring profile point's LocalResult::jacobian.
/// `give_up_above`: LmSettings::give_up_above (a profile point far above its interval's line).
LocalResult polish_lm(const Objective& obj, std::vector<double> u, int max_iter, const std::atomic<bool>* cancel, int threads = 1,
                      const std::vector<double>* hint = nullptr, bool sensitivities = false,
                      double give_up_above = std::numeric_limits<double>::infinity());

/// One candidate refitted along its profile (diagnose_refit.cpp). `baseline_eval` (may be null): the
/// baseline fit's evaluation where the trials' residual is correlated in time (measured trials: model
/// error); the interval's line then rises by the AR(1) sandwich's variance inflation along the
/// extension's effect (Refit::rise_inflation). A profile point far above the line is not polished
/// further: more than 16 line-rises above the best point known, the rise there taken, where
/// `baseline_eval` is given, with twice `far_inflation` (an estimate of the interval's inflation; at most
/// 1: none, and the largest inflation an AR(1) residual of the baseline's lag-1 allows, (1 + r) / (1 - r)).
struct Refit {
  std::shared_ptr<Objective> objective;  ///< baseline parameters + the extension, all free
  std::vector<double> values_best;       ///< at the best profile point
  double cost_best = 0;
  std::vector<double> grid, profile;     ///< extension value (model units), best RMSE there, sorted
  std::vector<std::vector<double>> point_values;  ///< per grid point: every parameter's value there (baseline..., extension)
  /// per grid point: its polish stopped far above the interval's line (its RMSE an upper bound there)
  std::vector<bool> point_gave_up;
  double value = 0, ci_lo = 0, ci_hi = 0;  ///< model units, from the profile
  /// That end is where the profile stops (below the line up to it: the extension's outer limit, or the
  /// grid's end where the profile could not go on) and it is not the extension's off value (a damping's 0
  /// is where the effect ends, not a search limit).
  bool lo_at_bound = false, hi_at_bound = false;
  double lower = 0, upper = 0;           ///< the profile's range (model units): the grid's, and any points past it
  bool log_scale = false;
  /// The interval line's rise over chi2(1, 0.95) s^2: 1 for white residuals, else the AR(1) sandwich
  /// variance inflation along the extension's effect at the best point (residual_covariance.hpp).
  double rise_inflation = 1.0;
  long evaluations = 0;
  double wall_s = 0;
};

Refit refit_candidate(const std::vector<std::shared_ptr<const StanceModel>>& fit, const std::vector<ParameterSpec>& base_specs,
                      const std::vector<double>& base_values, const Extension& e, double off_user,
                      const ObjectiveOptions& oo, const SearchOptions& so_in, int grid_points, int n_params_total,
                      std::size_t n_residuals, const Evaluation* baseline_eval, const std::atomic<bool>* cancel,
                      const std::function<int()>& threads_now = {}, double far_inflation = 0.0);

/// The left-out refits of one candidate's stride check done so far, kept between calls: where the check
/// is completed, those done past the strides that decided an early stop are reused (a refit still
/// running when the check decided is stopped and, where needed, run again).
struct StrideWork {
  struct Left {
    bool done = false;
    double value = 0, ci_lo = 0, ci_hi = 0;  ///< user units
    double lrt = 0, delta_bic = 0;           ///< NaN: an evaluation failed
    long evals = 0;
  };
  std::vector<Left> left;
  double wall_s = 0;
};

/// The leave-one-stride-out check of one candidate (diagnose_strides.cpp): refit_candidate on each
/// subset of the fit trials with one left out, warm-started at the full baseline fit `base_values`;
/// `full` the candidate's refit on all of them, `correlated` as refit_candidate's
/// baseline_eval (each subset's own baseline evaluation then). Throws std::invalid_argument with fewer
/// than 3 fit trials. `work` carries the refits between calls; `stop_when_rejected`: stop at the first
/// strides (in order) whose left-out values already reject (StrideCheck::strides); else (or where they
/// never do) every stride. The result is the same on any number of threads.
StrideCheck stride_check(const std::vector<std::shared_ptr<const StanceModel>>& fit, const std::vector<ParameterSpec>& base_specs,
                         const std::vector<double>& base_values, const Extension& e, double off_user, const Refit& full,
                         const ObjectiveOptions& oo, const SearchOptions& so, int grid_points, int n_params_total,
                         bool correlated, const std::atomic<bool>* cancel, StrideWork& work, bool stop_when_rejected);

/// The metatarsal check (diagnose_metatarsal.cpp): applicability, the baseline's joint against the
/// measured angle and the refit with it driven (MetatarsalCheck), from the baseline fit `vbest` and its
/// evaluation `e0`; `correlated` as the candidates' (AR(1) inflation of the driven refit's statistic);
/// `search` the baseline's (the driven refit's search, then its Levenberg-Marquardt polish); `heldout`
/// (may be empty) evaluated at the driven refit, their joints driven too.
MetatarsalCheck metatarsal_check(const std::vector<std::shared_ptr<const StanceModel>>& fit,
                                 const std::vector<std::shared_ptr<const StanceModel>>& heldout, const Objective& base_obj,
                                 const std::vector<ParameterSpec>& baseline, const std::vector<double>& vbest, const Evaluation& e0,
                                 const ObjectiveOptions& oo, bool correlated, const SearchOptions& search,
                                 const std::atomic<bool>* cancel);
/// Why the metatarsal check cannot use trial `m` with these free coordinates ("" where it can): its stance
/// metatarsal angle not in the trial, not measured (Trial::derived), or the joint driven.
std::string metatarsal_not_applicable(const StanceModel& m, const std::vector<std::string>& free);
/// The models with each one's stance metatarsal joint driven by its measured angle; `other_free` set where
/// another metatarsal joint stays free. Throws what StanceModel throws.
std::vector<std::shared_ptr<const StanceModel>> driven_stance_mtp(const std::vector<std::shared_ptr<const StanceModel>>& models,
                                                                  bool& other_free);
/// A refitted candidate's joint against the measured angle, at its best profile point `values` of `obj`.
void metatarsal_candidate(MetatarsalCheck& c, const std::string& name, const Objective& obj, const std::vector<double>& values);
/// Where the driven refit's BIC lies below the verdict's candidate's by more than `alternative_delta_bic`
/// (MetatarsalCheck::contradicts_verdict), or the verdict is none and the driven refit lowers BIC by more
/// than `min_delta_bic` (MetatarsalCheck::unexplained): the statement says so.
void metatarsal_verdict(Diagnosis& d, double min_delta_bic, double alternative_delta_bic);

/// Sum of squared residuals per channel (Channel order) and the number of residuals per channel.
std::array<double, 3> channel_rss(const std::vector<double>& residuals, const std::vector<ResidualBlock>& blocks);
std::array<double, 3> channel_counts(const std::vector<ResidualBlock>& blocks);
/// The likelihood-ratio statistic 2 (ln L1 - ln L0) of a refit against the baseline, the noise variance
/// profiled out: per channel with weighting "likelihood", one for all residuals with "fixed" (not clamped).
double lr_statistic(const std::array<double, 3>& rss0, const std::array<double, 3>& rss1, const std::array<double, 3>& n,
                    bool likelihood);

/// What the bootstrap needs of one refitted candidate: its profile points.
struct BootstrapCandidate {
  std::string name, parameter;                 ///< catalogue name, model parameter
  std::vector<double> grid, profile_cost;      ///< model units, sorted; cost there
  std::vector<std::vector<double>> point_values;
  double lower = 0, upper = 0;                 ///< the profile's range (model units)
  bool log_scale = false;
};
/// A headline parameter: its free index in the baseline and its interval's half-widths (value units).
struct Headline {
  int k = 0;
  double hw_lo = 0, hw_hi = 0;
};

/// The calibration (diagnose_bootstrap.cpp): `u0` the baseline's unit coordinates, `e0` its evaluation,
/// `J0` its residual Jacobian there.
Calibration calibrate_by_bootstrap(const std::vector<std::shared_ptr<const StanceModel>>& fit,
                                   const std::vector<ParameterSpec>& baseline, const std::vector<double>& u0,
                                   const Evaluation& e0, const Eigen::MatrixXd& J0, const ObjectiveOptions& oo,
                                   const std::vector<BootstrapCandidate>& cands, const std::vector<Headline>& headline,
                                   const DiagnoseOptions& opt, const std::atomic<bool>* cancel);

}  // namespace gaitid::identify::detail
