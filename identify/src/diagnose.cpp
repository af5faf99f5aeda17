#include "gaitid/identify/diagnose.hpp"

#include "least_squares.hpp"
#include "parallel.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace gaitid::identify {

namespace {
constexpr double kDeg = M_PI / 180.0;

double sumsq(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return s;
}
double rms(const std::vector<double>& v) { return v.empty() ? 0.0 : std::sqrt(sumsq(v) / static_cast<double>(v.size())); }

std::string fmt(double v, int prec = 4) {
  char b[64];
  if (!std::isfinite(v)) return v > 0 ? "inf" : (v < 0 ? "-inf" : "nan");
  if (v != 0.0 && (std::abs(v) >= 1e5 || std::abs(v) < 1e-3)) std::snprintf(b, sizeof b, "%.*g", prec, v);
  else std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

double pearson(const std::vector<double>& x, const std::vector<double>& y, double* slope) {
  const std::size_t n = std::min(x.size(), y.size());
  if (n < 3) return 0.0;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) { mx += x[i]; my += y[i]; }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0, syy = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (slope) *slope = sxx > 0 ? sxy / sxx : 0.0;
  return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;
}

/// Upper tail of chi-square with one degree of freedom.
double chi2_1_sf(double x) { return x <= 0 ? 1.0 : std::erfc(std::sqrt(0.5 * x)); }

ExtensionParameter P(const char* key, const char* par, double to_model, const char* unit, double lo, double hi,
                     bool log_scale, double probe) {
  ExtensionParameter p;
  p.key = key;
  p.parameter = par;
  p.to_model = to_model;
  p.unit = unit;
  p.lower = lo;
  p.upper = hi;
  p.log_scale = log_scale;
  p.probe = probe;
  return p;
}
}  // namespace

const std::vector<Extension>& extension_catalogue() {
  // Probe: step added to the off value (linear) or factor on it (log) for the sensitivity.
  static const std::vector<Extension> cat = {
      {"afo_damping", "viscous damping of the AFO", P("c", "afo.c", 1.0, "N m s/rad", 0.0, 10.0, false, 0.5), true},
      {"afo_neutral_angle", "the AFO's rest angle differs from 0",
       P("theta0_deg", "afo.theta0", kDeg, "deg", -15.0, 15.0, false, 1.0), true},
      {"afo_bilinear", "different AFO stiffness in plantarflexion (k_pf) and dorsiflexion (k)",
       P("k_pf", "afo.k_pf", 1.0, "N m/rad", 1.0, 1000.0, true, 1.5), true},
      {"metatarsal_damping", "viscous damping of the metatarsal spring",
       P("c", "metatarsal.c", 1.0, "N m s/rad", 0.0, 60.0, false, 2.0), false},
      {"midfoot_contact", "a fourth contact sphere under the midfoot",
       P("cN", "midfoot.cN", 1.0, "N/m^n", 1e3, 1e9, true, 100.0), false},
      {"moment_delay", "a time shift between the measured moment and the kinematics (+: the moment acts later)",
       P("delay_ms", "moment_delay", 1e-3, "ms", -50.0, 50.0, false, 5.0), false},
      {"ground_offset", "the floor sits higher (+) or lower than assumed",
       P("offset_mm", "ground_offset", 1e-3, "mm", -15.0, 15.0, false, 1.0), false},
  };
  return cat;
}

const Extension& find_extension(const std::string& name) {
  std::vector<std::string> names;
  for (const auto& e : extension_catalogue()) {
    if (e.name == name) return e;
    names.push_back(e.name);
  }
  throw std::invalid_argument("unknown extension '" + name + "' (did you mean '" + closest_name(name, names) + "'?)");
}

double extension_off_value(const Extension& e, const ModelOptions& base) {
  if (e.name == "afo_bilinear") return base.afo_k_pf >= 0 ? base.afo_k_pf : base.afo_k;
  if (e.name == "midfoot_contact") return e.parameter.lower;  // the softest sphere: carries next to nothing
  return get_parameter(base, e.parameter.parameter) / e.parameter.to_model;
}

void enable_extension(ModelOptions& o, const Extension& e, double user_value) {
  apply_parameter(o, e.parameter.parameter, user_value * e.parameter.to_model);
}

bool extension_enabled(const ModelOptions& o, const Extension& e) {
  if (e.name == "afo_damping") return o.afo_c != 0.0;
  if (e.name == "afo_neutral_angle") return o.afo_theta0 != 0.0;
  if (e.name == "afo_bilinear") return o.afo_k_pf >= 0.0;
  if (e.name == "metatarsal_damping") return o.metatarsal_c != 0.0;
  if (e.name == "midfoot_contact") return o.midfoot;
  if (e.name == "moment_delay") return o.moment_delay != 0.0;
  if (e.name == "ground_offset") return o.ground_offset != 0.0;
  return false;
}

