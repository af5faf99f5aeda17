// The leave-one-stride-out check of a candidate (StrideCheck): its refit on every subset of the fit
// trials with one left out, and the jackknife interval of its value from their scatter.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "diagnose_detail.hpp"
#include "gaitid/identify/stride_jackknife.hpp"
#include "parallel.hpp"

namespace gaitid::identify::detail {

StrideCheck stride_check(const std::vector<std::shared_ptr<const StanceModel>>& fit, const std::vector<ParameterSpec>& base_specs,
                         const std::vector<double>& base_values, const Extension& e, double off_user, const Refit& full,
                         const ObjectiveOptions& oo, const SearchOptions& so, int grid_points, int n_params_total,
                         bool correlated, const std::atomic<bool>* cancel, StrideWork& work, bool stop_when_rejected) {
  const std::size_t n = fit.size();
  if (n < 3)
    throw std::invalid_argument("diagnose.stride_check: the leave-one-stride-out check needs at least 3 fit trials (strides), found " +
                                std::to_string(n));
  const auto t0 = std::chrono::steady_clock::now();
  const ExtensionParameter& ep = e.parameter;
  auto to_u = [&](double v_model) { return ep.log_scale ? std::log(v_model) : v_model; };
  const double off_model = off_user * ep.to_model;
  if (work.left.size() != n) work.left.assign(n, {});

  // The full refit's interval in user units, and which of its ends is the refit's bound.
  const double fa = full.ci_lo / ep.to_model, fb = full.ci_hi / ep.to_model;
  const bool lo_open = ep.to_model < 0 ? full.hi_at_bound : full.lo_at_bound, hi_open = ep.to_model < 0 ? full.lo_at_bound : full.hi_at_bound;
  // The check from the first p left-out refits (their statistics with the jackknife's n = n).
  auto from_first = [&](std::size_t p) {
    StrideCheck c;
    c.off = off_user;
    c.strides = n;
    for (std::size_t j = 0; j < p; ++j) {
      const StrideWork::Left& l = work.left[j];
      c.value.push_back(l.value);
      c.ci_lo.push_back(l.ci_lo);
      c.ci_hi.push_back(l.ci_hi);
      c.lrt.push_back(l.lrt);
      c.delta_bic.push_back(l.delta_bic);
      c.evaluations += l.evals;
    }
    stride_statistics(c, full.value / ep.to_model, std::min(fa, fb), std::max(fa, fb), lo_open, hi_open, e, n);
    return c;
  };

  std::vector<std::size_t> todo;
  for (std::size_t j = 0; j < n; ++j)
    if (!work.left[j].done) todo.push_back(j);
  // The first strides' prefix examined so far, and where it already rejected (0: not yet). Every prefix
  // length is examined once, in order, as soon as its refits are done: the smallest that rejects, on
  // any number of threads.
  std::mutex m;
  std::size_t examined = 0, decided = 0;
  std::atomic<bool> stop{false};
  // The refits' stop: a signal (`cancel`), or, once the check has decided, the refits still running
  // beside the one that decided (abandoned: a completion refits those strides afresh, to the same
  // numbers). A watcher passes the signal on.
  std::atomic<bool> abandon{false}, finished{false};
  auto advance = [&] {  // under m
    if (decided > 0) return;  // decided: refits done past the deciding strides stay in `work`, not reported
    while (examined < n && work.left[examined].done) {
      ++examined;
      if (stop_when_rejected && from_first(examined).rejects()) {
        decided = examined;
        stop = true;
        abandon = true;  // the refits still running are not needed
        return;
      }
    }
  };
  advance();
  bool interrupted = false;
  const int threads = thread_count(so.threads);
  const int outer = std::max(1, std::min<int>(threads, static_cast<int>(std::max<std::size_t>(1, todo.size()))));
  SearchOptions inner = so;
  inner.threads = std::max(1, threads / outer);
  // A refit left running alone (the last of three on two threads) takes the freed threads: no effect on
  // the result.
  std::atomic<int> running{0};
  const std::function<int()> share = [&running, threads] { return std::max(1, threads / std::max(1, running.load())); };
  const std::atomic<bool>* refit_cancel = stop_when_rejected ? &abandon : cancel;
  std::thread watcher;
  if (stop_when_rejected && cancel)
    watcher = std::thread([&] {
      while (!finished.load()) {
        if (cancel->load()) abandon = true;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    });
  struct JoinWatcher {
    std::atomic<bool>& finished;
    std::thread& t;
    ~JoinWatcher() {
      finished = true;
      if (t.joinable()) t.join();
    }
  } join_watcher{finished, watcher};
  if (!stop) parallel_for(todo.size(), outer, [&](std::size_t ti) {
    if (stop.load() || (cancel && cancel->load())) return;
    const std::size_t j = todo[ti];
    ++running;
    struct Leave {
      std::atomic<int>& r;
      ~Leave() { --r; }
    } leave{running};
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
    StrideWork::Left l;
    l.evals = 1;
    const Refit rf = refit_candidate(sub, ts.specs, sub_values, e, off_user, oo, inner, grid_points, n_params_total - dropped_free,
                                     e0.residuals.size(), correlated ? &e0 : nullptr, refit_cancel, share, full.rise_inflation);
    l.evals += rf.evaluations;
    if (cancel && cancel->load()) {
      const std::lock_guard<std::mutex> lock(m);
      interrupted = true;
      return;
    }
    if (stop.load()) return;  // abandoned: the check decided without it
    if (rf.values_best.empty()) {
      const std::lock_guard<std::mutex> lock(m);
      interrupted = true;
      return;
    }
    l.value = rf.value / ep.to_model;
    const double a = rf.ci_lo / ep.to_model, b = rf.ci_hi / ep.to_model;
    l.ci_lo = std::min(a, b);
    l.ci_hi = std::max(a, b);
    l.lrt = l.delta_bic = std::numeric_limits<double>::quiet_NaN();
    // Its likelihood-ratio statistic against its own profile at the off value (the subset's baseline
    // polished there), as the full candidate's against the baseline.
    std::size_t off_i = 0;
    for (std::size_t i = 1; i < rf.grid.size(); ++i)
      if (std::abs(to_u(rf.grid[i]) - to_u(off_model)) < std::abs(to_u(rf.grid[off_i]) - to_u(off_model))) off_i = i;
    const Evaluation ea = rf.objective->evaluate_values(rf.point_values[off_i]);
    const Evaluation eb = rf.objective->evaluate_values(rf.values_best);
    l.evals += 2;
    if (!ea.failed && !eb.failed) {
      const double lr = std::max(0.0, lr_statistic(channel_rss(ea.residuals, ea.blocks), channel_rss(eb.residuals, eb.blocks),
                                                   channel_counts(eb.blocks), oo.weighting == "likelihood"));
      l.lrt = lr;
      l.delta_bic = -lr / rf.rise_inflation + std::log(static_cast<double>(eb.residuals.size()));
    }
    l.done = true;
    const std::lock_guard<std::mutex> lock(m);
    work.left[j] = l;
    advance();
  });
  work.wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  StrideCheck out;
  out.off = off_user;
  out.strides = n;
  if (decided == 0 && (interrupted || examined < n)) {  // stopped (a signal) before every stride was refitted: not done
    for (const StrideWork::Left& l : work.left)
      if (l.done) out.evaluations += l.evals;
    out.wall_s = work.wall_s;
    return out;
  }
  out = from_first(decided > 0 ? decided : n);
  out.wall_s = work.wall_s;
  return out;
}

}  // namespace gaitid::identify::detail

namespace gaitid::identify {

void stride_statistics(StrideCheck& s, double value, double ci_lo, double ci_hi, bool lo_open, bool hi_open, const Extension& e,
                       std::size_t n_strides) {
  const ExtensionParameter& ep = e.parameter;
  const double tm = ep.to_model;
  // The profile's coordinate: model units, or their log for a log-scaled parameter.
  auto to_u = [&](double user) { return ep.log_scale ? std::log(user * tm) : user * tm; };
  auto from_u = [&](double u) { return (ep.log_scale ? std::exp(u) : u) / tm; };
  const std::size_t n = n_strides > 0 ? n_strides : s.value.size();
  s.strides = n;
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
