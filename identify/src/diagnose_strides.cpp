// The leave-one-stride-out check of a candidate (StrideCheck): its refit on every subset of the fit
// trials with one left out, and the jackknife interval of its value from their scatter.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "diagnose_detail.hpp"
#include "gaitid/identify/stride_jackknife.hpp"
#include "parallel.hpp"

namespace gaitid::identify::detail {

StrideCheck stride_check(const std::vector<std::shared_ptr<const StanceModel>>& fit, const std::vector<ParameterSpec>& base_specs,
                         const std::vector<double>& base_values, const Extension& e, double off_user, const Refit& full,
                         const ObjectiveOptions& oo, const SearchOptions& so, int grid_points, int n_params_total,
                         bool correlated, const std::atomic<bool>* cancel) {
  const std::size_t n = fit.size();
  if (n < 3)
    throw std::invalid_argument("diagnose.stride_check: the leave-one-stride-out check needs at least 3 fit trials (strides), found " +
                                std::to_string(n));
  const auto t0 = std::chrono::steady_clock::now();
  const ExtensionParameter& ep = e.parameter;
  const bool log_scale = ep.log_scale;
  auto to_u = [&](double v_model) { return log_scale ? std::log(v_model) : v_model; };
  auto from_u = [&](double u) { return log_scale ? std::exp(u) : u; };
  const double off_model = off_user * ep.to_model;
  const double lo_model = std::min({ep.lower * ep.to_model, ep.upper * ep.to_model, off_model});
  const double hi_model = std::max({ep.lower * ep.to_model, ep.upper * ep.to_model, off_model});

  struct Left {
    Refit rf;
    double lrt = 0, delta_bic = 0;
    long evals = 0;
  };
  std::vector<Left> left(n);
  const int threads = thread_count(so.threads);
  const int outer = std::max(1, std::min<int>(threads, static_cast<int>(n)));
  SearchOptions inner = so;
  inner.threads = std::max(1, threads / outer);
  parallel_for(n, outer, [&](std::size_t j) {
    if (cancel && cancel->load()) return;
    std::vector<std::shared_ptr<const StanceModel>> sub;
    for (std::size_t i = 0; i < n; ++i)
      if (i != j) sub.push_back(fit[i]);
    // The subset's baseline evaluation at the full fit (the AR(1) adjustment's reference, as for the
    // full refit), and its residual count.
    const Evaluation e0 = Objective(sub, ParameterTransform(base_specs), oo).evaluate_values(base_values);
    Left& l = left[j];
    ++l.evals;
    l.rf = refit_candidate(sub, base_specs, base_values, e, off_user, oo, inner, grid_points, n_params_total, e0.residuals.size(),
                           correlated ? &e0 : nullptr, cancel);
    l.evals += l.rf.evaluations;
    if (l.rf.values_best.empty() || (cancel && cancel->load())) return;
    // Its likelihood-ratio statistic against its own profile at the off value (the subset's baseline
    // polished there), as the full candidate's against the baseline.
    std::size_t off_i = 0;
    for (std::size_t i = 1; i < l.rf.grid.size(); ++i)
      if (std::abs(to_u(l.rf.grid[i]) - to_u(off_model)) < std::abs(to_u(l.rf.grid[off_i]) - to_u(off_model))) off_i = i;
    const Evaluation a = l.rf.objective->evaluate_values(l.rf.point_values[off_i]);
    const Evaluation b = l.rf.objective->evaluate_values(l.rf.values_best);
    l.evals += 2;
    if (a.failed || b.failed) return;
    const double lr = std::max(0.0, lr_statistic(channel_rss(a.residuals, a.blocks), channel_rss(b.residuals, b.blocks),
                                                 channel_counts(b.blocks), oo.weighting == "likelihood"));
    l.lrt = lr;
    l.delta_bic = -lr / l.rf.rise_inflation + std::log(static_cast<double>(b.residuals.size()));
  });
  StrideCheck out;
  out.off = off_user;
  for (const Left& l : left) out.evaluations += l.evals;
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (cancel && cancel->load()) return out;
  std::vector<double> u;
  for (const Left& l : left) {
    if (l.rf.values_best.empty()) return out;  // interrupted
    u.push_back(to_u(l.rf.value));
    const double a = l.rf.ci_lo / ep.to_model, b = l.rf.ci_hi / ep.to_model;
    out.value.push_back(l.rf.value / ep.to_model);
    out.ci_lo.push_back(std::min(a, b));
    out.ci_hi.push_back(std::max(a, b));
    out.lrt.push_back(l.lrt);
    out.delta_bic.push_back(l.delta_bic);
  }
  // The jackknife variance in the profile's coordinate about the full fit's value, (n - 1)/n sum
  // (u_(j) - u)^2: Tukey's about the left-out values' mean plus (n - 1) times the squared shift of that
  // mean from the full fit (the same where the estimate is smooth in the data; larger where it is not:
  // Moore strides 2-4 gave the floor -12.5 mm on all three and +13.8 to +14.7 mm on every pair, a
  // profile with two basins, whose Tukey interval [-14.9, -10.1] mm sat around a value no pair gave).
  const double uc = to_u(full.value);
  double ss = 0.0;
  for (double x : u) ss += (x - uc) * (x - uc);
  out.se_u = std::sqrt(static_cast<double>(n - 1) / static_cast<double>(n) * ss);
  out.t_quantile = student_t975(static_cast<int>(n) - 1);
  // Heterogeneity: the jackknife's variance against the full profile interval's (Q ~ chi2(n - 1) where
  // the strides are alike).
  out.se_profile_u = (to_u(std::max(full.ci_lo, full.ci_hi)) - to_u(std::min(full.ci_lo, full.ci_hi))) / (2.0 * 1.96);
  out.q_threshold = chi2_95(static_cast<int>(n) - 1);
  out.q = out.se_profile_u > 0 ? static_cast<double>(n - 1) * out.se_u * out.se_u / (out.se_profile_u * out.se_profile_u)
                               : std::numeric_limits<double>::infinity();
  out.disagree = out.q > out.q_threshold;
  const double ulo = std::max(uc - out.t_quantile * out.se_u, to_u(lo_model));
  const double uhi = std::min(uc + out.t_quantile * out.se_u, to_u(hi_model));
  const double a = from_u(ulo) / ep.to_model, b = from_u(uhi) / ep.to_model;
  out.lo = std::min(a, b);
  out.hi = std::max(a, b);
  // The off value inside the interval; an off value at the range's end (a softest sphere) counts
  // where the interval reaches that end.
  const double uoff = to_u(off_model), tol = 1e-12 * std::max(1.0, std::abs(uc));
  out.holds_off = ulo <= uoff + tol && uoff - tol <= uhi;
  out.done = true;
  return out;
}

}  // namespace gaitid::identify::detail