ResidualStats residual_stats(const std::vector<double>& r, double noise_deg) {
  ResidualStats s;
  s.n = static_cast<int>(r.size());
  if (r.empty()) return s;
  double sum = 0;
  for (double x : r) sum += x;
  s.bias_deg = sum / s.n;
  s.rmse_deg = rms(r);
  double c0 = 0, c1 = 0, dw = 0;
  for (int i = 0; i < s.n; ++i) {
    const double a = r[static_cast<std::size_t>(i)] - s.bias_deg;
    c0 += a * a;
    if (i > 0) {
      const double b = r[static_cast<std::size_t>(i - 1)] - s.bias_deg;
      c1 += a * b;
      const double d = r[static_cast<std::size_t>(i)] - r[static_cast<std::size_t>(i - 1)];
      dw += d * d;
    }
  }
  s.lag1_autocorrelation = c0 > 0 ? c1 / c0 : 0.0;
  const double ss = sumsq(r);
  s.durbin_watson = ss > 0 ? dw / ss : 0.0;
  // Wald-Wolfowitz runs of the sign about zero (the model should leave no bias either).
  int n1 = 0, n2 = 0, prev = 0;
  for (double x : r) {
    const int sg = x > 0 ? 1 : (x < 0 ? -1 : 0);
    if (!sg) continue;
    (sg > 0 ? n1 : n2)++;
    if (sg != prev) ++s.runs;
    prev = sg;
  }
  const double N = n1 + n2;
  if (n1 > 0 && n2 > 0 && N > 2) {
    s.runs_expected = 2.0 * n1 * n2 / N + 1.0;
    const double var = 2.0 * n1 * n2 * (2.0 * n1 * n2 - N) / (N * N * (N - 1.0));
    s.runs_z = var > 0 ? (s.runs - s.runs_expected) / std::sqrt(var) : 0.0;
    s.runs_p = 0.5 * std::erfc(-s.runs_z / std::sqrt(2.0));  // P(Z <= z): too few runs
  } else {
    s.runs_expected = 1.0;
    s.runs_z = -std::numeric_limits<double>::infinity();
    s.runs_p = 0.0;  // one sign throughout: a pure bias
  }
  if (noise_deg > 0) {
    s.noise_deg = noise_deg;
  } else {
    // White noise of variance s^2 gives second differences of variance 6 s^2; a smooth residual adds little.
    double d2 = 0;
    int m = 0;
    for (int i = 1; i + 1 < s.n; ++i) {
      const double d = r[static_cast<std::size_t>(i + 1)] - 2.0 * r[static_cast<std::size_t>(i)] + r[static_cast<std::size_t>(i - 1)];
      d2 += d * d;
      ++m;
    }
    s.noise_deg = m > 0 ? std::sqrt(d2 / (6.0 * m)) : 0.0;
    s.noise_estimated = true;
  }
  s.systematic = s.runs_p < 1e-3 && s.rmse_deg > 1.5 * s.noise_deg;
  return s;
}

