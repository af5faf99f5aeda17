#include "profile_likelihood.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>

#include "gaitid/identify/optimizer.hpp"
#include "parallel.hpp"
#include "report_format.hpp"

namespace gaitid::identify::detail {

namespace {
// Residual sum of squares (deg^2) at unit coordinates u, counted in `evals`.
double rss_at(const Objective& objective, const std::vector<double>& u, long& evals) {
  ++evals;
  const Evaluation e = objective.evaluate_unit(u);
  double rss = 0.0;  // from the residuals: with weighting "likelihood" the cost is no root mean square
  for (double x : e.residuals) rss += x * x;
  return rss;
}

// Profile of free parameter k in the unit box: the least residual sum of squares over the other
// free parameters with u_k held, re-fitted by BOBYQA from `warm` (updated to the optimum).
double profile_rss(const Objective& objective, int k, double uk, std::vector<double>& warm, int budget, long& evals) {
  const int p = static_cast<int>(warm.size());
  std::vector<double> u = warm;
  u[static_cast<std::size_t>(k)] = uk;
  if (p == 1) return rss_at(objective, u, evals);
  std::vector<double> x;  // the others
  for (int j = 0; j < p; ++j)
    if (j != k) x.push_back(u[static_cast<std::size_t>(j)]);
  LocalProblem problem;
  problem.dimension = p - 1;
  problem.evaluate = [&](const std::vector<double>& xx) {
    std::size_t i = 0;
    for (std::size_t j = 0; j < u.size(); ++j)
      if (static_cast<int>(j) != k) u[j] = xx[i++];
    Evaluation e;
    e.cost = rss_at(objective, u, evals);  // BOBYQA on the residual sum of squares
    return e;
  };
  NloptSettings settings;
  settings.max_evaluations = budget;
  settings.xtol_rel = 1e-4;
  settings.initial_step = 0.05;
  // A forced stop or roundoff keeps the best point NLopt returned.
  x = NloptLocal("bobyqa", settings).minimize(problem, x).u_returned;
  std::size_t i = 0;
  for (int j = 0; j < p; ++j)
    if (j != k) u[static_cast<std::size_t>(j)] = x[i++];
  const double best = rss_at(objective, u, evals);
  warm = u;
  return best;
}

// One side (+1 / -1) of parameter k's 95 % profile interval: walk out from the fit by doubling steps
// until the profile crosses rss0 + chi2 s^2, then bisect. Returns the crossing in unit coordinates
// (the bound where none is found); `lower_rss` gets the least profile value seen.
double profile_side(const Objective& objective, int k, const std::vector<double>& u_best, double rss0, double threshold,
                    double step0, int side, int budget, long& evals, double& lower_rss, bool& at_bound,
                    const std::function<bool()>& stop, bool& stopped) {
  std::vector<double> warm = u_best;
  double a = u_best[static_cast<std::size_t>(k)], rss_a = rss0, step = step0;
  at_bound = false;
  for (int walk = 0; walk < 8; ++walk) {
    const double b = std::clamp(a + side * step, 0.0, 1.0);
    if (stop()) {
      stopped = true;
      return a;
    }
    if (b == a) {
      at_bound = true;
      return a;
    }
    std::vector<double> w = warm;
    const double rss_b = profile_rss(objective, k, b, w, budget, evals);
    lower_rss = std::min(lower_rss, rss_b);
    if (rss_b >= threshold) {
      double lo = a, hi = b, rlo = rss_a, rhi = rss_b;
      std::vector<double> wlo = warm;
      for (int it = 0; it < 3; ++it) {
        const double m = 0.5 * (lo + hi);
        if (stop()) {
          stopped = true;
          return lo;
        }
        std::vector<double> wm = wlo;
        const double rm = profile_rss(objective, k, m, wm, budget, evals);
        lower_rss = std::min(lower_rss, rm);
        if (rm >= threshold) {
          hi = m;
          rhi = rm;
        } else {
          lo = m;
          rlo = rm;
          wlo = wm;
        }
      }
      const double f = rhi > rlo ? (threshold - rlo) / (rhi - rlo) : 0.5;
      return lo + std::clamp(f, 0.0, 1.0) * (hi - lo);
    }
    a = b;
    rss_a = rss_b;
    warm = w;
    step *= 2.0;  // at a bound, the next clamp gives b == a and returns there
  }
  at_bound = true;  // never crossed within the walk: as far as the walk went
  return a;
}
}  // namespace

void add_profile_intervals(const Objective& objective, const SearchResult& s, const Eigen::MatrixXd& cov_u, double rss0,
                           const ReportOptions& options, FitReport& r, const std::vector<double>& inflation) {
  const ParameterTransform& tf = objective.transform();
  const int p = tf.n_free();
  const double rr = rss0;
  const double n = static_cast<double>(r.n_residuals);
  // With correlated-residual intervals the likelihood-ratio threshold is scaled by each parameter's
  // variance inflation (the sandwich-adjusted profile: chi2's calibration assumes white residuals).
  auto threshold_of = [&](int k) {
    return rr + 3.8415 * r.s2 * (static_cast<std::size_t>(k) < inflation.size() ? inflation[static_cast<std::size_t>(k)] : 1.0);
  };
  struct Task { int k, side; double u = 0, lower_rss = 0; bool at_bound = false, stopped = false; long evals = 0; };
  // A budget (search.max_time_s' remainder) or a signal cuts the profile: never checked without one.
  const auto start = std::chrono::steady_clock::now();
  const std::function<bool()> stop = [&] {
    if (options.cancel && options.cancel->load()) return true;
    return options.max_time_s > 0.0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > options.max_time_s;
  };
  std::vector<Task> tasks;
  for (int kk = 0; kk < p; ++kk)
    for (int side : {-1, +1}) tasks.push_back({kk, side});
  parallel_for(tasks.size(), options.threads, [&](std::size_t i) {
    Task& t = tasks[i];
    const double se = std::sqrt(std::max(0.0, cov_u(t.k, t.k)));
    const double step0 = std::clamp(std::isfinite(se) && se > 0.0 ? se : 0.05, 0.01, 0.25);
    t.lower_rss = rr;
    t.u = profile_side(objective, t.k, s.u_best, rr, threshold_of(t.k), step0, t.side, options.profile_inner_evals, t.evals,
                       t.lower_rss, t.at_bound, stop, t.stopped);
  });
  std::vector<int> free_to_param;
  for (std::size_t i = 0; i < r.parameters.size(); ++i)
    if (!r.parameters[i].fixed) free_to_param.push_back(static_cast<int>(i));
  for (const Task& t : tasks) {
    ParameterReport& pr = r.parameters[static_cast<std::size_t>(free_to_param[static_cast<std::size_t>(t.k)])];
    r.profile_evaluations += t.evals;
    if (t.stopped || pr.profile_note.rfind("not profiled", 0) == 0) {
      pr.profiled = false;
      pr.profile_note = std::string("not profiled: ") +
                        (options.cancel && options.cancel->load() ? "interrupted" : "the time budget (search.max_time_s) ran out");
      continue;
    }
    pr.profiled = true;
    const double v = tf.value_at(t.k, t.u);
    if (t.side < 0) pr.profile_lo = v;
    else pr.profile_hi = v;
    if (t.at_bound) pr.profile_note += std::string(pr.profile_note.empty() ? "" : "; ") + (t.side < 0 ? "reaches the lower bound" : "reaches the upper bound");
    if (t.lower_rss < rr - 1e-9 * std::max(1.0, rr))
      pr.profile_note += std::string(pr.profile_note.empty() ? "" : "; ") + "a lower cost lies on the profile (RMSE " +
                         fmt(std::sqrt(t.lower_rss / n)) + (r.channels.size() > 1 ? " in sigma units" : " deg") + "): the search stopped short";
  }
}

}  // namespace gaitid::identify::detail
