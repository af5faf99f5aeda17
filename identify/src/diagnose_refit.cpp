// The diagnosis' refit of one candidate along its profile, and the Levenberg-Marquardt polish it
// and the baseline use.
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <tuple>
#include <utility>

#include "diagnose_detail.hpp"
#include "parallel.hpp"
#include "residual_covariance.hpp"

namespace gaitid::identify::detail {

/// The inner polish of the profile and of the baseline: Levenberg-Marquardt with a forward-difference
/// Jacobian (step 1e-3). Least squares with small residuals converges in a few iterations where a
/// derivative-free trust region needs many more evaluations. (The search's adaptive 1 % step made
/// these warm-started polishes worse: afo_neutral_angle, hidden-effect seed 22, RSS 7.12 against
/// 6.96 at 5 deg.)
LocalResult polish_lm(const Objective& obj, std::vector<double> u, int max_iter, const std::atomic<bool>* cancel, int threads,
                      const std::vector<double>* hint, bool sensitivities, double give_up_above) {
  LmSettings o;
  o.max_iterations = max_iter;
  o.give_up_above = give_up_above;
  o.retry_step = 1e-2;
  LocalProblem problem;
  if (hint) problem.jacobian_hint = *hint;
  problem.dimension = static_cast<int>(u.size());
  problem.evaluate = [&obj, threads](const std::vector<double>& x) { return obj.evaluate_unit(x, threads); };
  if (threads > 1)
    problem.evaluate_batch = [&obj, threads](const std::vector<std::vector<double>>& us) { return obj.evaluate_units(us, threads); };
  problem.stop = [cancel] { return cancel && cancel->load(); };
  if (sensitivities)
    problem.jacobian = [&obj, threads](const std::vector<double>& x, Eigen::MatrixXd& J) { return obj.evaluate_unit_jacobian(x, J, threads); };
  return LevenbergMarquardt(o).minimize(problem, u);
}

/// Refit one candidate by its profile: at each value of the extension parameter, the baseline
/// parameters are polished locally with the extension held (warm-started from the baseline fit, or
/// from the neighbouring profile point). A coarse grid over the bounds, then bisection rounds around
/// the best point, then a parabola through the best three points gives the estimate and the
/// profile-likelihood interval. The profile steps over the cliffs that contact events put in the
/// cost (a foot that leaves the floor a sample earlier), where a single local search stalls.
Refit refit_candidate(const std::vector<std::shared_ptr<const StanceModel>>& fit, const std::vector<ParameterSpec>& base_specs,
                      const std::vector<double>& base_values, const Extension& e, double off_user,
                      const ObjectiveOptions& oo, const SearchOptions& so_in, int grid_points, int n_params_total,
                      std::size_t n_residuals, const Evaluation* baseline_eval, const std::atomic<bool>* cancel,
                      const std::function<int()>& threads_now, double far_inflation_in) {
  const auto t0 = std::chrono::steady_clock::now();
  const ExtensionParameter& ep = e.parameter;
  std::vector<ParameterSpec> specs = base_specs;
  for (std::size_t i = 0; i < specs.size(); ++i) specs[i].initial = base_values[i];
  // The extension's bounds (model units): the coarse grid's, and the outer limits the profile may
  // reach past them where it has not crossed its line at the grid's end (ExtensionParameter).
  auto model_range = [&](double lo_user, double hi_user) {
    double lo = std::min(lo_user, off_user) * ep.to_model, hi = std::max(hi_user, off_user) * ep.to_model;
    if (lo > hi) std::swap(lo, hi);
    return std::pair{lo, hi};
  };
  const std::pair<double, double> grid_range = model_range(ep.lower, ep.upper);
  const double grid_lower = grid_range.first, grid_upper = grid_range.second;
  ParameterSpec x;
  x.name = ep.parameter;
  std::tie(x.lower, x.upper) = model_range(std::min(ep.outer_lower, ep.lower), std::max(ep.outer_upper, ep.upper));
  x.log_scale = ep.log_scale;
  x.initial = off_user * ep.to_model;
  specs.push_back(x);
  Refit out;
  out.log_scale = x.log_scale;
  out.objective = std::make_shared<Objective>(fit, ParameterTransform(specs), oo);
  // Profile coordinate: u = value or log(value).
  auto to_u = [&](double v) { return x.log_scale ? std::log(v) : v; };
  auto from_u = [&](double u) { return x.log_scale ? std::exp(u) : u; };
  /// A profile point; `tried` holds the warm starts (baseline parameters; empty: the baseline fit) it was
  /// polished from: the predicted ones where a prediction was made.
  /// `jacobian`: its polish's last Jacobian (free coordinates, which every profile point shares), the
  /// first Jacobian of a point polished from this one's values.
  /// `failed`: its polish ended where the simulation fails (the cost a penalty): no line is drawn through it.
  struct Point {
    double u, cost;
    std::vector<double> values;
    long evals = 0;
    std::vector<std::vector<double>> tried;
    std::vector<double> jacobian;
    bool failed = false;
    bool gave_up = false;  ///< its polish stopped far above the line (LmSettings::give_up_above)
  };
  std::vector<Point> pts;
  // The threads this refit may use now (more as the diagnosis' other refits finish). No effect on the result.
  auto threads = [&] { return threads_now ? std::max(1, threads_now()) : so_in.threads; };
  const int inner_iterations = std::max(2, so_in.local_max_evals);
  // A point whose polish lies far above the interval's line, and is not coming down fast enough to reach
  // it, is not polished further (LmSettings::give_up_above): it only needs to be known to lie above
  // the line. "Far": kFarRises times the line's rise over the best point known before the round (at
  // least the final minimum, so the level is at least the final one). Where the residual is correlated
  // the rise is taken with twice the caller's estimate of the interval's inflation, `far_inflation_in`
  // (the diagnosis: the AR(1) inflation along its probe's effect; the stride check: the full refit's),
  // where it is above 1 (1 may be ar1_variance_inflation's no-answer), else with the largest variance
  // inflation an AR(1) residual allows, (1 + r) / (1 - r), r the largest of the baseline residual's
  // per-channel lag-1 autocorrelations: the inflation along the effect is computed only after the
  // profile. The level depends only on the points before the round: the same on any number of threads.
  constexpr double kFarRises = 16.0;
  const double n = static_cast<double>(n_residuals);
  // The interval line's rise over a profile minimum of RSS m, white noise: chi2(1, 0.95) s^2, s^2 = m / (n - p).
  auto white_rise = [&](double m) { return 3.841 * m / std::max(1.0, n - n_params_total); };
  double far_inflation = 1.0;
  if (baseline_eval && far_inflation_in > 1.0) {
    far_inflation = 2.0 * far_inflation_in;
  } else if (baseline_eval) {
    double lag1 = 0.0;
    for (double r : newey_west(*baseline_eval, Eigen::MatrixXd(), false).lag1)
      if (std::isfinite(r)) lag1 = std::max(lag1, r);
    lag1 = std::min(lag1, 0.99);
    far_inflation = (1 + lag1) / (1 - lag1);
  }
  auto give_up_level = [&] {
    double m = std::numeric_limits<double>::infinity();
    for (const auto& p : pts)
      if (!p.failed && std::isfinite(p.cost)) m = std::min(m, n * p.cost * p.cost);
    if (!std::isfinite(m) || !(n > 0)) return std::numeric_limits<double>::infinity();
    const double far = m + kFarRises * white_rise(m) * far_inflation;
    return std::sqrt(far / n);
  };
  // Evaluate the profile at u values in parallel, each warm-started from the predicted start below, else
  // from the nearest known point (whose Jacobian is the first step's either way), or from `starts[i]`
  // (baseline-parameter values) where given. A result at a u already in the profile replaces that
  // point when it is lower (another warm start reached a better basin).
  bool full_polish = false;  // no level: the refinement of the interval's ends
  auto evaluate = [&](const std::vector<double>& us, const std::vector<std::vector<double>>& starts = {}) {
    std::vector<Point> fresh(us.size());
    const double give_up = full_polish ? std::numeric_limits<double>::infinity() : give_up_level();
    // Over the points, and within a point's polish where there are fewer points than threads.
    const int t = threads();
    const int per_point = std::max(1, detail::thread_count(t) / std::max<int>(1, static_cast<int>(us.size())));
    detail::parallel_for(us.size(), t, [&](std::size_t i) {
      fresh[i].u = us[i];
      fresh[i].cost = std::numeric_limits<double>::infinity();
      if (cancel && cancel->load()) return;
      std::vector<ParameterSpec> ps = specs;
      const Point* near = nullptr;
      for (const auto& p : pts)
        if (!near || std::abs(p.u - us[i]) < std::abs(near->u - us[i])) near = &p;
      const std::vector<double>* start = i < starts.size() ? &starts[i] : (near ? &near->values : nullptr);
      // A predicted start: between two profile points, on the chord through their solutions; beyond
      // the known ones, along the line through the two nearest on that side, a step at most as long as
      // theirs. Clamped to the bounds.
      std::vector<double> predicted;
      if (i >= starts.size()) {
        const Point* lo = nullptr;
        const Point* hi = nullptr;
        for (const auto& p : pts) {
          if (p.failed || p.values.size() != specs.size()) continue;
          if (p.u < us[i] && (!lo || p.u > lo->u)) lo = &p;
          if (p.u > us[i] && (!hi || p.u < hi->u)) hi = &p;
        }
        const Point* a = lo ? lo : hi;  // v = a + f (b - a)
        const Point* b = lo ? hi : nullptr;
        double f = 0.0;
        if (a && b) {
          f = (us[i] - a->u) / (b->u - a->u);
        } else if (a) {
          for (const auto& p : pts)
            if (&p != a && !p.failed && p.values.size() == specs.size() && (lo ? p.u < a->u : p.u > a->u) &&
                (!b || std::abs(p.u - a->u) < std::abs(b->u - a->u)))
              b = &p;
          if (b) f = -std::min(1.0, (us[i] - a->u) / (a->u - b->u));
        }
        if (a && b) {
          predicted.resize(specs.size());
          for (std::size_t k = 0; k < predicted.size(); ++k)
            predicted[k] = std::clamp(a->values[k] + f * (b->values[k] - a->values[k]), specs[k].lower, specs[k].upper);
        }
      }
      // The first Jacobian: that of the point whose solution the start is (the profile's free coordinates
      // are the same at every point).
      const std::vector<double>* hint = nullptr;
      if (start && near && start == &near->values) {
        if (!near->jacobian.empty()) hint = &near->jacobian;
      } else if (start && !start->empty()) {
        for (const auto& p : pts)
          if (p.values == *start && !p.jacobian.empty()) { hint = &p.jacobian; break; }
      }
      ps.back().initial = ps.back().lower = ps.back().upper = from_u(us[i]);
      ps.back().fixed = true;
      ps.back().log_scale = false;
      // Polished from `from` (baseline-parameter values; empty: the baseline fit's).
      auto polish = [&](const std::vector<double>& from, const std::vector<double>* jac) {
        for (std::size_t k = 0; k + 1 < ps.size(); ++k) ps[k].initial = from.empty() ? specs[k].initial : from[k];
        const ParameterTransform tf(ps);
        const Objective obj(fit, tf, oo);
        const LocalResult r = polish_lm(obj, tf.initial_unit(), inner_iterations, cancel, per_point, jac, so_in.jacobian == "sensitivities", give_up);
        fresh[i].tried.push_back(from);
        fresh[i].evals += r.evaluations;
        if (fresh[i].values.empty() || (fresh[i].failed && !r.failed_returned) ||
            (fresh[i].failed == r.failed_returned && r.cost_returned < fresh[i].cost)) {
          fresh[i].cost = r.cost_returned;
          fresh[i].values = tf.to_values(r.u_returned);
          fresh[i].jacobian = r.jacobian;
          fresh[i].failed = r.failed_returned;
          fresh[i].gave_up = r.gave_up;
        }
      };
      const std::vector<double> none;
      const std::vector<double>& from = start ? *start : none;
      polish(predicted.empty() ? from : predicted, hint);
      // A predicted start whose polish ends in a failing simulation: polished again from the neighbour's
      // solution itself (a line through two solutions can point out of the region that simulates).
      if (!predicted.empty() && fresh[i].failed && !(cancel && cancel->load())) polish(from, hint);
    });
    for (auto& f : fresh) {
      out.evaluations += f.evals;
      auto same = std::find_if(pts.begin(), pts.end(), [&](const Point& p) { return p.u == f.u; });
      if (same == pts.end()) {
        pts.push_back(std::move(f));
      } else {
        same->tried.insert(same->tried.end(), f.tried.begin(), f.tried.end());
        if (f.cost < same->cost) {
          same->cost = f.cost;
          same->values = std::move(f.values);
          same->jacobian = std::move(f.jacobian);
          same->failed = f.failed;
          same->gave_up = f.gave_up;
        }
      }
    }
    std::sort(pts.begin(), pts.end(), [](const Point& a, const Point& b) { return a.u < b.u; });
  };
  const double ulo = to_u(grid_lower), uhi = to_u(grid_upper);
  const double outer_lo = to_u(x.lower), outer_hi = to_u(x.upper);
  std::vector<double> coarse{to_u(x.initial)};
  const int g = std::max(3, grid_points);
  for (int i = 0; i < g; ++i) {
    const double u = ulo + (uhi - ulo) * i / (g - 1.0);
    if (std::abs(u - coarse.front()) > 1e-9 * std::max(1.0, std::abs(u))) coarse.push_back(u);
  }
  {
    // Continuation: the off value first, then outward along each side, each point started where the
    // line through the two inner ones points (the two sides in parallel). Measured on
    // configs/diagnose_orthosis.yaml: 5511 -> 5012 evaluations (with the Jacobian hint and the
    // bisection points started on the chord), and lower profile values far from the minimum (afo_damping
    // at c = 10: RSS/n 1.0167^2 -> 0.9994^2), where every point polished from the baseline fit stopped
    // at the 8-iteration cap.
    evaluate({coarse.front()});
    std::vector<double> up, down;
    for (std::size_t i = 1; i < coarse.size(); ++i) (coarse[i] > coarse.front() ? up : down).push_back(coarse[i]);
    std::sort(up.begin(), up.end());
    std::sort(down.begin(), down.end(), std::greater<>());
    for (std::size_t j = 0; j < std::max(up.size(), down.size()); ++j) {
      std::vector<double> us;
      if (j < up.size()) us.push_back(up[j]);
      if (j < down.size()) us.push_back(down[j]);
      evaluate(us);
    }
  }
  auto best_index = [&] {
    std::size_t b = 0;
    for (std::size_t i = 1; i < pts.size(); ++i)
      if (pts[i].cost < pts[b].cost) b = i;
    return b;
  };
  auto rss = [&](std::size_t i) { return n * pts[i].cost * pts[i].cost; };
  // Past the grid: where the profile's outermost point on a side still lies below the line `thr()`
  // (and is not the off value: a damping's 0 is where the effect ends), the profile goes on by the
  // grid's step, continued from the two outermost points, until it crosses the line or reaches the
  // outer limit. A truth beyond the grid (AFO damping 12 on a grid to 10) gets its minimum and its
  // interval instead of an interval cut at the grid's end. Nothing changes where the profile crosses
  // the line within the grid.
  const double u_off = to_u(x.initial);
  const double grid_step = (uhi - ulo) / (g - 1.0);
  auto extend = [&](const std::function<double()>& thr) {
    bool grew = false;
    auto open = [&](std::size_t i, double limit) {
      const double tol = 1e-12 * std::max(1.0, std::abs(limit));
      return !pts[i].failed && std::isfinite(pts[i].cost) && std::abs(pts[i].u - limit) > tol && std::abs(pts[i].u - u_off) > tol &&
             rss(i) <= thr();
    };
    while (!pts.empty() && !(cancel && cancel->load())) {
      std::vector<double> us;
      if (open(0, outer_lo)) us.push_back(std::max(outer_lo, pts.front().u - grid_step));
      if (open(pts.size() - 1, outer_hi)) us.push_back(std::min(outer_hi, pts.back().u + grid_step));
      if (us.empty()) break;
      evaluate(us);
      grew = true;
    }
    return grew;
  };
  // Profile likelihood (RSS = n cost^2), s^2 = RSS_min / (n - p): the 95 % interval is where the
  // profile lies below RSS_min + chi2(1, 0.95) s^2 (times rise_inflation), its ends where the profile
  // crosses that line. Until the AR(1) probe below sets rise_inflation it is 1: the white-noise line
  // over the best point so far (the interval's own line is checked again after the probe).
  auto threshold = [&] {
    const double m = rss(best_index());
    return m + white_rise(m) * out.rise_inflation;
  };
  // The minimum is refined (bisection, then the repair of spikes); where an end comes below the line
  // only then (a repaired point lower than the coarse one was), the profile goes on past it and the
  // minimum is refined again.
  for (int stage = 0; stage < 3; ++stage) {
    if (!extend(threshold) && stage > 0) break;
    for (int round = 0; round < 5; ++round) {
      const std::size_t b = best_index();
      std::vector<double> us;
      if (b > 0) us.push_back(0.5 * (pts[b - 1].u + pts[b].u));
      if (b + 1 < pts.size()) us.push_back(0.5 * (pts[b].u + pts[b + 1].u));
      evaluate(us);
    }
    // Repair the profile where it is not convex near its minimum: a point whose neighbours' chord lies
    // within twice the interval's threshold rise (chi2(1, 0.95) s^2) of the minimum, and which lies
    // above that chord by more than a quarter of the rise, is polished again from its lower
    // neighbour's solution. A polish started from the baseline fit or from a neighbour in another
    // basin (a stiffer AFO standing in for a shifted neutral angle) can stall and leave a spike, which
    // the parabola below reads as curvature: measured on afo_neutral_angle (truth 5.45 deg, seed 33)
    // an interval [3.36, 3.72] deg where the other seeds gave 3 to 8 deg wide ones; repaired
    // [1.61, 5.04]. No extra evaluations where the profile is convex.
    for (int pass = 0; pass < 3; ++pass) {
      const double m = rss(best_index());
      const double quarter = 0.25 * white_rise(m);
      std::vector<double> us;
      std::vector<std::vector<double>> starts;
      for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
        const double f = (pts[i].u - pts[i - 1].u) / (pts[i + 1].u - pts[i - 1].u);
        const double chord = rss(i - 1) + f * (rss(i + 1) - rss(i - 1));
        if (!(rss(i) > chord + quarter) || chord > m + 8.0 * quarter) continue;
        const Point& from = pts[i - 1].cost < pts[i + 1].cost ? pts[i - 1] : pts[i + 1];
        if (from.values.empty() || std::find(pts[i].tried.begin(), pts[i].tried.end(), from.values) != pts[i].tried.end())
          continue;  // already polished from there
        us.push_back(pts[i].u);
        starts.push_back(from.values);
      }
      if (us.empty()) break;
      evaluate(us, starts);
    }
  }
  // A residual correlated in time (`baseline_eval` given: a measured trial, whose residual is model
  // error): the interval's line rises by the AR(1) sandwich variance along the extension's effect over
  // its white-noise variance (the sandwich-adjusted profile likelihood, as the fit report adjusts its
  // profiles). The effect is the residual's change from the baseline fit to the best profile point,
  // the other parameters refitted at both: on a linear model the extension's sensitivity with theirs
  // projected out. A local difference at the best point measured the jump of a contact event there
  // instead (Moore strides 2-4, ground_offset at a cliff: factor 1 where the other candidates had
  // 1.6-3.7). With the white-noise line, Moore strides 2-4 gave metatarsal_damping c 57.5 [57.4, 57.7].
  if (baseline_eval && !(cancel && cancel->load())) {
    const Point& pb = pts[best_index()];
    if (!pb.failed && pb.values.size() == specs.size()) {
      const Evaluation eb = out.objective->evaluate_values(pb.values, threads());
      ++out.evaluations;
      if (!eb.failed && eb.residuals.size() == baseline_eval->residuals.size()) {
        Eigen::MatrixXd d(static_cast<Eigen::Index>(eb.residuals.size()), 1);
        for (std::size_t i = 0; i < eb.residuals.size(); ++i) d(static_cast<Eigen::Index>(i), 0) = eb.residuals[i] - baseline_eval->residuals[i];
        out.rise_inflation = ar1_variance_inflation(eb, d, 0);
      }
    }
  }
  // Where the extension matters (the profile at its off value lies above the line), each end is
  // refined twice: the outer point of the crossing is polished again from the inner point's
  // solution, and a new point is put at the linear crossing, warm-started there too. Points far
  // from the minimum are warm-started from the baseline fit or from a coarse neighbour, and their
  // polish can stop short of the profile: measured on afo_neutral_angle (hidden-effect seed 22),
  // RSS 6.96 at 5 deg where a multi-start fit reaches 6.83.
  const auto off_it = std::find_if(pts.begin(), pts.end(), [&](const Point& p) { return p.u == u_off; });
  const bool matters = off_it != pts.end() && n * off_it->cost * off_it->cost > threshold();
  // The ends read the values of the points on either side of each crossing: from here on, no point's
  // polish stops above the level.
  full_polish = true;
  // Each side's crossing of the line `thr` next to the best point: f(inner, outer), the points below and
  // above it.
  auto at_crossings = [&](double thr, const std::function<void(std::size_t, std::size_t)>& f) {
    const std::size_t b = best_index();
    for (std::size_t i = b; i-- > 0;)
      if (rss(i) > thr) { f(i + 1, i); break; }
    for (std::size_t i = b + 1; i < pts.size(); ++i)
      if (rss(i) > thr) { f(i - 1, i); break; }
  };
  // The interval's own line, raised by the AR(1) inflation on a measured trial, may lie above points
  // where the white-noise line stopped the profile, and a point polished again below (the crossings'
  // refinement, the full polish of a stopped point) may bring an end below the line: the profile goes
  // on past it, and its ends are refined again. Measured on the hidden-effect test's plantarflexion-stop
  // trial: afo_neutral_angle's 15 deg point came below the line only here ([4.94, 15] -> [4.94, 20.24]).
  for (int stage = 0; stage < 3; ++stage) {
    if (!extend(threshold) && stage > 0) break;
    for (int round = 0; round < 2 && matters; ++round) {
      const double thr = threshold();
      std::vector<double> us;
      std::vector<std::vector<double>> starts;
      auto refine = [&](std::size_t inner, std::size_t outer) {
        const Point& in = pts[inner];
        if (in.values.empty()) return;
        if (std::find(pts[outer].tried.begin(), pts[outer].tried.end(), in.values) == pts[outer].tried.end()) {
          us.push_back(pts[outer].u);
          starts.push_back(in.values);
        }
        const double f = (thr - rss(inner)) / (rss(outer) - rss(inner));
        const double uc = in.u + f * (pts[outer].u - in.u);
        const double gap = std::abs(pts[outer].u - in.u);
        if (std::abs(uc - in.u) > 0.02 * gap && std::abs(uc - pts[outer].u) > 0.02 * gap) {
          us.push_back(uc);
          starts.push_back(in.values);
        }
      };
      at_crossings(thr, refine);
      if (us.empty()) break;
      evaluate(us, starts);
    }
    // The first point above the line on each side of the best one, where its polish stopped above the
    // level (a grid point the refinement did not replace, or no refinement: the off value below the line),
    // is polished again in full from its inner neighbour's solution: the crossing reads its value.
    for (int pass = 0; pass < 3; ++pass) {
      std::vector<double> us;
      std::vector<std::vector<double>> starts;
      auto repolish = [&](std::size_t inner, std::size_t outer) {
        if (!pts[outer].gave_up || pts[inner].values.empty()) return;
        if (std::find(pts[outer].tried.begin(), pts[outer].tried.end(), pts[inner].values) != pts[outer].tried.end()) return;
        us.push_back(pts[outer].u);
        starts.push_back(pts[inner].values);
      };
      at_crossings(threshold(), repolish);
      if (us.empty()) break;
      evaluate(us, starts);
    }
  }
  const std::size_t b = best_index();
  const double thr = threshold();
  double u_hat = pts[b].u;
  {
    // The estimate: the vertex of a least-squares parabola through the five profile points nearest
    // the best one, which averages the numerical noise of the profile (integration tolerance, inner
    // polish) around a flat minimum.
    std::vector<std::size_t> idx(pts.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::stable_sort(idx.begin(), idx.end(), [&](std::size_t i, std::size_t j) {
      return std::abs(pts[i].u - pts[b].u) < std::abs(pts[j].u - pts[b].u);
    });
    idx.resize(std::min<std::size_t>(5, idx.size()));
    bool left = false, right = false;
    for (std::size_t i : idx) { left |= pts[i].u < pts[b].u; right |= pts[i].u > pts[b].u; }
    if (idx.size() >= 4 && left && right && std::isfinite(rss(b))) {
      Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
      Eigen::Vector3d y = Eigen::Vector3d::Zero();
      double umin = pts[b].u, umax = pts[b].u;
      for (std::size_t i : idx) {
        if (!std::isfinite(pts[i].cost)) continue;
        const double du = pts[i].u - pts[b].u;
        const Eigen::Vector3d phi(1.0, du, du * du);
        A += phi * phi.transpose();
        y += phi * rss(i);
        umin = std::min(umin, pts[i].u);
        umax = std::max(umax, pts[i].u);
      }
      const Eigen::Vector3d c = A.ldlt().solve(y);
      if (c.allFinite() && c(2) > 0) u_hat = std::clamp(pts[b].u - c(1) / (2 * c(2)), umin, umax);
    }
  }
  // The ends: the first crossing of the line on each side of the best point, linear between
  // profile points; the profile's outermost point where it never crosses it (the outer limit, or
  // the grid's end where the profile could not go on: a failed simulation there).
  const double u_first = pts.front().u < ulo - 1e-9 * grid_step ? pts.front().u : ulo;
  const double u_last = pts.back().u > uhi + 1e-9 * grid_step ? pts.back().u : uhi;
  double lo = u_first, hi = u_last;
  at_crossings(thr, [&](std::size_t inner, std::size_t outer) {
    const double f = (thr - rss(inner)) / (rss(outer) - rss(inner));
    (outer < inner ? lo : hi) = pts[inner].u + f * (pts[outer].u - pts[inner].u);
  });
  out.lo_at_bound = lo == u_first && std::abs(u_first - u_off) > 1e-12 * std::max(1.0, std::abs(u_first));
  out.hi_at_bound = hi == u_last && std::abs(u_last - u_off) > 1e-12 * std::max(1.0, std::abs(u_last));
  out.lower = u_first == ulo ? grid_lower : from_u(u_first);
  out.upper = u_last == uhi ? grid_upper : from_u(u_last);
  out.value = from_u(u_hat);
  out.ci_lo = from_u(std::min(lo, u_hat));
  out.ci_hi = from_u(std::max(hi, u_hat));
  out.values_best = pts[b].values;
  out.cost_best = pts[b].cost;
  for (const auto& p : pts) {
    out.grid.push_back(from_u(p.u));
    out.profile.push_back(p.cost);
    out.point_values.push_back(p.values);
    out.point_gave_up.push_back(p.gave_up);
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace gaitid::identify::detail
