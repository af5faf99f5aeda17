// diagnosis_text: the diagnosis' numbers (Diagnosis) as text; computes nothing.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "diagnose_detail.hpp"

namespace gaitid::identify {

using detail::fmt;

std::string diagnosis_text(const Diagnosis& d) {
  std::ostringstream o;
  o << "gaitid diagnosis\n================\n\n";
  o << "Baseline fit: ankle RMSE " << (d.baseline.ankle_rmse_initial_deg >= 0 ? fmt(d.baseline.ankle_rmse_initial_deg) : std::string("?")) << " -> "
    << fmt(d.baseline.ankle_rmse_deg) << " deg";
  if (d.baseline.channels.size() > 1) o << ", cost " << fmt(d.baseline.cost_initial) << " -> " << fmt(d.baseline.cost_final) << " (sigma units)";
  o << ", " << d.n_baseline_parameters << " free parameters, " << d.n_residuals << " residuals\n";
  if (d.baseline.channels.size() > 1) {
    // Several channels: the cost is their likelihood's geometric mean (sigma units); each channel's own RMSE.
    o << "  channels (" << d.baseline.weighting << " weighting):";
    for (const auto& ch : d.baseline.channels) o << " " << ch.name << " RMSE " << fmt(ch.rmse) << " " << ch.unit << " (sigma " << fmt(ch.sigma) << ")";
    o << "; candidates' likelihood ratio " << (d.baseline.weighting == "likelihood" ? "per channel (variances unknown)" : "over all residuals")
      << ", their RMSE the ankle's\n";
  }
  for (const auto& p : d.baseline.parameters)
    o << "  " << p.name << " = " << fmt(p.value) << (p.fixed ? " (fixed)" : "")
      << (!p.fixed && p.at_bound != "no" ? " (at its " + p.at_bound + " bound [" + fmt(p.lower) + ", " + fmt(p.upper) + "]: the data ask for more)" : "")
      << "\n";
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
  if (d.loop.computed) {
    const MomentLoop& L = d.loop;
    o << "\nMoment-angle loop (work of the baseline's ankle moment, integral of M dtheta over stance; evidence for a damper it lacks)\n";
    o << "  along the measured angle " << fmt(L.work_measured_J, 4) << " J, along the simulated " << fmt(L.work_simulated_J, 4)
      << " J: difference " << fmt(L.difference_J, 4) << " J, null 95 % [" << fmt(L.null_lo_J, 4) << ", " << fmt(L.null_hi_J, 4) << "] J ("
      << L.draws << " draws of AR(1) noise " << fmt(L.noise_sigma_deg) << " deg, lag-1 " << fmt(L.noise_lag1, 3) << "; p " << fmt(L.p_two_sided, 3)
      << "): " << (L.outside ? "OUTSIDE" : "inside") << "\n";
    o << "  a damper dissipating the difference along the simulated angle: c = " << fmt(L.equivalent_damping, 3) << " N m s/rad (integral of "
      << "theta_dot^2 dt " << fmt(L.rate_squared_integral, 4) << " rad^2/s)\n";
    o << "  angle loop, integral of (simulated - measured) d(measured): " << fmt(L.angle_loop_rad2 / (detail::kDeg * detail::kDeg), 4)
      << " deg^2, null 95 % [" << fmt(L.angle_loop_null_lo / (detail::kDeg * detail::kDeg), 4) << ", "
      << fmt(L.angle_loop_null_hi / (detail::kDeg * detail::kDeg), 4) << "] (+: the measured angle lags, as behind a damper)\n";
  }
  {
    const MetatarsalCheck& M = d.metatarsal;
    o << "\nMetatarsal joint against its measured angle (markers; evidence, not in the fit)\n";
    if (!M.computed) {
      o << "  " << M.note << "\n";
    } else {
      o << "  measured: largest angle " << fmt(M.measured_peak_deg, 2) << " deg; baseline: " << fmt(M.baseline_rmse_deg, 3)
        << " deg RMS from it, largest " << fmt(M.baseline_peak_deg, 2) << " deg\n";
      for (const auto& k : M.candidates)
        if (k.rmse_deg >= 0)
          o << "  " << k.name << " at its fit: " << fmt(k.rmse_deg, 3) << " deg RMS, largest " << fmt(k.peak_deg, 2) << " deg\n";
      if (M.driven_ok) {
        o << "  the joint driven by the measured angle, the baseline refitted: ankle RMSE " << fmt(M.baseline_ankle_rmse_deg) << " -> "
          << fmt(M.driven_ankle_rmse_deg) << " deg";
        static const char* const ch[] = {"ankle", "GRF_y", "GRF_x"};
        static const char* const unit[] = {"deg", "N", "N"};
        for (std::size_t i = 1; i < M.driven_channel_rmse.size() && i < 3; ++i)
          if (std::isfinite(M.driven_channel_rmse[i]))
            o << ", " << ch[i] << " " << fmt(M.baseline_channel_rmse[i], 1) << " -> " << fmt(M.driven_channel_rmse[i], 1) << " " << unit[i];
        o << "; 2 dlnL " << fmt(M.driven_lrt, 2) << (M.driven_inflation != 1.0 ? " (AR(1) inflation " + fmt(M.driven_inflation, 2) + ")" : "")
          << ", dBIC " << fmt(M.driven_delta_bic, 2);
        if (M.driven_heldout_rmse_deg >= 0)
          o << ", held out " << fmt(d.heldout_rmse_deg) << " -> " << fmt(M.driven_heldout_rmse_deg) << " deg";
        if (!M.driven_fixed.empty()) {
          o << " (fixed:";
          for (const auto& f : M.driven_fixed) o << " " << f;
          o << ")";
        }
        o << "\n";
      } else {
        o << "  the refit with the joint driven by the measured angle: " << M.driven_note << "\n";
      }
      if (M.contradicts_verdict)
        o << "  the driven refit's BIC lies below the verdict's candidate's by more than " << "the alternatives' margin: the measured joint's motion explains more\n";
      if (M.unexplained) o << "  no candidate earns its parameter, and the driven refit lowers BIC by more than the fixed rule's threshold\n";
    }
  }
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
  {
    double lo = 1e300, hi = 0;  // the candidates' factors F
    for (const auto& c : d.candidates)
      if (c.note.empty() && c.interval_inflation > 1.0) {
        lo = std::min(lo, c.interval_inflation);
        hi = std::max(hi, c.interval_inflation);
      }
    if (hi > 0)
      o << "  (measured trials: each candidate's interval and its dBIC, dAIC and LRT p are sandwich-adjusted for the residual's\n"
           "   autocorrelation: the likelihood ratio divided by the AR(1) long-run variance factor along each one's effect, "
        << fmt(lo, 3) << "-" << fmt(hi, 3) << ";\n   interval half-widths about " << fmt(std::sqrt(lo), 2) << "-" << fmt(std::sqrt(hi), 2)
        << " times the white-noise ones)\n";
  }
  bool any_strides = false;
  for (const auto& c : d.candidates) any_strides = any_strides || c.strides.done;
  if (any_strides) {
    o << "\nAcross strides: each candidate a verdict could take, refitted with each stride left out (the spread between strides,\n"
         "which no residual model within a stride sees; jackknife 95 % interval, Student's t; Q = (n - 1) SE_jackknife^2 / SE_profile^2,\n"
         "chi2(n - 1) where the strides are alike)\n";
    for (const auto& c : d.candidates) {
      if (!c.strides.done) continue;
      const StrideCheck& s = c.strides;
      o << "  " << c.name << ", " << c.key << " with fit trial j left out (j = 0.." << s.value.size() - 1
        << (s.stopped_early() ? ", the first " + std::to_string(s.value.size()) + " of " + std::to_string(s.strides) +
                                    ": already rejected there, the others could only widen the spread"
                              : "")
        << "):";
      for (std::size_t j = 0; j < s.value.size(); ++j)
        o << (j ? "," : "") << " " << fmt(s.value[j], 3) << " [" << fmt(s.ci_lo[j], 3) << ", " << fmt(s.ci_hi[j], 3) << "] (dBIC "
          << fmt(s.delta_bic[j], 1) << ")";
      const char* at_least = s.stopped_early() ? "at least " : "";
      o << " " << c.unit << "; jackknife " << at_least << "[" << fmt(s.lo, 3) << ", " << fmt(s.hi, 3) << "] "
        << (s.holds_off ? "holds" : "excludes") << " the off value " << fmt(s.off, 3) << "; heterogeneity Q " << at_least << fmt(s.q, 3)
        << (s.disagree ? " > " : " <= ") << fmt(s.q_threshold, 3) << (s.disagree ? " (the strides disagree)" : " (alike: the profile interval stands)")
        << (s.rejects() ? ": not named" : "") << "; " << s.evaluations << " evaluations\n";
    }
  }
  bool any_shift = false;
  for (const auto& c : d.candidates) any_shift = any_shift || !c.shifts.empty();
  if (any_shift) {
    o << "\nSensitivity of the answer: headline parameters with each candidate at its fitted value (x: times the baseline's 95 % interval)\n";
    for (const auto& c : d.candidates) {
      if (c.shifts.empty()) continue;
      o << "  " << c.name << ":";
      for (const auto& sh : c.shifts)
        o << " " << sh.name << " " << fmt(sh.baseline, 4) << " -> " << fmt(sh.with_candidate, 4) << " (" << fmt(sh.ratio, 2)
          << "x; " << fmt(sh.at_ci_lo, 4) << " .. " << fmt(sh.at_ci_hi, 4) << " over the candidate's interval, " << fmt(sh.ratio_ends, 2) << "x)";
      o << "\n";
    }
  }
  if (!d.robust.empty()) {
    o << "\nHeadline parameters over the models the data cannot rule out (the baseline's 95 % interval assumes the baseline model;\n"
      << "the range takes in every candidate's fits below its own profile-interval line)\n";
    for (const auto& r : d.robust)
      o << "  " << r.name << " = " << fmt(r.value, 4) << " [" << fmt(r.lo, 4) << ", " << fmt(r.hi, 4) << "] baseline; [" << fmt(r.robust_lo, 4) << ", "
        << fmt(r.robust_hi, 4) << "] not ruled out (" << fmt(r.widening(), 2) << "x as wide; lower end "
        << (r.lo_by.empty() ? std::string("baseline") : r.lo_by) << ", upper end " << (r.hi_by.empty() ? std::string("baseline") : r.hi_by) << ")\n";
  }
  const Calibration& cal = d.calibration;
  if (cal.trials > 0) {
    o << "\nThreshold calibrated by simulation: " << cal.trials << " null trials from the baseline fit (seed " << cal.seed
      << "), noise";
    for (std::size_t i = 0; i < cal.channels.size(); ++i)
      o << " " << cal.channels[i] << " " << fmt(cal.noise_sigma[i]) << " (lag-1 " << fmt(cal.noise_lag1[i], 3) << ")";
    o << "\n  largest likelihood-ratio statistic over " << cal.candidates.size() << " candidates: 50/90/95/99 % quantiles";
    for (double q : cal.quantiles) o << " " << fmt(q, 2);
    o << "\n  threshold " << fmt(cal.threshold, 2) << " (named), " << fmt(cal.flag_threshold, 2)
      << " (flagged when it moves a headline parameter past its interval); stated false-alarm rate " << fmt(100 * cal.false_alarm, 1)
      << " % over the catalogue, " << fmt(100 * cal.null_alarm_rate, 1) << " % on the null trials; " << cal.evaluations
      << " simulations, " << fmt(cal.wall_s, 2) << " s\n";
    o << "  bootstrap p (family-wise):";
    for (const auto& c : d.candidates)
      if (c.bootstrap_p >= 0) o << " " << c.name << " " << fmt(c.bootstrap_p, 3);
    o << "\n";
  }
  o << "\nVerdict: " << d.verdict.cause << (d.verdict.flagged.empty() ? "" : " (" + d.verdict.flagged + ")") << "\n  "
    << d.verdict.statement << "\n";
  const std::string named = d.verdict.flagged.empty() ? d.verdict.cause : d.verdict.flagged;
  if (d.verdict.cause != "none" && d.verdict.cause != "interrupted" && !d.verdict.key.empty()) {
    const Extension& e = find_extension(named);
    const ParameterInfo* p = find_parameter(e.parameter.parameter);
    o << "  in a config's model section: " << e.parameter.parameter << ": " << fmt(d.verdict.value * e.parameter.to_model, 6) << " ("
      << (p ? p->unit : std::string()) << ")\n";
  }
  if (d.verdict.heldout_before_deg >= 0)
    o << "  held-out RMSE " << fmt(d.verdict.heldout_before_deg) << " -> " << fmt(d.verdict.heldout_after_deg) << " deg\n";
  o << "\nEvaluations " << d.evaluations << ", wall time " << fmt(d.wall_s, 2) << " s\n";
  return o.str();
}

}  // namespace gaitid::identify