namespace {
std::vector<double> residuals_at(const Objective& obj, const std::vector<double>& values) {
  return obj.evaluate_values(values).residuals;
}

/// The inner polish of the profile and of the baseline: Levenberg-Marquardt with a forward-difference
/// Jacobian (step 1e-3). Least squares with small residuals converges in a few iterations where a
/// derivative-free trust region needs many more evaluations. (The search's adaptive 1 % step made
/// these warm-started polishes worse: afo_neutral_angle, hidden-effect seed 22, RSS 7.12 against
/// 6.96 at 5 deg.)
using detail::LmResult;
LmResult polish_lm(const Objective& obj, std::vector<double> u, int max_iter, const std::atomic<bool>* cancel) {
  detail::LmOptions o;
  o.max_iterations = max_iter;
  o.retry_step = 1e-2;
  return detail::levenberg_marquardt(obj, std::move(u), o, {}, [cancel] { return cancel && cancel->load(); });
}

/// Refit one candidate by its profile: at each value of the extension parameter, the baseline
/// parameters are polished locally with the extension held (warm-started from the baseline fit, or
/// from the neighbouring profile point). A coarse grid over the bounds, then bisection rounds around
/// the best point, then a parabola through the best three points gives the estimate and the
/// profile-likelihood interval. The profile steps over the cliffs that contact events put in the
/// cost (a foot that leaves the floor a sample earlier), where a single local search stalls.
struct Refit {
  std::shared_ptr<Objective> objective;  ///< baseline parameters + the extension, all free
  std::vector<double> values_best;       ///< at the best profile point
  double cost_best = 0;
  std::vector<double> grid, profile;     ///< extension value (model units), best RMSE there, sorted
  double value = 0, ci_lo = 0, ci_hi = 0;  ///< model units, from the profile
  long evaluations = 0;
  double wall_s = 0;
};

Refit refit_candidate(const std::vector<std::shared_ptr<const StanceModel>>& fit, const std::vector<ParameterSpec>& base_specs,
                      const std::vector<double>& base_values, const Extension& e, double off_user,
                      const ObjectiveOptions& oo, const SearchOptions& so_in, int grid_points, int n_params_total,
                      std::size_t n_residuals, const std::atomic<bool>* cancel) {
  const auto t0 = std::chrono::steady_clock::now();
  const ExtensionParameter& ep = e.parameter;
  std::vector<ParameterSpec> specs = base_specs;
  for (std::size_t i = 0; i < specs.size(); ++i) specs[i].initial = base_values[i];
  ParameterSpec x;
  x.name = ep.parameter;
  x.lower = std::min(ep.lower, off_user) * ep.to_model;
  x.upper = std::max(ep.upper, off_user) * ep.to_model;
  if (x.lower > x.upper) std::swap(x.lower, x.upper);
  x.log_scale = ep.log_scale;
  x.initial = off_user * ep.to_model;
  specs.push_back(x);
  Refit out;
  out.objective = std::make_shared<Objective>(fit, ParameterTransform(specs), oo);
  // Profile coordinate: u = value or log(value).
  auto to_u = [&](double v) { return x.log_scale ? std::log(v) : v; };
  auto from_u = [&](double u) { return x.log_scale ? std::exp(u) : u; };
  /// A profile point; `tried` holds the warm starts (baseline parameters) it was polished from.
  struct Point { double u, cost; std::vector<double> values; long evals; std::vector<std::vector<double>> tried; };
  std::vector<Point> pts;
  const int inner_iterations = std::max(2, so_in.local_max_evals);
  // Evaluate the profile at u values in parallel, each warm-started from the nearest known point, or
  // from `starts[i]` (baseline-parameter values) where given. A result at a u already in the profile
  // replaces that point when it is lower (another warm start reached a better basin).
  auto evaluate = [&](const std::vector<double>& us, const std::vector<std::vector<double>>& starts = {}) {
    std::vector<Point> fresh(us.size());
    detail::parallel_for(us.size(), so_in.threads, [&](std::size_t i) {
      fresh[i].u = us[i];
      fresh[i].cost = std::numeric_limits<double>::infinity();
      if (cancel && cancel->load()) return;
      std::vector<ParameterSpec> ps = specs;
      const Point* near = nullptr;
      for (const auto& p : pts)
        if (!near || std::abs(p.u - us[i]) < std::abs(near->u - us[i])) near = &p;
      const std::vector<double>* start = i < starts.size() ? &starts[i] : (near ? &near->values : nullptr);
      if (start && !start->empty())
        for (std::size_t k = 0; k + 1 < ps.size(); ++k) ps[k].initial = (*start)[k];
      fresh[i].tried.push_back(start ? *start : std::vector<double>{});
      ps.back().initial = ps.back().lower = ps.back().upper = from_u(us[i]);
      ps.back().fixed = true;
      ps.back().log_scale = false;
      const ParameterTransform tf(ps);
      const Objective obj(fit, tf, oo);
      const LmResult r = polish_lm(obj, tf.initial_unit(), inner_iterations, cancel);
      fresh[i].cost = r.cost;
      fresh[i].values = tf.to_values(r.u);
      fresh[i].evals = r.evaluations;
    });
    for (auto& f : fresh) {
      out.evaluations += f.evals;
      auto same = std::find_if(pts.begin(), pts.end(), [&](const Point& p) { return p.u == f.u; });
      if (same == pts.end()) {
        pts.push_back(std::move(f));
      } else {
        if (!f.tried.empty()) same->tried.push_back(f.tried.front());
        if (f.cost < same->cost) {
          same->cost = f.cost;
          same->values = std::move(f.values);
        }
      }
    }
    std::sort(pts.begin(), pts.end(), [](const Point& a, const Point& b) { return a.u < b.u; });
  };
  const double ulo = to_u(x.lower), uhi = to_u(x.upper);
  std::vector<double> coarse{to_u(x.initial)};
  const int g = std::max(3, grid_points);
  for (int i = 0; i < g; ++i) {
    const double u = ulo + (uhi - ulo) * i / (g - 1.0);
    if (std::abs(u - coarse.front()) > 1e-9 * std::max(1.0, std::abs(u))) coarse.push_back(u);
  }
  evaluate(coarse);
  auto best_index = [&] {
    std::size_t b = 0;
    for (std::size_t i = 1; i < pts.size(); ++i)
      if (pts[i].cost < pts[b].cost) b = i;
    return b;
  };
  for (int round = 0; round < 5; ++round) {
    const std::size_t b = best_index();
    std::vector<double> us;
    if (b > 0) us.push_back(0.5 * (pts[b - 1].u + pts[b].u));
    if (b + 1 < pts.size()) us.push_back(0.5 * (pts[b].u + pts[b + 1].u));
    evaluate(us);
  }
  const double n = static_cast<double>(n_residuals);
  auto rss = [&](std::size_t i) { return n * pts[i].cost * pts[i].cost; };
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
    const double quarter = 0.25 * 3.841 * m / std::max(1.0, n - n_params_total);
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
  // Profile likelihood (RSS = n cost^2), s^2 = RSS_min / (n - p): the 95 % interval is where the
  // profile lies below RSS_min + chi2(1, 0.95) s^2, its ends where the profile crosses that line.
  auto threshold = [&] {
    const double m = rss(best_index());
    return m + 3.841 * m / std::max(1.0, n - n_params_total);
  };
  // Where the extension matters (the profile at its off value lies above the line), each end is
  // refined twice: the outer point of the crossing is polished again from the inner point's
  // solution, and a new point is put at the linear crossing, warm-started there too. Points far
  // from the minimum are warm-started from the baseline fit or from a coarse neighbour, and their
  // polish can stop short of the profile: measured on afo_neutral_angle (hidden-effect seed 22),
  // RSS 6.96 at 5 deg where a multi-start fit reaches 6.83.
  const double u_off = to_u(x.initial);
  const auto off_it = std::find_if(pts.begin(), pts.end(), [&](const Point& p) { return p.u == u_off; });
  const bool matters = off_it != pts.end() && n * off_it->cost * off_it->cost > threshold();
  for (int round = 0; round < 2 && matters; ++round) {
    const std::size_t b = best_index();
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
    for (std::size_t i = b; i-- > 0;)
      if (rss(i) > thr) { refine(i + 1, i); break; }
    for (std::size_t i = b + 1; i < pts.size(); ++i)
      if (rss(i) > thr) { refine(i - 1, i); break; }
    if (us.empty()) break;
    evaluate(us, starts);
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
  // profile points; a bound where the profile never crosses it.
  double lo = ulo, hi = uhi;
  for (std::size_t i = b; i-- > 0;)
    if (rss(i) > thr) {
      const double f = (thr - rss(i + 1)) / (rss(i) - rss(i + 1));
      lo = pts[i + 1].u + f * (pts[i].u - pts[i + 1].u);
      break;
    }
  for (std::size_t i = b + 1; i < pts.size(); ++i)
    if (rss(i) > thr) {
      const double f = (thr - rss(i - 1)) / (rss(i) - rss(i - 1));
      hi = pts[i - 1].u + f * (pts[i].u - pts[i - 1].u);
      break;
    }
  out.value = from_u(u_hat);
  out.ci_lo = from_u(std::min(lo, u_hat));
  out.ci_hi = from_u(std::max(hi, u_hat));
  out.values_best = pts[b].values;
  out.cost_best = pts[b].cost;
  for (const auto& p : pts) {
    out.grid.push_back(from_u(p.u));
    out.profile.push_back(p.cost);
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace

Diagnosis diagnose(const std::vector<std::shared_ptr<const StanceModel>>& fit,
                   const std::vector<std::shared_ptr<const StanceModel>>& heldout,
                   const std::vector<ParameterSpec>& baseline, const SearchOptions& baseline_search,
                   const ObjectiveOptions& oo, const DiagnoseOptions& opt, const std::atomic<bool>* cancel,
                   const std::function<void(const std::string&)>& log) {
  if (fit.empty()) throw std::invalid_argument("diagnose: no trial to fit");
  const auto t0 = std::chrono::steady_clock::now();
  auto say = [&](const std::string& s) { if (log) log(s); };
  Diagnosis d;
  validate(baseline);
  for (const auto& b : baseline) {
    int trial = -1;
    split_trial_suffix(b.name, &trial);
    if (trial >= 0)
      throw std::invalid_argument("parameters." + b.name + ": diagnose does not take per-trial parameters (name@j): its held-out "
                                  "trials and candidate refits share every parameter");
  }
  // 1. Baseline fit.
  const Objective base_obj(fit, ParameterTransform(baseline), oo);
  d.baseline_search = run_search(base_obj, baseline_search, cancel);
  {
    // Converge the baseline fully: every candidate is compared with it, and a baseline stopped a
    // little short would hand each candidate a spurious gain.
    const LmResult lm = polish_lm(base_obj, d.baseline_search.u_best, 10, cancel);
    if (lm.cost < d.baseline_search.cost_final) {
      d.baseline_search.u_best = lm.u;
      d.baseline_search.values_best = base_obj.transform().to_values(lm.u);
      d.baseline_search.cost_final = lm.cost;
      d.baseline_search.termination += "; Levenberg-Marquardt polish";
    }
    d.baseline_search.evaluations += lm.evaluations;
  }
  d.baseline = make_report(base_obj, d.baseline_search);
  d.evaluations = base_obj.evaluations();
  const std::vector<double>& vbest = d.baseline_search.values_best;
  std::vector<std::string> names;
  for (const auto& s : baseline) names.push_back(s.name);
  say("baseline fit: RMSE " + fmt(d.baseline_search.cost_initial) + " -> " + fmt(d.baseline_search.cost_final) + " deg, " +
      std::to_string(d.baseline_search.evaluations) + " evaluations");

  // 2. Residual over stance and its regressors (ankle residuals only, trials concatenated).
  std::vector<std::pair<std::string, std::string>> reg_names;
  std::vector<std::vector<double>> reg;
  auto regressor = [&](const std::string& name, const std::string& unit) -> std::vector<double>& {
    for (std::size_t i = 0; i < reg_names.size(); ++i)
      if (reg_names[i].first == name) return reg[i];
    reg_names.emplace_back(name, unit);
    reg.emplace_back();
    return reg.back();
  };
  for (std::size_t ti = 0; ti < fit.size(); ++ti) {
    const StanceModel& m = *fit[ti];
    const StanceSimulation sim = m.simulate(names, vbest);
    const auto& meas = m.measured_ankle();
    const auto& mom = m.measured_moment();
    const auto& tt = m.output_times();
    for (std::size_t k = 0; k < meas.size(); ++k) {
      const bool have = k < sim.ankle.size();
      double res = have ? (sim.ankle[k] - meas[k]) / kDeg : oo.failure_penalty_deg;
      res = std::clamp(res, -oo.failure_penalty_deg, oo.failure_penalty_deg);
      d.t.push_back(tt[k]);
      d.residual_deg.push_back(res);
      d.trial_of_sample.push_back(static_cast<int>(ti));
      regressor("ankle angle (measured)", "deg").push_back(meas[k] / kDeg);
      const double w = have ? sim.ankle_velocity[k] / kDeg : 0.0;
      regressor("ankle angular velocity (simulated)", "deg/s").push_back(w);
      regressor("sign of ankle angular velocity", "1").push_back(w > 0 ? 1.0 : (w < 0 ? -1.0 : 0.0));
      for (std::size_t j = 0; j < sim.sphere_names.size(); ++j) {
        const double fn = have ? sim.sphere_fn[j][k] : 0.0;
        regressor(sim.sphere_names[j] + " normal force", "N").push_back(fn);
        regressor(sim.sphere_names[j] + " in contact", "1").push_back(fn > 0 ? 1.0 : 0.0);
        regressor(sim.sphere_names[j] + " tangential speed", "m/s").push_back(have ? std::abs(sim.sphere_slip[j][k]) : 0.0);
      }
      regressor("time since heel strike", "s").push_back(tt[k] - tt.front());
      const std::size_t a = k > 0 ? k - 1 : k, b = k + 1 < mom.size() ? k + 1 : k;
      regressor("measured moment rate", "N m/s").push_back(b > a ? (mom[b] - mom[a]) / (tt[b] - tt[a]) : 0.0);
      regressor("measured moment", "N m").push_back(mom[k]);
    }
  }
  d.n_residuals = static_cast<int>(d.residual_deg.size());
  d.n_baseline_parameters = d.baseline.n_free;
  d.residual = residual_stats(d.residual_deg, opt.noise_deg);
  for (const auto& tr : d.baseline.trials) d.phases.push_back(tr.phases);
  for (std::size_t i = 0; i < reg.size(); ++i) {
    if (reg[i].size() != d.residual_deg.size()) continue;  // a sphere missing from some trial
    RegressorCorrelation rc;
    rc.name = reg_names[i].first;
    rc.unit = reg_names[i].second;
    rc.r = pearson(reg[i], d.residual_deg, &rc.slope);
    d.regressors.push_back(rc);
  }
  std::stable_sort(d.regressors.begin(), d.regressors.end(),
                   [](const RegressorCorrelation& a, const RegressorCorrelation& b) { return std::abs(a.r) > std::abs(b.r); });
  if (!heldout.empty()) d.heldout_rmse_deg = Objective(heldout, ParameterTransform(baseline), oo).evaluate_values(vbest).cost;
  say("residual: RMSE " + fmt(d.residual.rmse_deg) + " deg, bias " + fmt(d.residual.bias_deg) + ", runs " +
      std::to_string(d.residual.runs) + " (expected " + fmt(d.residual.runs_expected, 1) + ", p " + fmt(d.residual.runs_p, 3) +
      "), " + (d.residual.systematic ? "systematic" : "consistent with noise"));

  // 3. Candidates: applicable catalogue entries not already in the model.
  const ModelOptions best_opts = fit.front()->options_with(names, vbest);
  std::vector<const Extension*> cands;
  if (opt.candidates.empty()) {
    for (const auto& e : extension_catalogue()) cands.push_back(&e);
  } else {
    for (const auto& n : opt.candidates) cands.push_back(&find_extension(n));
  }
  // The residual of the full evaluation (matches Objective: includes GRF terms when weighted).
  const std::vector<double> r0 = residuals_at(base_obj, vbest);
  const Eigen::Map<const Eigen::VectorXd> r0v(r0.data(), static_cast<Eigen::Index>(r0.size()));
  const Eigen::MatrixXd J = unit_jacobian(base_obj, d.baseline_search.u_best, r0);
  Eigen::MatrixXd Q;  // orthonormal basis of the baseline Jacobian's columns
  if (J.cols() > 0) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinU);
    const Eigen::VectorXd sv = svd.singularValues();
    int rank = 0;
    for (int i = 0; i < sv.size(); ++i) rank += sv(i) > 1e-8 * std::max(1.0, sv(0));
    Q = svd.matrixU().leftCols(rank);
  }
  const double n = static_cast<double>(r0.size());
  const double rss0 = sumsq(r0);
  const double sigma2 = std::pow(std::max(d.residual.noise_deg, 1e-6), 2);
  for (const Extension* e : cands) {
    CandidateResult c;
    c.name = e->name;
    c.description = e->description;
    c.key = e->parameter.key;
    c.unit = e->parameter.unit;
    if (e->needs_afo && !best_opts.afo) {
      c.note = "not applicable: no AFO in this model";
      d.candidates.push_back(c);
      continue;
    }
    if (extension_enabled(best_opts, *e) ||
        std::find(names.begin(), names.end(), e->parameter.parameter) != names.end()) {
      c.note = "already in the model";
      d.candidates.push_back(c);
      continue;
    }
    if (cancel && cancel->load()) {
      c.note = "not run: interrupted";
      d.candidates.push_back(c);
      continue;
    }
    // Score: the residual's share along the extension's sensitivity, after projecting out what the
    // baseline parameters can already absorb.
    const double off = extension_off_value(*e, best_opts);
    const double probe = e->parameter.log_scale ? off * e->parameter.probe : off + e->parameter.probe;
    std::vector<std::string> pn = names;
    pn.push_back(e->parameter.parameter);
    std::vector<ParameterSpec> ps = baseline;
    ParameterSpec xs;
    xs.name = e->parameter.parameter;
    xs.initial = xs.lower = xs.upper = probe * e->parameter.to_model;
    xs.fixed = true;
    ps.push_back(xs);
    std::vector<double> pv = vbest;
    pv.push_back(xs.initial);
    const std::vector<double> r1 = Objective(fit, ParameterTransform(ps), oo).evaluate_values(pv).residuals;
    Eigen::VectorXd s(static_cast<Eigen::Index>(r0.size()));
    for (Eigen::Index i = 0; i < s.size(); ++i) s(i) = r1[static_cast<std::size_t>(i)] - r0[static_cast<std::size_t>(i)];
    if (Q.cols() > 0) s -= Q * (Q.transpose() * s);
    const double ss = s.squaredNorm();
    const double rs = r0v.dot(s);
    c.score = ss > 0 && rss0 > 0 ? rs * rs / (ss * rss0) : 0.0;
    c.score_chi2 = ss > 0 ? rs * rs / (ss * sigma2) : 0.0;

    // Warm-started refit along the extension's profile.
    Refit rf = refit_candidate(fit, baseline, vbest, *e, off, oo, opt.refit, opt.profile_points,
                               d.baseline.n_free + 1, r0.size(), cancel);
    c.evaluations = rf.evaluations;
    d.evaluations += rf.evaluations;
    c.wall_s = rf.wall_s;
    for (double gv : rf.grid) c.profile_values.push_back(gv / e->parameter.to_model);
    c.profile_rmse_deg = rf.profile;
    if (rf.values_best.empty()) {
      c.note = "not run: interrupted";
      d.candidates.push_back(c);
      continue;
    }
    // Standard errors of the other parameters from the residual Jacobian at the profile's best point.
    SearchResult at;
    at.values_best = rf.values_best;
    at.u_best = rf.objective->transform().to_unit(rf.values_best);
    at.cost_initial = d.baseline_search.cost_final;
    at.cost_final = rf.cost_best;
    at.evaluations = rf.evaluations;
    at.wall_s = rf.wall_s;
    at.termination = "profile of " + e->parameter.parameter;
    at.options_used = opt.refit;
    const FitReport rep = make_report(*rf.objective, at);
    d.evaluations += 2L * rf.objective->transform().n_free() + 1;
    c.parameters = rep.parameters;
    const Evaluation ev = rf.objective->evaluate_values(rf.values_best);
    c.rss = std::min(sumsq(ev.residuals), rss0);  // nested: the refit can always fall back on the baseline
    c.rmse_deg = std::sqrt(c.rss / n);
    c.refit_ok = !ev.failed;
    c.residual_deg.assign(ev.residuals.begin(), ev.residuals.begin() + std::min<std::ptrdiff_t>(ev.residuals.size(), d.n_residuals));
    const double dll = n * std::log(std::max(c.rss, 1e-300) / std::max(rss0, 1e-300));
    c.delta_bic = dll + std::log(n);
    c.delta_aic = dll + 2.0;
    c.lrt = -dll;
    c.lrt_p = chi2_1_sf(c.lrt);
    const double tm = e->parameter.to_model;
    c.value = rf.value / tm;
    c.ci_lo = std::min(rf.ci_lo, rf.ci_hi) / tm;
    c.ci_hi = std::max(rf.ci_lo, rf.ci_hi) / tm;
    if (tm < 0) std::swap(c.ci_lo, c.ci_hi);
    c.stderr_ = (c.ci_hi - c.ci_lo) / (2 * 1.96);
    const ParameterReport& xp = rep.parameters.back();
    c.at_bound = xp.at_bound;
    c.residual = residual_stats(std::vector<double>(ev.residuals.begin(), ev.residuals.begin() +
                                                    std::min<std::ptrdiff_t>(ev.residuals.size(), d.n_residuals)),
                                d.residual.noise_estimated ? 0.0 : d.residual.noise_deg);
    if (!heldout.empty())
      c.heldout_rmse_deg = Objective(heldout, rf.objective->transform(), oo).evaluate_values(rf.values_best).cost;
    // Sensitivity of the answer: each headline parameter with the extension included at its fitted
    // value, against the baseline's value and interval.
    for (const auto& bp : d.baseline.parameters) {
      if (bp.fixed || bp.name.rfind("initial.", 0) == 0) continue;
      const auto it = std::find_if(rep.parameters.begin(), rep.parameters.end(), [&](const ParameterReport& q) { return q.name == bp.name; });
      if (it == rep.parameters.end()) continue;
      ParameterShift sh;
      sh.name = bp.name;
      sh.baseline = bp.value;
      sh.with_candidate = it->value;
      const double lo = bp.profiled ? bp.profile_lo : bp.ci_lo, hi = bp.profiled ? bp.profile_hi : bp.ci_hi;
      sh.half_width = sh.with_candidate >= sh.baseline ? hi - bp.value : bp.value - lo;
      sh.ratio = sh.half_width > 0 && std::isfinite(sh.half_width) ? std::abs(sh.with_candidate - sh.baseline) / sh.half_width : 0.0;
      if (sh.ratio > c.max_shift_ratio) {
        c.max_shift_ratio = sh.ratio;
        c.max_shift_parameter = sh.name;
      }
      c.shifts.push_back(sh);
    }
    say("candidate " + c.name + ": " + c.key + " = " + fmt(c.value) + " " + c.unit + ", RMSE " + fmt(c.rmse_deg) +
        " deg, dBIC " + fmt(c.delta_bic, 2) + ", score " + fmt(c.score, 3));
    d.candidates.push_back(c);
  }
  std::stable_sort(d.candidates.begin(), d.candidates.end(),
                   [](const CandidateResult& a, const CandidateResult& b) { return a.score > b.score; });

  // 4. Verdict: the candidate with the lowest Delta BIC, if it earns its parameter.
  Verdict& v = d.verdict;
  v.rmse_before_deg = d.residual.rmse_deg;
  v.rmse_after_deg = d.residual.rmse_deg;
  v.heldout_before_deg = v.heldout_after_deg = d.heldout_rmse_deg;
  const CandidateResult* win = nullptr;
  for (const auto& c : d.candidates) {
    if (!c.note.empty()) continue;
    const bool earns = c.delta_bic < -opt.min_delta_bic && c.lrt_p < opt.lrt_alpha &&
                       (heldout.empty() || c.heldout_rmse_deg < d.heldout_rmse_deg);
    if (earns && (!win || c.delta_bic < win->delta_bic)) win = &c;
  }
  if (win) {
    v.cause = win->name;
    v.key = win->key;
    v.unit = win->unit;
    v.value = win->value;
    v.ci_lo = win->ci_lo;
    v.ci_hi = win->ci_hi;
    v.rmse_after_deg = win->rmse_deg;
    v.delta_bic = win->delta_bic;
    v.lrt_p = win->lrt_p;
    v.heldout_after_deg = win->heldout_rmse_deg;
    v.systematic_left = win->residual.systematic;
    v.statement = win->name + " (" + win->description + "): " + win->key + " = " + fmt(win->value, 3) + " " + win->unit +
                  " [" + fmt(win->ci_lo, 3) + ", " + fmt(win->ci_hi, 3) + "], RMSE " + fmt(v.rmse_before_deg, 3) + " -> " +
                  fmt(v.rmse_after_deg, 3) + " deg, dBIC " + fmt(v.delta_bic, 1);
    if (v.systematic_left) v.statement += "; a systematic residual remains";
  } else {
    v.systematic_left = d.residual.systematic;
    v.statement = d.residual.systematic ? "systematic residual left that no catalogue entry explains"
                                        : "none: the residual is consistent with noise and no candidate earns its parameter";
    // Not a clean "none" when a candidate the data favour would move a headline parameter by more
    // than its own interval: the one that moves one most.
    // Family-wise: the likelihood-ratio level is shared among the candidates refitted (Bonferroni), so
    // that over the whole catalogue a null trial is flagged at most lrt_alpha of the time.
    int refitted = 0;
    for (const auto& c : d.candidates) refitted += c.note.empty() && c.refit_ok;
    const double alpha_each = opt.lrt_alpha / std::max(1, refitted);
    const CandidateResult* flag = nullptr;
    for (const auto& c : d.candidates) {
      if (!c.note.empty() || !c.refit_ok || !(c.lrt_p < alpha_each) || !(c.max_shift_ratio > 1.0)) continue;
      if (!flag || c.max_shift_ratio > flag->max_shift_ratio) flag = &c;
    }
    if (flag) {
      const ParameterShift* sh = nullptr;
      for (const auto& x : flag->shifts)
        if (x.name == flag->max_shift_parameter) sh = &x;
      v.cause = "inconclusive";
      v.flagged = flag->name;
      v.key = flag->key;
      v.unit = flag->unit;
      v.value = flag->value;
      v.ci_lo = flag->ci_lo;
      v.ci_hi = flag->ci_hi;
      v.rmse_after_deg = flag->rmse_deg;
      v.delta_bic = flag->delta_bic;
      v.lrt_p = flag->lrt_p;
      v.heldout_after_deg = flag->heldout_rmse_deg;
      v.statement = "inconclusive: " + flag->name + " (" + flag->description + "), " + flag->key + " = " + fmt(flag->value, 3) + " " +
                    flag->unit + " [" + fmt(flag->ci_lo, 3) + ", " + fmt(flag->ci_hi, 3) + "], is favoured by the data (LRT p " +
                    fmt(flag->lrt_p, 3) + " < " + fmt(alpha_each, 4) + ", the level over " + std::to_string(refitted) + " candidates; dBIC " + fmt(flag->delta_bic, 1) + ", short of the -" + fmt(opt.min_delta_bic, 1) +
                    " a verdict needs) and would move " + (sh ? sh->name + " from " + fmt(sh->baseline, 4) + " to " + fmt(sh->with_candidate, 4) +
                    ", " + fmt(flag->max_shift_ratio, 3) + " times its interval" : std::string("a headline parameter")) +
                    ": do not read the baseline's value as it stands; fit with the extension, or with more data";
    }
  }
  d.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  say("verdict: " + v.statement);
  return d;
}

std::string diagnosis_text(const Diagnosis& d) {
  std::ostringstream o;
  o << "gaitid diagnosis\n================\n\n";
  o << "Baseline fit: RMSE " << fmt(d.baseline.cost_initial) << " -> " << fmt(d.baseline.cost_final) << " deg, "
    << d.n_baseline_parameters << " free parameters, " << d.n_residuals << " residuals\n";
  for (const auto& p : d.baseline.parameters)
    o << "  " << p.name << " = " << fmt(p.value) << (p.fixed ? " (fixed)" : "") << "\n";
  o << "\nResidual (simulated - measured ankle angle)\n";
  const ResidualStats& r = d.residual;
  o << "  RMSE " << fmt(r.rmse_deg) << " deg, bias " << fmt(r.bias_deg) << " deg, lag-1 autocorrelation "
    << fmt(r.lag1_autocorrelation, 3) << ", Durbin-Watson " << fmt(r.durbin_watson, 3) << "\n";
  o << "  runs " << r.runs << " (expected " << fmt(r.runs_expected, 1) << ", z " << fmt(r.runs_z, 2) << ", p "
    << fmt(r.runs_p, 3) << "), noise level " << fmt(r.noise_deg) << " deg" << (r.noise_estimated ? " (estimated)" : " (given)")
    << ": " << (r.systematic ? "SYSTEMATIC" : "consistent with noise") << "\n";
  for (std::size_t i = 0; i < d.phases.size(); ++i)
    for (const auto& ph : d.phases[i])
      o << "  trial " << i << " " << ph.name << ": RMSE " << fmt(ph.rmse_deg) << " deg, bias " << fmt(ph.bias_deg) << " deg ("
        << ph.samples << " samples)\n";
  if (d.heldout_rmse_deg >= 0) o << "  held-out trials: RMSE " << fmt(d.heldout_rmse_deg) << " deg\n";
  o << "\nCorrelation of the residual with physical regressors (strongest first)\n";
  for (std::size_t i = 0; i < d.regressors.size() && i < 10; ++i)
    o << "  " << d.regressors[i].name << ": r = " << fmt(d.regressors[i].r, 3) << " (slope " << fmt(d.regressors[i].slope, 3)
      << " deg/" << d.regressors[i].unit << ")\n";
  o << "\nCandidates (ranked by the residual's share along their sensitivity)\n";
  o << "  name                 score   parameter                          RMSE (deg)  dBIC      dAIC      LRT p      held-out\n";
  for (const auto& c : d.candidates) {
    char b[400];
    if (!c.note.empty()) {
      std::snprintf(b, sizeof b, "  %-20s %s\n", c.name.c_str(), c.note.c_str());
    } else {
      const std::string par = c.key + " = " + fmt(c.value, 3) + " " + c.unit;
      std::snprintf(b, sizeof b, "  %-20s %-7s %-34s %-11s %-9s %-9s %-10s %s\n", c.name.c_str(), fmt(c.score, 3).c_str(),
                    par.c_str(), fmt(c.rmse_deg).c_str(), fmt(c.delta_bic, 2).c_str(), fmt(c.delta_aic, 2).c_str(),
                    fmt(c.lrt_p, 3).c_str(), c.heldout_rmse_deg >= 0 ? fmt(c.heldout_rmse_deg).c_str() : "-");
    }
    o << b;
  }
  bool any_shift = false;
  for (const auto& c : d.candidates) any_shift = any_shift || !c.shifts.empty();
  if (any_shift) {
    o << "\nSensitivity of the answer: headline parameters with each candidate at its fitted value (x: times the baseline's 95 % interval)\n";
    for (const auto& c : d.candidates) {
      if (c.shifts.empty()) continue;
      o << "  " << c.name << ":";
      for (const auto& sh : c.shifts)
        o << " " << sh.name << " " << fmt(sh.baseline, 4) << " -> " << fmt(sh.with_candidate, 4) << " (" << fmt(sh.ratio, 2) << "x)";
      o << "\n";
    }
  }
  o << "\nVerdict: " << d.verdict.cause << (d.verdict.flagged.empty() ? "" : " (" + d.verdict.flagged + ")") << "\n  "
    << d.verdict.statement << "\n";
  if (d.verdict.heldout_before_deg >= 0)
    o << "  held-out RMSE " << fmt(d.verdict.heldout_before_deg) << " -> " << fmt(d.verdict.heldout_after_deg) << " deg\n";
  o << "\nEvaluations " << d.evaluations << ", wall time " << fmt(d.wall_s, 2) << " s\n";
  return o.str();
}

}  // namespace gaitid::identify
