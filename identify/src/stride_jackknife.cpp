#include "gaitid/identify/stride_jackknife.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "report_format.hpp"

namespace gaitid::identify {

using detail::fmt;

double student_t975(int dof) {
  static const double t[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                             2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                             2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return std::numeric_limits<double>::infinity();
  return dof <= 30 ? t[dof - 1] : 1.96;
}

double chi2_95(int dof) {
  static const double q[] = {3.841,  5.991,  7.815,  9.488,  11.070, 12.592, 14.067, 15.507, 16.919, 18.307,
                             19.675, 21.026, 22.362, 23.685, 24.996, 26.296, 27.587, 28.869, 30.144, 31.410,
                             32.671, 33.924, 35.172, 36.415, 37.652, 38.885, 40.113, 41.337, 42.557, 43.773};
  if (dof < 1) return std::numeric_limits<double>::infinity();
  if (dof <= 30) return q[dof - 1];
  const double k = dof, a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + 1.6449 * std::sqrt(a), 3);
}

StrideJackknife stride_jackknife(const std::vector<std::shared_ptr<const StanceModel>>& models,
                                 const ParameterTransform& transform, const ObjectiveOptions& objective,
                                 const SearchResult& full, const SearchOptions& search, const std::atomic<bool>* cancel) {
  const std::size_t n = models.size();
  if (n < 3)
    throw std::invalid_argument("report.uncertainty: stride_jackknife needs at least 3 trials (strides) in the fit, found " +
                                std::to_string(n));
  StrideJackknife out;
  const std::vector<ParameterSpec>& specs = transform.specs();
  const int p = transform.n_free();
  const std::vector<int>& free = transform.free_indices();
  // The full fit's weights, held fixed: each refit is the same criterion on one stride fewer.
  ObjectiveOptions fixed_weights = objective;
  fixed_weights.weighting = "fixed";
  for (std::size_t j = 0; j < n; ++j) {
    if (cancel && cancel->load()) {
      out.interrupted = true;
      return out;
    }
    std::vector<std::shared_ptr<const StanceModel>> sub;
    for (std::size_t i = 0; i < n; ++i)
      if (i != j) sub.push_back(models[i]);
    // Specs of the n - 1 trials, started at the full fit's best point: the shared ones and the
    // per-trial ones of the other strides (renumbered); the left-out stride's keep the full fit's value.
    std::vector<ParameterSpec> started = specs;
    for (std::size_t i = 0; i < started.size(); ++i) started[i].initial = full.values_best[i];
    const TrialSubset ts = leave_trial_out(started, j);
    const std::vector<ParameterSpec>& s2 = ts.specs;
    const ParameterTransform t2(s2);
    const Objective obj(sub, t2, fixed_weights);
    // The same search as the fit's (its starts, seeded from the full fit's best point as the initial one):
    // a local refit from the optimum measures only the curvature of one piece of a cost that jumps at
    // contact events (on Moore 2015 strides 2-4 Levenberg-Marquardt refits did not move, standard errors
    // 0.03-0.2 times the sandwich's; BOBYQA 0.1-0.6), where single-stride fits land in other minima.
    SearchOptions so = search;
    const SearchResult r = run_search(obj, so, cancel, {});
    out.evaluations += r.evaluations;
    out.wall_s += r.wall_s;
    if (r.interrupted) {
      out.interrupted = true;
      return out;
    }
    // Back to the full fit's parameters (the left-out stride's own at the full fit) and its unit
    // coordinates (log space for log-scaled parameters).
    std::vector<double> v = full.values_best;
    for (std::size_t k = 0; k < ts.kept.size(); ++k) v[ts.kept[k]] = r.values_best[k];
    out.u_left_out.push_back(transform.to_unit(v));
    out.values_left_out.push_back(v);
  }
  // Tukey's jackknife: var = (n - 1) / n sum (u_(j) - mean)^2, per free parameter in unit space.
  out.se_u.assign(static_cast<std::size_t>(p), 0.0);
  out.per_trial_only.assign(static_cast<std::size_t>(p), false);
  for (int k = 0; k < p; ++k) {
    int trial = -1;
    split_trial_suffix(specs[static_cast<std::size_t>(free[static_cast<std::size_t>(k)])].name, &trial);
    out.per_trial_only[static_cast<std::size_t>(k)] = trial >= 0;
    double mean = 0.0;
    for (const auto& u : out.u_left_out) mean += u[static_cast<std::size_t>(k)];
    mean /= static_cast<double>(n);
    double ss = 0.0;
    for (const auto& u : out.u_left_out) ss += (u[static_cast<std::size_t>(k)] - mean) * (u[static_cast<std::size_t>(k)] - mean);
    out.se_u[static_cast<std::size_t>(k)] = std::sqrt(static_cast<double>(n - 1) / static_cast<double>(n) * ss);
  }
  out.t_quantile = student_t975(static_cast<int>(n) - 1);
  out.done = true;
  return out;
}

void apply_stride_jackknife(FitReport& report, const ParameterTransform& transform, const SearchResult& full,
                            const StrideJackknife& jk) {
  if (!jk.done) return;
  const int p = transform.n_free();
  const std::vector<double>& u_best = full.u_best;
  double lo = 1e300, hi = 0.0;
  int k = 0;
  for (auto& pr : report.parameters) {
    if (pr.fixed) continue;
    if (k >= p) break;
    if (!jk.per_trial_only[static_cast<std::size_t>(k)] && pr.identifiable) {
      const double se_u = jk.se_u[static_cast<std::size_t>(k)];
      const double u = u_best[static_cast<std::size_t>(k)];
      const double old_se = pr.stderr_;
      pr.stderr_ = std::abs(transform.dvalue_du(k, u)) * se_u;
      pr.ci_lo = transform.value_at(k, u - jk.t_quantile * se_u);
      pr.ci_hi = transform.value_at(k, u + jk.t_quantile * se_u);
      if (old_se > 0.0 && pr.stderr_ > 0.0) {
        lo = std::min(lo, pr.stderr_ / old_se);
        hi = std::max(hi, pr.stderr_ / old_se);
      }
    }
    ++k;
  }
  const std::size_t n = jk.u_left_out.size();
  std::ostringstream note;
  note << "leave-one-stride-out jackknife over the " << n << " strides (each refitted from the fit's best point with its weights, "
       << jk.evaluations << " simulations); 95 % intervals u +- t(" << n - 1 << ") " << fmt(jk.t_quantile)
       << " SE in the search's coordinates (log space for log-scaled parameters): the stride-to-stride scatter of the model error, "
          "which no residual model within a stride sees";
  if (hi > 0.0) note << "; standard errors " << fmt(lo) << "-" << fmt(hi) << " times the AR(1) sandwich ones";
  note << "; per-stride parameters (@j) and the correlations keep the AR(1) sandwich (" << report.uncertainty_note << ")";
  report.uncertainty_method = "stride_jackknife";
  report.uncertainty_note = note.str();
}

}  // namespace gaitid::identify
