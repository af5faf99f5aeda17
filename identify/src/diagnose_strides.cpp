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
  auto to_u = [&](double v_model) { return ep.log_scale ? std::log(v_model) : v_model; };
  const double off_model = off_user * ep.to_model;

  struct Left {
    Refit rf;
    double lrt = std::numeric_limits<double>::quiet_NaN(), delta_bic = std::numeric_limits<double>::quiet_NaN();  // NaN: an evaluation failed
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
    // The subset's parameters (the left-out stride's own nuisances, name@j, dropped; later strides'
    // renumbered), its baseline evaluation at the full fit (the AR(1) adjustment's reference, as for
    // the full refit), and its residual count.
    const TrialSubset ts = leave_trial_out(base_specs, j);
    const std::vector<double> sub_values = ts.values(base_values);
    auto n_free = [](const std::vector<ParameterSpec>& v) {
      return static_cast<int>(std::count_if(v.begin(), v.end(), [](const ParameterSpec& p) { return !p.fixed; }));
    };
    const int dropped_free = n_free(base_specs) - n_free(ts.specs);
    const Evaluation e0 = Objective(sub, ParameterTransform(ts.specs), oo).evaluate_values(sub_values);
    Left& l = left[j];
    ++l.evals;
    l.rf = refit_candidate(sub, ts.specs, sub_values, e, off_user, oo, inner, grid_points, n_params_total - dropped_free, e0.residuals.size(),
                           correlated ? &e0 : nullptr, cancel, {}, full.rise_inflation);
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
  for (const Left& l : left) {
    if (l.rf.values_best.empty()) return out;  // interrupted
    const double a = l.rf.ci_lo / ep.to_model, b = l.rf.ci_hi / ep.to_model;
    out.value.push_back(l.rf.value / ep.to_model);
    out.ci_lo.push_back(std::min(a, b));
    out.ci_hi.push_back(std::max(a, b));
    out.lrt.push_back(l.lrt);
    out.delta_bic.push_back(l.delta_bic);
  }
  // The full refit's interval in user units, and which of its ends is the refit's bound.
  const double a = full.ci_lo / ep.to_model, b = full.ci_hi / ep.to_model;
  const bool lo_open = ep.to_model < 0 ? full.hi_at_bound : full.lo_at_bound, hi_open = ep.to_model < 0 ? full.lo_at_bound : full.hi_at_bound;
  stride_statistics(out, full.value / ep.to_model, std::min(a, b), std::max(a, b), lo_open, hi_open, e);
  return out;
}

}  // namespace gaitid::identify::detail

namespace gaitid::identify {

void stride_statistics(StrideCheck& s, double value, double ci_lo, double ci_hi, bool lo_open, bool hi_open, const Extension& e) {
  const ExtensionParameter& ep = e.parameter;
  const double tm = ep.to_model;
  // The profile's coordinate: model units, or their log for a log-scaled parameter.
  auto to_u = [&](double user) { return ep.log_scale ? std::log(user * tm) : user * tm; };
  auto from_u = [&](double u) { return (ep.log_scale ? std::exp(u) : u) / tm; };
  const std::size_t n = s.value.size();
  const double uc = to_u(value);
  // The jackknife variance about the full fit's value, (n - 1)/n sum (u_(j) - u)^2: Tukey's about the
  // left-out values' mean plus (n - 1) times the squared shift of that mean from the full fit (the same
  // where the estimate is smooth in the data; larger where it is not: Moore strides 2-4 gave the floor
  // -12.5 mm on all three and +13.8 to +14.7 mm on every pair, a profile with two basins, whose Tukey
  // interval [-14.9, -10.1] mm sat around a value no pair gave).
  double ss = 0.0;
  for (double v : s.value) ss += (to_u(v) - uc) * (to_u(v) - uc);
  s.se_u = n > 1 ? std::sqrt(static_cast<double>(n - 1) / static_cast<double>(n) * ss) : std::numeric_limits<double>::quiet_NaN();
  s.t_quantile = student_t975(static_cast<int>(n) - 1);
  // The full profile interval's standard error: its half-width over 1.96, from the closed side where
  // one end is the refit's bound (a cut interval is too narrow there).
  const double ua = to_u(ci_lo), ub = to_u(ci_hi);
  const double lo_u = std::min(ua, ub), hi_u = std::max(ua, ub);
  const bool lo_open_u = tm > 0 ? lo_open : hi_open, hi_open_u = tm > 0 ? hi_open : lo_open;
  s.se_profile_u = lo_open_u && !hi_open_u   ? (hi_u - uc) / 1.96
                   : hi_open_u && !lo_open_u ? (uc - lo_u) / 1.96
                                             : (hi_u - lo_u) / (2.0 * 1.96);
  // Heterogeneity: Q ~ chi2(n - 1) where the strides are alike. Not finite (a failed value): disagree.
  s.q_threshold = chi2_95(static_cast<int>(n) - 1);
  s.q = s.se_profile_u > 0 ? static_cast<double>(n - 1) * s.se_u * s.se_u / (s.se_profile_u * s.se_profile_u)
                           : std::numeric_limits<double>::infinity();
  s.disagree = !(s.q <= s.q_threshold);
  // The jackknife interval within the range the profile may reach (the catalogue's outer limits,
  // which hold the off value).
  const double off_u = to_u(s.off);
  const double range_lo = std::min({to_u(ep.outer_lower), to_u(ep.outer_upper), off_u}),
               range_hi = std::max({to_u(ep.outer_lower), to_u(ep.outer_upper), off_u});
  double ulo = uc - s.t_quantile * s.se_u, uhi = uc + s.t_quantile * s.se_u;
  if (!(ulo > range_lo)) ulo = range_lo;  // NaN too: the whole range
  if (!(uhi < range_hi)) uhi = range_hi;
  const double va = from_u(ulo), vb = from_u(uhi);
  s.lo = std::min(va, vb);
  s.hi = std::max(va, vb);
  // An end at the range's bound that is not the off value: the data allow values beyond it.
  const double tol = 1e-12 * std::max(1.0, std::abs(uc));
  const bool ulo_bound = ulo == range_lo && std::abs(range_lo - off_u) > tol, uhi_bound = uhi == range_hi && std::abs(range_hi - off_u) > tol;
  s.lo_at_bound = tm > 0 ? ulo_bound : uhi_bound;
  s.hi_at_bound = tm > 0 ? uhi_bound : ulo_bound;
  // The off value inside the interval; an off value at the range's end (a softest sphere) counts where
  // the interval reaches that end.
  s.holds_off = !(ulo > off_u + tol || uhi < off_u - tol);
  s.done = true;
}

}  // namespace gaitid::identify
