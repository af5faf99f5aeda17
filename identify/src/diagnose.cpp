#include "gaitid/identify/diagnose.hpp"

#include "diagnose_detail.hpp"
#include "residual_covariance.hpp"
#include "parallel.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace gaitid::identify {

using namespace detail;

namespace {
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

/// A candidate's 95 % interval for a sentence: "[lo, hi]", and which end is where the profile stopped
/// (the catalogue's outer limit) rather than a crossing of the interval's line (an interval cut there is
/// not the data's).
std::string interval_text(const CandidateResult& c) {
  std::string s = "[" + fmt(c.ci_lo, 3) + ", " + fmt(c.ci_hi, 3) + "]";
  if (c.ci_open == "no") return s;
  const char* which = c.ci_open == "both" ? "both ends are" : c.ci_open == "lower" ? "the lower end is" : "the upper end is";
  return s + " (" + which + " where the profile stops (the catalogue's outer limit): the data allow values beyond it)";
}

/// "the first stride" or "the first N strides": the left-out values a stride check reports.
std::string first_strides_text(const StrideCheck& s) {
  return s.value.size() == 1 ? "the first stride" : "the first " + std::to_string(s.value.size()) + " strides";
}

/// A stride-checked candidate's left-out values and how they compare with its interval, for a sentence.
std::string stride_text(const CandidateResult& c) {
  const StrideCheck& s = c.strides;
  const bool part = s.stopped_early();
  std::string t = "leaving out one of the " + std::to_string(s.strides) + " strides at a time it is ";
  for (std::size_t j = 0; j < s.value.size(); ++j) t += (j ? ", " : "") + fmt(s.value[j], 3);
  t += " " + c.unit + (part ? " (" + first_strides_text(s) + " left out: the check stopped there, the others could only widen the spread)" : "") + ", ";
  return t + (s.disagree ? "more spread than its interval allows (heterogeneity Q " + std::string(part ? "at least " : "") + fmt(s.q, 3) + " > " +
                               fmt(s.q_threshold, 3) + "), jackknife 95 % " + (part ? "at least " : "") + "[" + fmt(s.lo, 3) + ", " + fmt(s.hi, 3) + "]"
                         : "as its interval allows (heterogeneity Q " + fmt(s.q, 3) + " <= " + fmt(s.q_threshold, 3) + ")");
}

/// The clause for the candidates the stride check kept from the verdict ("" where none).
std::string stride_rejected_text(const std::vector<CandidateResult>& cands, const std::vector<std::string>& rejected) {
  std::string t;
  for (const auto& c : cands) {
    if (std::find(rejected.begin(), rejected.end(), c.name) == rejected.end()) continue;
    const StrideCheck& s = c.strides;
    t += t.empty() ? "; not named, earning their parameter on the strides together but not across them (leaving out one of the " +
                         std::to_string(s.strides) + " strides at a time, the values spread more than their interval allows: heterogeneity Q > " +
                         fmt(s.q_threshold, 3) + "; and the jackknife interval holds the off value):"
                   : ";";
    t += " " + c.name + " (dBIC " + fmt(c.delta_bic, 1) + "; left out";
    for (std::size_t j = 0; j < s.value.size(); ++j) t += (j ? ", " : " ") + fmt(s.value[j], 3);
    const std::string at_least = s.stopped_early() ? " at least" : "";
    t += " " + c.unit + (s.stopped_early() ? " (" + first_strides_text(s) + ": decided there)" : "") + "; Q" + at_least + " " +
         fmt(s.q, 1) + ";" + at_least + " [" + fmt(s.lo, 3) + ", " + fmt(s.hi, 3) + "], off " + fmt(s.off, 3) + ")";
  }
  return t;
}

/// Upper tail of chi-square with one degree of freedom.
double chi2_1_sf(double x) { return x <= 0 ? 1.0 : std::erfc(std::sqrt(0.5 * x)); }

/// Parameter `idx` along a candidate's profile at extension value `x` (model units): linear between
/// the two profile points that bracket x (each point's baseline parameters were refitted there).
double profile_value_at(const Refit& rf, double x, std::size_t idx) {
  const auto& g = rf.grid;
  if (g.empty() || rf.point_values.size() != g.size()) return std::numeric_limits<double>::quiet_NaN();
  auto at = [&](std::size_t i) { return idx < rf.point_values[i].size() ? rf.point_values[i][idx] : std::numeric_limits<double>::quiet_NaN(); };
  if (x <= g.front()) return at(0);
  if (x >= g.back()) return at(g.size() - 1);
  const std::size_t j = static_cast<std::size_t>(std::upper_bound(g.begin(), g.end(), x) - g.begin());
  const double w = g[j] > g[j - 1] ? (x - g[j - 1]) / (g[j] - g[j - 1]) : 0.0;
  return (1 - w) * at(j - 1) + w * at(j);
}

/// Family-wise bootstrap p value: the fraction of null trials whose largest statistic over the
/// catalogue reaches `lr` (with the observed trial counted among them).
double bootstrap_p_value(const Calibration& cal, double lr) {
  const auto& s = cal.null_largest;
  const auto above = static_cast<double>(s.end() - std::lower_bound(s.begin(), s.end(), lr));
  return (1.0 + above) / (1.0 + static_cast<double>(s.size()));
}

/// Widen d.robust by one candidate's profile (widen_robust_range), with the values where the profile
/// crosses its line (no room left there).
void widen_robust_ranges(Diagnosis& d, const Refit& rf, const CandidateResult& c, const Extension& e, double n, int n_params_total) {
  if (rf.grid.empty() || rf.point_values.size() != rf.grid.size() || rf.profile.size() != rf.grid.size()) return;
  std::vector<double> rss;
  double m = std::numeric_limits<double>::infinity();
  for (double cost : rf.profile) {
    rss.push_back(std::isfinite(cost) ? n * cost * cost : std::numeric_limits<double>::infinity());
    m = std::min(m, rss.back());
  }
  if (!std::isfinite(m)) return;
  const double rise = 3.841 * m / std::max(1.0, n - n_params_total) * rf.rise_inflation;
  rss.push_back(m + rise);
  rss.push_back(m + rise);
  for (RobustRange& rr : d.robust) {
    if (split_trial_suffix(rr.name) == e.redefines) continue;  // another quantity under the same name there
    const auto it = std::find_if(c.parameters.begin(), c.parameters.end(), [&](const ParameterReport& q) { return q.name == rr.name; });
    if (it == c.parameters.end()) continue;
    const std::size_t idx = static_cast<std::size_t>(it - c.parameters.begin());
    std::vector<double> values;
    for (const auto& pv : rf.point_values) values.push_back(idx < pv.size() ? pv[idx] : std::numeric_limits<double>::quiet_NaN());
    values.push_back(profile_value_at(rf, std::min(rf.ci_lo, rf.ci_hi), idx));
    values.push_back(profile_value_at(rf, std::max(rf.ci_lo, rf.ci_hi), idx));
    widen_robust_range(rr, rss, values, rise, it->log_scale, c.name);
  }
}

const char* const kNone = "none: the residual is consistent with noise and no candidate earns its parameter";
}  // namespace

void widen_robust_range(RobustRange& r, const std::vector<double>& rss, const std::vector<double>& values, double rise, bool log_scale,
                        const std::string& by) {
  double m = std::numeric_limits<double>::infinity();
  for (double q : rss)
    if (std::isfinite(q)) m = std::min(m, q);
  if (!std::isfinite(m) || !(rise > 0)) return;
  const double line = m + rise;
  const bool ratio = log_scale && r.value > 0 && r.lo > 0;
  for (std::size_t g = 0; g < rss.size() && g < values.size(); ++g) {
    const double v = values[g];
    if (!std::isfinite(rss[g]) || rss[g] > line || !std::isfinite(v)) continue;
    const double room = std::sqrt(std::max(0.0, line - rss[g]) / rise);
    const double lo = ratio ? v * std::pow(r.lo / r.value, room) : v - room * (r.value - r.lo);
    const double hi = ratio ? v * std::pow(r.hi / r.value, room) : v + room * (r.hi - r.value);
    if (lo < r.robust_lo) r.robust_lo = lo, r.lo_by = by;
    if (hi > r.robust_hi) r.robust_hi = hi, r.hi_by = by;
  }
}

/// The verdict. Fixed rule (no calibration): the candidate with the lowest Delta BIC below
/// -min_delta_bic with LRT p < lrt_alpha; flagged at lrt_alpha / candidates when it moves a headline
/// parameter past its interval. Calibrated rule: the largest statistic above the bootstrap threshold;
/// flagged above the flag threshold. Either way no worse on held-out trials.
void decide_verdict(Diagnosis& d, const DiagnoseOptions& opt, bool have_heldout) {
  Verdict& v = d.verdict;
  v = Verdict{};  // a verdict decided again (a study's fixed rule on a copy) keeps nothing of the last one
  const Calibration& cal = d.calibration;
  const bool boot = cal.trials > 0;
  v.rule = boot ? "bootstrap" : "delta_bic";
  v.rmse_before_deg = d.residual.rmse_deg;
  v.rmse_after_deg = d.residual.rmse_deg;
  v.heldout_before_deg = v.heldout_after_deg = d.heldout_rmse_deg;
  int refitted = 0;
  for (const auto& c : d.candidates) refitted += c.note.empty() && c.refit_ok;
  const double alpha_each = opt.lrt_alpha / std::max(1, refitted);
  auto take = [&](const CandidateResult& c) {
    v.key = c.key;
    v.unit = c.unit;
    v.value = c.value;
    v.ci_lo = c.ci_lo;
    v.ci_hi = c.ci_hi;
    v.ci_open = c.ci_open;
    v.rmse_after_deg = c.rmse_deg;
    v.delta_bic = c.delta_bic;
    v.lrt_p = c.lrt_p;
    v.lrt = c.lrt;
    v.heldout_after_deg = c.heldout_rmse_deg;
  };
  // A candidate earns its parameter on the fit trials together: by the calibrated or the fixed
  // criterion, and no worse held out.
  auto earns_together = [&](const CandidateResult& c) {
    if (!c.note.empty()) return false;
    const bool better_held = !have_heldout || c.heldout_rmse_deg < d.heldout_rmse_deg;
    return boot ? c.refit_ok && c.lrt > cal.threshold && better_held
                : c.delta_bic < -opt.min_delta_bic && c.lrt_p < opt.lrt_alpha && better_held;
  };
  // ... and the strides do not disagree about it (where the leave-one-stride-out check ran: StrideCheck::rejects).
  auto earns = [&](const CandidateResult& c) { return earns_together(c) && !c.strides.rejects(); };
  for (const auto& c : d.candidates)
    if (earns_together(c) && !earns(c)) v.stride_rejected.push_back(c.name);
  const std::string rejected_text = stride_rejected_text(d.candidates, v.stride_rejected);
  // Where the strides disagree (the check ran), the verdict's interval takes in the jackknife's, and
  // an end moved to the catalogue's outer limit says so.
  auto widen_by_strides = [&](const CandidateResult& c) {
    const StrideCheck& s = c.strides;
    if (!s.done || !s.disagree) return;
    bool lo_open = v.ci_open == "lower" || v.ci_open == "both", hi_open = v.ci_open == "upper" || v.ci_open == "both";
    if (s.lo < v.ci_lo) v.ci_lo = s.lo, lo_open = s.lo_at_bound;
    if (s.hi > v.ci_hi) v.ci_hi = s.hi, hi_open = s.hi_at_bound;
    v.ci_open = lo_open && hi_open ? "both" : lo_open ? "lower" : hi_open ? "upper" : "no";
  };
  const CandidateResult* win = nullptr;
  for (const auto& c : d.candidates)
    if (earns(c) && (!win || c.delta_bic < win->delta_bic)) win = &c;
  if (win) {
    v.cause = win->name;
    take(*win);
    widen_by_strides(*win);
    // The others that earn their parameter too, within alternative_delta_bic of the named one.
    std::vector<const CandidateResult*> alt;
    for (const auto& c : d.candidates)
      if (&c != win && earns(c) && c.delta_bic - win->delta_bic < opt.alternative_delta_bic) alt.push_back(&c);
    std::stable_sort(alt.begin(), alt.end(), [](const CandidateResult* a, const CandidateResult* b) { return a->delta_bic < b->delta_bic; });
    for (const auto* c : alt) v.alternatives.push_back(c->name);
    v.threshold = boot ? cal.threshold : std::log(static_cast<double>(d.n_residuals)) + opt.min_delta_bic;
    v.systematic_left = win->residual.systematic;
    v.statement = win->name + " (" + win->description + "): " + win->key + " = " + fmt(win->value, 3) + " " + win->unit +
                  " " + interval_text(*win) + ", RMSE " + fmt(v.rmse_before_deg, 3) + " -> " +
                  fmt(v.rmse_after_deg, 3) + " deg, dBIC " + fmt(v.delta_bic, 1);
    if (boot)
      v.statement += ", LR " + fmt(win->lrt, 2) + " > " + fmt(cal.threshold, 2) + " (bootstrap, " + fmt(100 * cal.false_alarm, 0) +
                     " % false alarms over the catalogue)";
    if (!alt.empty()) {
      v.statement += "; the data do not tell it from ";
      for (std::size_t i = 0; i < alt.size(); ++i)
        v.statement += (i ? ", " : "") + alt[i]->name + " (dBIC " + fmt(alt[i]->delta_bic, 1) + ")";
      v.statement += ", within " + fmt(opt.alternative_delta_bic, 1) + " of it";
    }
    if (win->strides.done) v.statement += "; " + stride_text(*win);
    if (v.systematic_left) v.statement += "; a systematic residual remains";
    v.statement += rejected_text;
    return;
  }
  v.systematic_left = d.residual.systematic;
  v.statement = (d.residual.systematic ? "systematic residual left that no catalogue entry explains" : kNone) + rejected_text;
  // Not a clean "none" when a candidate the data favour would move a headline parameter by more
  // than its own interval: the one that moves one most. Family-wise: with the fixed rule the
  // likelihood-ratio level is shared among the candidates refitted (Bonferroni); with the calibrated
  // rule the flag threshold is the bootstrap's.
  const CandidateResult* flag = nullptr;
  for (const auto& c : d.candidates) {
    if (!c.note.empty() || !c.refit_ok || !(c.max_shift_ratio > 1.0)) continue;
    if (boot ? !(c.lrt > cal.flag_threshold) : !(c.lrt_p < alpha_each)) continue;
    if (!flag || c.max_shift_ratio > flag->max_shift_ratio) flag = &c;
  }
  if (!flag) return;
  const ParameterShift* sh = nullptr;
  for (const auto& x : flag->shifts)
    if (x.name == flag->max_shift_parameter) sh = &x;
  v.cause = "inconclusive";
  v.flagged = flag->name;
  take(*flag);
  v.threshold = boot ? cal.flag_threshold : -2.0 * std::log(alpha_each);
  const std::string favoured_short =
      boot ? "LR " + fmt(flag->lrt, 2) + " > " + fmt(cal.flag_threshold, 2) + ", the bootstrap's flag threshold; dBIC " + fmt(flag->delta_bic, 1) +
                 ", LR short of the " + fmt(cal.threshold, 2) + " a verdict needs"
           : "LRT p " + fmt(flag->lrt_p, 3) + " < " + fmt(alpha_each, 4) + ", the level over " + std::to_string(refitted) +
                 " candidates; dBIC " + fmt(flag->delta_bic, 1) + ", short of the -" + fmt(opt.min_delta_bic, 1) + " a verdict needs";
  // What kept it from the verdict: the fit's criterion, or (held-out trials given) a worse held-out RMSE.
  const bool fit_earned = boot ? flag->lrt > cal.threshold : flag->delta_bic < -opt.min_delta_bic && flag->lrt_p < opt.lrt_alpha;
  // ... or the strides' disagreement (the leave-one-stride-out check; said below).
  const bool worse_held = have_heldout && !(flag->heldout_rmse_deg < d.heldout_rmse_deg);
  const std::string favoured =
      !fit_earned ? favoured_short
                  : favoured_short.substr(0, favoured_short.find("; ")) + "; it would earn its parameter on the fitted trials, but " +
                        (worse_held ? "held out it is worse: RMSE " + fmt(d.heldout_rmse_deg) + " -> " + fmt(flag->heldout_rmse_deg) + " deg"
                                    : std::string("not across the strides (below)"));
  v.statement = "inconclusive: " + flag->name + " (" + flag->description + "), " + flag->key + " = " + fmt(flag->value, 3) + " " +
                flag->unit + " " + interval_text(*flag) + ", is favoured by the data (" + favoured +
                ") and would move " +
                (sh ? sh->name + " from " + fmt(sh->baseline, 4) + " to " + fmt(sh->with_candidate, 4) + ", " + fmt(flag->max_shift_ratio, 3) +
                          " times its interval"
                    : std::string("a headline parameter")) +
                (flag->strides.rejects() ? ": do not read the baseline's value as it stands; the strides disagree about the extension (below), "
                                           "so fitting it would not settle the value either: look for what differs between the strides"
                                         : ": do not read the baseline's value as it stands; fit with the extension, or with more data");
  widen_by_strides(*flag);
  if (flag->strides.done && std::find(v.stride_rejected.begin(), v.stride_rejected.end(), flag->name) == v.stride_rejected.end())
    v.statement += "; " + stride_text(*flag);  // (a rejected one is in rejected_text)
  v.statement += rejected_text;
}

Diagnosis diagnose(const std::vector<std::shared_ptr<const StanceModel>>& fit,
                   const std::vector<std::shared_ptr<const StanceModel>>& heldout,
                   const std::vector<ParameterSpec>& baseline, const SearchOptions& baseline_search,
                   const ObjectiveOptions& oo_in, const DiagnoseOptions& opt, const std::atomic<bool>* cancel,
                   const std::function<void(const std::string&)>& log) {
  if (fit.empty()) throw std::invalid_argument("diagnose: no trial to fit");
  for (const std::string& j : {baseline_search.jacobian, opt.refit.jacobian}) check_jacobian_name(j, "diagnose: ");
  const auto t0 = std::chrono::steady_clock::now();
  auto say = [&](const std::string& s) { if (log) log(s); };
  Diagnosis d;
  bool out_of_time = false;  // a candidate skipped for search.max_time_s
  validate(baseline);
  if (opt.uncertainty != "auto" && opt.uncertainty != "white" && opt.uncertainty != "ar1")
    throw std::invalid_argument("diagnose.uncertainty: expected auto, white or ar1, found '" + opt.uncertainty + "'");
  if (opt.stride_check != "auto" && opt.stride_check != "on" && opt.stride_check != "off")
    throw std::invalid_argument("diagnose.stride_check: expected auto, on or off, found '" + opt.stride_check + "'");
  if (opt.metatarsal_check != "auto" && opt.metatarsal_check != "off")
    throw std::invalid_argument("diagnose.metatarsal_check: expected auto or off, found '" + opt.metatarsal_check + "'");
  if (opt.stride_check == "on" && fit.size() < 3)
    throw std::invalid_argument("diagnose.stride_check: on needs at least 3 fit trials (strides), found " + std::to_string(fit.size()));
  // 1. Baseline fit. With weighting "likelihood" (each channel's noise variance unknown) the channels'
  // sigmas are settled as `gaitid fit` settles them (fit_channels), and every later objective of the
  // diagnosis (candidate refits, held-out trials, bootstrap) divides by the baseline's settled sigmas:
  // Levenberg-Marquardt then steps in the maximum-likelihood metric of the baseline, and the
  // likelihood-ratio statistic below profiles each channel's variance out separately.
  ObjectiveOptions oo = oo_in;
  if (oo.weighting == "likelihood") {
    const ChannelFit cf = fit_channels(fit, ParameterTransform(baseline), oo, baseline_search, cancel);
    oo = cf.options;
    d.baseline_search = cf.search;
  }
  const Objective base_obj(fit, ParameterTransform(baseline), oo);
  if (oo.weighting != "likelihood") d.baseline_search = run_search(base_obj, baseline_search, cancel);
  {
    // Converge the baseline fully: every candidate is compared with it, and a baseline stopped a
    // little short would hand each candidate a spurious gain.
    const LocalResult lm = polish_lm(base_obj, d.baseline_search.u_best, 10, cancel, thread_count(baseline_search.threads), nullptr,
                                     baseline_search.jacobian == "sensitivities");
    if (lm.cost_returned < d.baseline_search.cost_final) {
      d.baseline_search.u_best = lm.u_returned;
      d.baseline_search.values_best = base_obj.transform().to_values(lm.u_returned);
      d.baseline_search.cost_final = lm.cost_returned;
      d.baseline_search.termination += "; Levenberg-Marquardt polish";
    }
    d.baseline_search.evaluations += lm.evaluations;
  }
  // A baseline whose best point does not simulate is no baseline: every comparison would be with a penalty.
  for (std::size_t j = 0; j < fit.size(); ++j) {
    if (d.baseline_search.values_best.empty()) throw std::runtime_error("diagnose: the baseline fit did not happen: the search evaluated no point");
    const StanceSimulation sim = base_obj.simulate_trial(j, d.baseline_search.values_best);
    if (!sim.ok())
      throw std::runtime_error("diagnose: the baseline fit did not happen: its best point (" + std::to_string(d.baseline_search.failures) + " of " +
                               std::to_string(d.baseline_search.evaluations) + " evaluations failed) is a failed simulation. First failure: trial '" +
                               fit[j]->trial().name + "': " + core::to_string(sim.status) + (sim.message.empty() ? "" : ": " + sim.message));
  }
  d.baseline = make_report(base_obj, d.baseline_search);
  d.evaluations = base_obj.evaluations();
  const std::vector<double>& vbest = d.baseline_search.values_best;
  std::vector<std::string> names;
  for (const auto& s : baseline) names.push_back(s.name);
  d.baseline_specs = baseline;
  for (std::size_t i = 0; i < baseline.size(); ++i) d.baseline_specs[i].initial = vbest[i];
  auto since_start = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  say("baseline fit: cost " + fmt(d.baseline_search.cost_initial) + " -> " + fmt(d.baseline_search.cost_final) + ", ankle RMSE " +
      fmt(d.baseline.ankle_rmse_deg) + " deg, " + std::to_string(d.baseline_search.evaluations) + " evaluations, " + fmt(since_start(), 1) + " s");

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
    const StanceSimulation sim = base_obj.simulate_trial(ti, vbest);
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
  // Held-out trials share the shared parameters; each per-trial one (name@j, a fit stride's own
  // nuisance) keeps the model's value there.
  auto heldout_rmse = [&](const std::vector<ParameterSpec>& specs, const std::vector<double>& values) {
    const TrialSubset hs = shared_parameters(specs);
    return ankle_rmse_deg(Objective(heldout, ParameterTransform(hs.specs), oo).evaluate_values(hs.values(values)));
  };
  if (!heldout.empty()) d.heldout_rmse_deg = heldout_rmse(baseline, vbest);
  say("residual: RMSE " + fmt(d.residual.rmse_deg) + " deg, bias " + fmt(d.residual.bias_deg) + ", runs " +
      std::to_string(d.residual.runs) + " (expected " + fmt(d.residual.runs_expected, 1) + ", p " + fmt(d.residual.runs_p, 3) +
      "), " + (d.residual.systematic ? "systematic" : "consistent with noise"));

  // The moment-angle loop: evidence for a damper the baseline lacks (no simulation but the baseline's).
  d.loop = moment_loop(base_obj, vbest, opt.bootstrap_trials > 0 ? opt.bootstrap_trials : 400, opt.bootstrap_seed);
  if (d.loop.computed)
    say("moment-angle loop: work measured - simulated " + fmt(d.loop.difference_J, 3) + " J, null 95 % [" + fmt(d.loop.null_lo_J, 3) + ", " +
        fmt(d.loop.null_hi_J, 3) + "] J" + (d.loop.outside ? " (outside)" : " (inside)") + ", equivalent damping " +
        fmt(d.loop.equivalent_damping, 3) + " N m s/rad");

  // 3. Candidates: applicable catalogue entries not already in the model. On measured trials (the
  // residual model error, correlated in time) their profile intervals are sandwich-adjusted, as the
  // baseline's are (make_report: uncertainty auto).
  const bool correlated = opt.uncertainty == "ar1" || (opt.uncertainty == "auto" && detail::any_measured(fit));
  const bool check_strides = opt.stride_check == "on" || (opt.stride_check == "auto" && fit.size() >= 3 && detail::any_measured(fit));
  // Each fit trial's model at the baseline fit (per-trial parameters, name@j, may differ between them);
  // a candidate's parameter is shared by all.
  std::vector<ModelOptions> trial_opts;
  for (std::size_t j = 0; j < fit.size(); ++j) trial_opts.push_back(base_obj.trial_options(j, vbest));
  const ModelOptions& best_opts = trial_opts.front();
  std::vector<const Extension*> cands;
  if (opt.candidates.empty()) {
    for (const auto& e : extension_catalogue()) cands.push_back(&e);
  } else {
    for (const auto& n : opt.candidates) cands.push_back(&find_extension(n));
  }
  // The residual of the full evaluation (matches Objective: includes GRF terms when weighted).
  const Evaluation e0 = base_obj.evaluate_values(vbest);
  const std::vector<double>& r0 = e0.residuals;
  const Eigen::Map<const Eigen::VectorXd> r0v(r0.data(), static_cast<Eigen::Index>(r0.size()));
  const Eigen::MatrixXd J = unit_jacobian(base_obj, d.baseline_search.u_best, r0, opt.refit.threads);
  d.evaluations += 2L * J.cols();
  // The metatarsal joint against its measured angle (evidence: no fit uses it).
  if (opt.metatarsal_check == "off")
    d.metatarsal.note = "not run (diagnose.metatarsal_check: off)";
  else
    d.metatarsal = detail::metatarsal_check(fit, heldout, base_obj, baseline, vbest, e0, oo, correlated, baseline_search, cancel);
  d.evaluations += d.metatarsal.evaluations;
  if (d.metatarsal.computed)
    say("metatarsal joint: baseline " + fmt(d.metatarsal.baseline_rmse_deg, 3) + " deg RMS from the measured angle (peak " +
        fmt(d.metatarsal.baseline_peak_deg, 2) + " against " + fmt(d.metatarsal.measured_peak_deg, 2) + " deg)" +
        (d.metatarsal.driven_ok ? "; driven by it, ankle RMSE " + fmt(d.metatarsal.baseline_ankle_rmse_deg) + " -> " +
                                      fmt(d.metatarsal.driven_ankle_rmse_deg) + " deg, dBIC " + fmt(d.metatarsal.driven_delta_bic, 2) +
                                      (d.metatarsal.driven_heldout_rmse_deg >= 0 ? ", held out " + fmt(d.heldout_rmse_deg) + " -> " + fmt(d.metatarsal.driven_heldout_rmse_deg) + " deg" : std::string())
                                : "; the driven refit: " + d.metatarsal.driven_note) +
        ", " + std::to_string(d.metatarsal.evaluations) + " evaluations, " + fmt(d.metatarsal.wall_s, 1) + " s");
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
  const bool likelihood = oo.weighting == "likelihood";
  const std::array<double, 3> n_ch = channel_counts(e0.blocks), rss0_ch = channel_rss(r0, e0.blocks);
  const double sigma2 = std::pow(std::max(d.residual.noise_deg, 1e-6), 2);
  // Headline parameters: every free baseline parameter but the initial.* offsets, with their intervals.
  std::vector<Headline> headline;
  {
    const auto& fi = base_obj.transform().free_indices();
    for (std::size_t k = 0; k < fi.size(); ++k) {
      const ParameterReport& bp = d.baseline.parameters[static_cast<std::size_t>(fi[k])];
      if (bp.name.rfind("initial.", 0) == 0) continue;
      const double lo = bp.profiled ? bp.profile_lo : bp.ci_lo, hi = bp.profiled ? bp.profile_hi : bp.ci_hi;
      headline.push_back({static_cast<int>(k), bp.value - lo, hi - bp.value});
    }
  }
  // The headline parameters' range over the candidates the data cannot rule out (RobustRange), from
  // the baseline's own intervals up.
  for (const auto& bp : d.baseline.parameters) {
    if (bp.fixed || bp.name.rfind("initial.", 0) == 0) continue;
    RobustRange rr;
    rr.name = bp.name;
    rr.value = bp.value;
    rr.lo = rr.robust_lo = bp.profiled ? bp.profile_lo : bp.ci_lo;
    rr.hi = rr.robust_hi = bp.profiled ? bp.profile_hi : bp.ci_hi;
    d.robust.push_back(rr);
  }
  std::vector<BootstrapCandidate> boot;
  // Which candidates run (the others get a note), then their refits in parallel (each a pure function
  // of the baseline: the same numbers on any number of threads), then the results in catalogue order.
  struct Work {
    const Extension* e = nullptr;
    CandidateResult c;
    double off = 0;
    bool run = false;
    Refit rf;
    Evaluation ev;
    double score_ss = 0, score_rs = 0;
  };
  std::vector<Work> work;
  for (const Extension* e : cands) {
    Work w;
    w.e = e;
    CandidateResult& c = w.c;
    c.name = e->name;
    c.description = e->description;
    c.key = e->parameter.key;
    c.unit = e->parameter.unit;
    w.off = extension_off_value(*e, best_opts);
    const bool any_afo = std::any_of(trial_opts.begin(), trial_opts.end(), [](const ModelOptions& o) { return o.afo; });
    const bool same_off = std::all_of(trial_opts.begin(), trial_opts.end(), [&](const ModelOptions& o) { return extension_off_value(*e, o) == w.off; });
    if (e->needs_afo && !any_afo) c.note = "not applicable: no AFO in this model";
    else if (std::any_of(trial_opts.begin(), trial_opts.end(), [&](const ModelOptions& o) { return extension_enabled(o, *e); }) ||
             std::any_of(names.begin(), names.end(), [&](const std::string& nm) { return split_trial_suffix(nm) == e->parameter.parameter; }))
      c.note = "already in the model";
    else if (!same_off)
      c.note = "not run: its off value differs between the fit trials (a per-trial parameter, name@j, sets it), so one shared value "
               "cannot start at the baseline";
    else w.run = true;
    work.push_back(std::move(w));
  }
  std::vector<std::size_t> runnable;
  for (std::size_t i = 0; i < work.size(); ++i)
    if (work[i].run) runnable.push_back(i);
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = opt.refit.threads > 0 ? opt.refit.threads : hw;
  const int outer = std::max(1, std::min<int>(threads, static_cast<int>(runnable.size())));
  SearchOptions inner = opt.refit;
  inner.threads = std::max(1, threads / outer);
  SearchOptions inner_all = opt.refit;  // the stride check's: every thread, shared among its subsets
  inner_all.threads = threads;
  std::atomic<bool> time_out{false};
  // As refits finish, those still running share the freed threads (the last of ten candidates on two
  // cores ran alone on one).
  std::atomic<int> finished{0};
  const std::function<int()> share = [&finished, threads, n = static_cast<int>(runnable.size())] {
    return std::max(1, threads / std::max(1, n - finished.load()));
  };
  detail::parallel_for(runnable.size(), outer, [&](std::size_t ji) {
    struct Done { std::atomic<int>& f; ~Done() { ++f; } } done{finished};
    Work& w = work[runnable[ji]];
    const Extension* e = w.e;
    CandidateResult& c = w.c;
    if (cancel && cancel->load()) {
      c.note = "not run: interrupted";
      return;
    }
    if (baseline_search.max_time_s > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > baseline_search.max_time_s) {
      c.note = "not run: the time budget (search.max_time_s) ran out";
      time_out = true;
      return;
    }
    // Score: the residual's share along the extension's sensitivity, after projecting out what the
    // baseline parameters can already absorb.
    const double probe = e->parameter.log_scale ? w.off * e->parameter.probe : w.off + e->parameter.probe;
    std::vector<ParameterSpec> ps = baseline;
    ParameterSpec xs;
    xs.name = e->parameter.parameter;
    xs.initial = xs.lower = xs.upper = probe * e->parameter.to_model;
    xs.fixed = true;
    ps.push_back(xs);
    std::vector<double> pv = vbest;
    pv.push_back(xs.initial);
    const std::vector<double> r1 = Objective(fit, ParameterTransform(ps), oo).evaluate_values(pv).residuals;
    Eigen::VectorXd sv(static_cast<Eigen::Index>(r0.size()));
    for (Eigen::Index i = 0; i < sv.size(); ++i) sv(i) = r1[static_cast<std::size_t>(i)] - r0[static_cast<std::size_t>(i)];
    if (Q.cols() > 0) sv -= Q * (Q.transpose() * sv);
    w.score_ss = sv.squaredNorm();
    w.score_rs = r0v.dot(sv);
    // Warm-started refit along the extension's profile. Where the residual is correlated, the level above
    // which a profile point is not polished further takes the AR(1) variance inflation along this probe's
    // effect (the interval's own is taken along the best point's, known only after the profile).
    double far_inflation = 0.0;
    if (correlated && sv.allFinite() && sv.squaredNorm() > 0) far_inflation = ar1_variance_inflation(e0, Eigen::MatrixXd(sv), 0);
    w.rf = refit_candidate(fit, baseline, vbest, *e, w.off, oo, inner, opt.profile_points, d.baseline.n_free + 1, r0.size(), correlated ? &e0 : nullptr, cancel,
                           share, far_inflation);
    if (!w.rf.values_best.empty()) w.ev = w.rf.objective->evaluate_values(w.rf.values_best);
    if (!heldout.empty() && !w.rf.values_best.empty())
      c.heldout_rmse_deg = heldout_rmse(w.rf.objective->transform().specs(), w.rf.values_best);
  });
  out_of_time = time_out.load();
  for (Work& w : work) {
    const Extension* e = w.e;
    CandidateResult c = std::move(w.c);
    if (!w.run || !c.note.empty()) {
      d.candidates.push_back(c);
      continue;
    }
    ++d.evaluations;  // the score's probe
    const double ss = w.score_ss, rs = w.score_rs;
    c.score = ss > 0 && rss0 > 0 ? rs * rs / (ss * rss0) : 0.0;
    c.score_chi2 = ss > 0 ? rs * rs / (ss * sigma2) : 0.0;
    Refit& rf = w.rf;
    c.evaluations = rf.evaluations;
    d.evaluations += rf.evaluations;
    c.wall_s = rf.wall_s;
    for (double gv : rf.grid) c.profile_values.push_back(gv / e->parameter.to_model);
    c.profile_rmse_deg = rf.profile;
    c.profile_stopped = rf.point_gave_up;
    if (rf.values_best.empty()) {
      c.note = "not run: interrupted";
      d.candidates.push_back(c);
      continue;
    }
    {
      const long before = d.metatarsal.evaluations;
      detail::metatarsal_candidate(d.metatarsal, c.name, *rf.objective, rf.values_best);
      d.evaluations += d.metatarsal.evaluations - before;
    }
    // Every refit parameter at the profile's best point (the extension's interval is the profile's;
    // no Jacobian is spent on the others, whose values alone the shifts and the chain read).
    {
      const ParameterTransform& tf = rf.objective->transform();
      const std::vector<double> u_best = tf.to_unit(rf.values_best);
      int k = 0;
      for (std::size_t i = 0; i < tf.specs().size(); ++i) {
        const ParameterSpec& sp = tf.specs()[i];
        c.parameters.push_back(parameter_row(sp, rf.values_best[i], sp.fixed ? 0.0 : u_best[static_cast<std::size_t>(k++)]));
      }
    }
    ++d.evaluations;
    const Evaluation& ev = w.ev;
    // The likelihood-ratio statistic 2 Delta ln L, the noise variance profiled out: one for all
    // residuals with weighting "fixed", one per channel with "likelihood" (what the bootstrap computes
    // on its null trials: lr_statistic). Nested: the refit can always fall back on the baseline.
    const double lr = lr_statistic(rss0_ch, channel_rss(ev.residuals, ev.blocks), n_ch, likelihood);
    const bool gained = lr > 0.0;
    c.rss = gained ? sumsq(ev.residuals) : rss0;
    // RMSE of the ankle angle (deg), the channel the residual analysis is about; the baseline's where
    // the refit gained nothing.
    const double ankle_sigma = oo.ankle.sigma;
    c.rmse_deg = gained ? ankle_rmse_deg(ev) : ankle_sigma * std::sqrt(rss0_ch[0] / std::max(1.0, n_ch[0]));
    c.refit_ok = !ev.failed;
    c.residual_deg.assign(ev.residuals.begin(), ev.residuals.begin() + std::min<std::ptrdiff_t>(ev.residuals.size(), d.n_residuals));
    for (double& x : c.residual_deg) x *= ankle_sigma;  // sigma units -> deg
    c.lrt = std::max(0.0, lr);
    // The fixed rule's statistic, adjusted as the interval is (c.lrt over the interval line's
    // inflation, the sandwich-adjusted likelihood ratio): an interval that holds the off value is
    // never called significant. 1 on white-noise trials. The bootstrap rule compares the raw c.lrt with
    // null trials that carry the residual's own AR(1) noise.
    c.interval_inflation = rf.rise_inflation;
    const double lr_rule = c.lrt / c.interval_inflation;
    c.delta_bic = -lr_rule + std::log(n);
    c.delta_aic = -lr_rule + 2.0;
    c.lrt_p = chi2_1_sf(lr_rule);
    const double tm = e->parameter.to_model;
    c.value = rf.value / tm;
    c.ci_lo = std::min(rf.ci_lo, rf.ci_hi) / tm;
    c.ci_hi = std::max(rf.ci_lo, rf.ci_hi) / tm;
    if (tm < 0) std::swap(c.ci_lo, c.ci_hi);
    {
      // rf.ci_lo <= rf.ci_hi in model units; a negative scale to user units swaps the ends.
      const bool lo_open = tm < 0 ? rf.hi_at_bound : rf.lo_at_bound, hi_open = tm < 0 ? rf.lo_at_bound : rf.hi_at_bound;
      c.ci_open = lo_open && hi_open ? "both" : lo_open ? "lower" : hi_open ? "upper" : "no";
    }
    c.stderr_ = (c.ci_hi - c.ci_lo) / (2 * 1.96);
    c.at_bound = c.parameters.back().at_bound;
    c.residual = residual_stats(c.residual_deg, d.residual.noise_estimated ? 0.0 : d.residual.noise_deg);
    // Sensitivity of the answer: each headline parameter with the extension included at its fitted
    // value and at its interval's ends, against the baseline's value and interval.
    for (const auto& bp : d.baseline.parameters) {
      if (bp.fixed || bp.name.rfind("initial.", 0) == 0) continue;
      const auto it = std::find_if(c.parameters.begin(), c.parameters.end(), [&](const ParameterReport& q) { return q.name == bp.name; });
      if (it == c.parameters.end()) continue;
      const std::size_t idx = static_cast<std::size_t>(it - c.parameters.begin());
      ParameterShift sh;
      sh.name = bp.name;
      sh.baseline = bp.value;
      sh.with_candidate = it->value;
      const double lo = bp.profiled ? bp.profile_lo : bp.ci_lo, hi = bp.profiled ? bp.profile_hi : bp.ci_hi;
      auto ratio_of = [&](double v) {
        const double hw = v >= sh.baseline ? hi - bp.value : bp.value - lo;
        return hw > 0 && std::isfinite(hw) ? std::abs(v - sh.baseline) / hw : 0.0;
      };
      sh.half_width = sh.with_candidate >= sh.baseline ? hi - bp.value : bp.value - lo;
      sh.ratio = ratio_of(sh.with_candidate);
      sh.at_ci_lo = profile_value_at(rf, std::min(rf.ci_lo, rf.ci_hi), idx);
      sh.at_ci_hi = profile_value_at(rf, std::max(rf.ci_lo, rf.ci_hi), idx);
      sh.ratio_ends = std::max(ratio_of(sh.at_ci_lo), ratio_of(sh.at_ci_hi));
      if (sh.ratio > c.max_shift_ratio) {
        c.max_shift_ratio = sh.ratio;
        c.max_shift_parameter = sh.name;
      }
      c.shifts.push_back(sh);
    }
    widen_robust_ranges(d, rf, c, *e, n, d.baseline.n_free + 1);
    say("candidate " + c.name + ": " + c.key + " = " + fmt(c.value) + " " + c.unit + ", RMSE " + fmt(c.rmse_deg) +
        " deg, LR " + fmt(c.lrt, 2) + ", dBIC " + fmt(c.delta_bic, 2) + ", score " + fmt(c.score, 3) +
        (c.heldout_rmse_deg >= 0 ? ", held out " + fmt(c.heldout_rmse_deg) + " deg" : std::string()) + ", " +
        std::to_string(c.evaluations) + " evaluations, " + fmt(c.wall_s, 1) + " s");
    if (c.refit_ok) {
      BootstrapCandidate bc;
      bc.name = c.name;
      bc.parameter = e->parameter.parameter;
      bc.grid = rf.grid;
      bc.profile_cost = rf.profile;
      bc.point_values = rf.point_values;
      bc.lower = rf.lower;
      bc.upper = rf.upper;
      bc.log_scale = rf.log_scale;
      boot.push_back(std::move(bc));
    }
    d.candidates.push_back(c);
  }
  std::stable_sort(d.candidates.begin(), d.candidates.end(),
                   [](const CandidateResult& a, const CandidateResult& b) { return a.score > b.score; });

  // 4. The threshold, calibrated for this trial by null trials simulated from the baseline fit.
  if (opt.bootstrap_trials > 0 && !boot.empty() && !(cancel && cancel->load())) {
    d.calibration = calibrate_by_bootstrap(fit, baseline, d.baseline_search.u_best, e0, J, oo, boot, headline, opt, cancel);
    d.evaluations += d.calibration.evaluations;
    say("bootstrap: " + std::to_string(d.calibration.trials) + " null trials, largest statistic over the catalogue: 95 % " +
        fmt(d.calibration.threshold_named_only, 2) + "; threshold " + fmt(d.calibration.threshold, 2) + " (named), " +
        fmt(d.calibration.flag_threshold, 2) + " (flagged when it moves a headline parameter past its interval), " +
        fmt(d.calibration.wall_s, 1) + " s");
  }
  for (auto& c : d.candidates) {
    if (!c.note.empty() || d.calibration.trials <= 0) continue;
    c.bootstrap_p = bootstrap_p_value(d.calibration, c.lrt);
  }

  // 5. Verdict; where the strides are checked, the candidate it takes is refitted with each stride left
  // out, and the verdict decided again (a candidate the strides do not agree on is not named).
  decide_verdict(d, opt, !heldout.empty());
  if (check_strides) {
    // The candidate the verdict takes, named or flagged; each is checked once.
    auto taken = [&] {
      const std::string& name = d.verdict.cause == "inconclusive" ? d.verdict.flagged : d.verdict.cause;
      return std::find_if(d.candidates.begin(), d.candidates.end(), [&](const CandidateResult& x) { return x.name == name; });
    };
    std::vector<std::string> tried;
    // Each check stops at the first strides that already reject (StrideCheck::strides): a rejected
    // candidate is not named whatever the rest say. The one the final verdict takes is completed below.
    std::map<std::string, detail::StrideWork> stride_work;
    auto check = [&](std::vector<CandidateResult>::iterator c, bool stop_when_rejected) {
      const auto w = std::find_if(work.begin(), work.end(), [&](const Work& x) { return x.e->name == c->name; });
      const long before = c->strides.evaluations;
      StrideCheck s = detail::stride_check(fit, baseline, vbest, *w->e, w->off, w->rf, oo, inner_all, opt.profile_points,
                                           d.baseline.n_free + 1, correlated, cancel, stride_work[c->name], stop_when_rejected);
      if (!s.done && c->strides.done) return;  // a completion interrupted (a signal): the early result stands
      d.evaluations += s.evaluations - before;
      c->strides = std::move(s);
      if (c->strides.done)
        say("strides: " + c->name + ": " + stride_text(*c) + (c->strides.rejects() ? ", holding its off value: not named" : "") + "; " +
            std::to_string(c->strides.evaluations) + " evaluations, " + fmt(c->strides.wall_s, 1) + " s");
      decide_verdict(d, opt, !heldout.empty());
    };
    for (auto c = taken(); c != d.candidates.end() && std::find(tried.begin(), tried.end(), c->name) == tried.end(); c = taken()) {
      if (cancel && cancel->load()) break;
      if (baseline_search.max_time_s > 0.0 && since_start() > baseline_search.max_time_s) {
        out_of_time = true;
        break;
      }
      tried.push_back(c->name);
      check(c, opt.stride_check_early_stop);
    }
    // The verdict's interval takes in the jackknife's of the candidate it takes where the strides
    // disagree: that one's check runs in full.
    const auto c = taken();
    if (c != d.candidates.end() && c->strides.stopped_early() && !(cancel && cancel->load())) {
      if (baseline_search.max_time_s > 0.0 && since_start() > baseline_search.max_time_s) out_of_time = true;
      else check(c, false);
    }
  }
  detail::metatarsal_verdict(d, opt.min_delta_bic, opt.alternative_delta_bic);
  if ((cancel && cancel->load()) || out_of_time) {
    // Candidates not run are not evidence against them: no verdict, whatever the finished ones say.
    Verdict& v = d.verdict;
    v = Verdict{};
    v.cause = "interrupted";
    v.rmse_before_deg = v.rmse_after_deg = d.residual.rmse_deg;
    v.heldout_before_deg = v.heldout_after_deg = d.heldout_rmse_deg;
    d.metatarsal.contradicts_verdict = d.metatarsal.unexplained = false;  // no verdict for them to qualify
    v.statement = std::string("interrupted: ") + (out_of_time ? "the time budget (search.max_time_s) ran out" : "the diagnosis was stopped (a signal)") +
                  " before every candidate was refitted; no verdict";
  }
  d.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  say("verdict: " + d.verdict.statement);
  return d;
}

}  // namespace gaitid::identify
