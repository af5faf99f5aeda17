#include "gaitid/identify/report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "report_format.hpp"

namespace gaitid::identify {

using detail::fmt;

std::string full_report(const FitReport& r) {
  std::ostringstream o;
  char b[512];
  o << "\ngaitid fitted-parameter report\n\n";
  if (r.interrupted)
    o << "INTERRUPTED: the search was stopped (a signal) before it finished; the best point so far, without profile intervals\n\n";
  for (const auto& t : r.trials) {
    o << "Trial " << t.name << (t.synthetic ? "  [SYNTHETIC]" : "") << (t.orthosis ? "  [orthosis]" : "  [barefoot]")
      << "\n  stance window " << fmt(t.stance_start) << " - " << fmt(t.stance_end) << " s\n";
    if (!t.provenance.empty()) o << "  provenance: " << t.provenance << "\n";
  }
  o << "\n                                     Given | Used\n";
  for (const auto& [k, v] : r.settings) {
    std::snprintf(b, sizeof b, "%-28s %18s | %s\n", k.c_str(), v.c_str(), v.c_str());
    o << b;
  }
  const bool multi = r.channels.size() > 1;
  if (multi) {
    o << "\nChannels (weighting: " << r.weighting << (r.weighting == "likelihood" ? ", each sigma the channel's RMSE at the fit: maximum likelihood with unknown variances" : "")
      << "):\n";
    for (const auto& c : r.channels) {
      std::snprintf(b, sizeof b, "  %-8s sigma %10s %-3s  RMSE %10s %-3s  lag-1 autocorrelation %6s  (%d samples)\n", c.name.c_str(), fmt(c.sigma).c_str(),
                    c.unit.c_str(), fmt(c.rmse).c_str(), c.unit.c_str(), fmt(c.lag1).c_str(), c.samples);
      o << b;
    }
  }
  o << (r.weighting == "likelihood" ? "\nCost (the channels' RMSEs in sigma units, geometric mean weighted by their samples: the likelihood criterion):\n"
        : multi ? "\nCost (root mean square of the residuals, each in units of its channel's sigma):\n"
        : r.cost_in_deg() ? "\nCost (RMSE of the stance ankle angle, deg):\n"
                          : "\nCost (RMSE of the stance ankle angle in units of its sigma, " + fmt(r.channels.front().sigma) + " deg):\n");
  std::snprintf(b, sizeof b, "  Initial %12s\n  Final   %12s\n  Change  %12s\n", fmt(r.cost_initial).c_str(),
                fmt(r.cost_final).c_str(), fmt(r.cost_final - r.cost_initial).c_str());
  o << b;
  if (!r.cost_in_deg() && r.ankle_rmse_initial_deg >= 0)
    o << "  ankle angle RMSE " << fmt(r.ankle_rmse_initial_deg) << " -> " << fmt(r.ankle_rmse_deg) << " deg\n";
  o << "\nParameters (residuals n = " << r.n_residuals << ", free p = " << r.n_free << ", s^2 = " << fmt(r.s2)
    << (multi ? " in sigma units" : " deg^2") << "; intervals: " << r.uncertainty_method << "):\n";
  std::snprintf(b, sizeof b, "  %-24s %11s %11s %11s %11s %11s %23s %6s %11s\n", "name", "initial", "fit", "lower", "upper",
                "std.err", "95% interval", "bound", "source");
  o << b;
  for (const auto& p : r.parameters) {
    const std::string ci = p.fixed ? "(fixed)" : "[" + fmt(p.ci_lo) + ", " + fmt(p.ci_hi) + "]";
    const std::string se = p.fixed ? "-" : (p.identifiable ? fmt(p.stderr_) : "inf");
    std::snprintf(b, sizeof b, "  %-24s %11s %11s %11s %11s %11s %23s %6s %11s\n", p.name.c_str(), fmt(p.initial).c_str(),
                  fmt(p.value).c_str(), fmt(p.lower).c_str(), fmt(p.upper).c_str(), se.c_str(), ci.c_str(),
                  p.at_bound.c_str(), p.source_value >= 0 ? fmt(p.source_value).c_str() : "-");
    o << b;
  }
  if (!r.uncertainty_note.empty()) o << "Intervals: " << r.uncertainty_note << "\n";
  bool any_profile = false;
  for (const auto& p : r.parameters) any_profile = any_profile || p.profiled;
  if (any_profile) {
    o << "\nProfile-likelihood 95 % intervals (each other parameter re-fitted; residual sum of squares within chi2(1, 0.95) s^2 of the fit's; "
      << r.profile_evaluations << " simulations):\n";
    for (const auto& p : r.parameters) {
      if (!p.profiled) continue;
      std::snprintf(b, sizeof b, "  %-24s %11s %23s  %s\n", p.name.c_str(), fmt(p.value).c_str(),
                    ("[" + fmt(p.profile_lo) + ", " + fmt(p.profile_hi) + "]").c_str(), p.profile_note.c_str());
      o << b;
    }
  }
  for (const auto& p : r.parameters)
    if (!p.profiled && p.profile_note.rfind("not profiled", 0) == 0) o << "  " << p.name << ": " << p.profile_note << "\n";
  if (!r.minima.empty()) {
    o << "\nOther minima within chi2(1, 0.95) of the best (other starts; the data do not choose between them):\n";
    for (const auto& m : r.minima) {
      o << "  cost " << fmt(m.cost) << " (residual sum of squares +" << fmt(m.delta_rss) << " s^2):";
      for (std::size_t i = 0; i < m.values.size() && i < r.parameters.size(); ++i)
        if (!r.parameters[i].fixed) o << " " << r.parameters[i].name << " " << fmt(m.values[i]);
      o << "\n";
    }
  }
  o << "\nStrongly correlated pairs (|r| > 0.9): " << (r.correlated_pairs.empty() ? "none" : "") << "\n";
  for (const auto& c : r.correlated_pairs) o << "  " << c << "\n";
  o << "Not identifiable from these data (null direction of the scaled Jacobian, or a 95 % interval wider than the bounds): "
    << (r.unidentifiable.empty() ? "none" : "") << "\n";
  for (const auto& u : r.unidentifiable) o << "  " << u << "\n";
  o << "Singular values:";
  for (double s : r.singular_values) o << " " << fmt(s);
  o << "\n";
  if (!r.jacobian_steps.empty()) {
    o << "Jacobian: differences over about one standard error, unit-box steps:";
    for (double s : r.jacobian_steps) o << " " << fmt(s);
    o << "\n";
    std::string jumped;
    std::size_t k = 0;
    for (const auto& pr : r.parameters) {
      if (pr.fixed) continue;
      if (k < r.jacobian_jumps.size() && r.jacobian_jumps[k] != 0)
        jumped += std::string(jumped.empty() ? "" : ", ") + pr.name + (r.jacobian_jumps[k] > 0 ? " (above)" : " (below)");
      ++k;
    }
    if (!jumped.empty())
      o << "  the cost jumps within one step of the fit (a contact event appears or vanishes); one-sided differences from the smooth side for: "
        << jumped << "\n";
  }
  for (const auto& t : r.trials) {
    o << "\nFit quality, " << t.name << ": RMSE " << fmt(t.rmse_deg) << " deg"
      << (t.simulation_ok ? "" : "  (simulation failed: " + t.simulation_message + ")") << "\n";
    for (const auto& ph : t.phases) {
      std::snprintf(b, sizeof b, "  %-18s %4.0f-%3.0f %%  RMSE %8s deg  bias %8s deg  (%d samples)\n", ph.name.c_str(),
                    100 * ph.from, 100 * ph.to, fmt(ph.rmse_deg).c_str(), fmt(ph.bias_deg).c_str(), ph.samples);
      o << b;
    }
    if (t.toe_off_simulated >= 0)
      o << "  toe off: measured " << fmt(t.toe_off_measured) << " s, simulated " << fmt(t.toe_off_simulated)
        << " s, error " << fmt(t.toe_off_simulated - t.toe_off_measured) << " s\n";
    else
      o << "  toe off: measured " << fmt(t.toe_off_measured) << " s, simulated foot still loaded at the window's end\n";
    o << "  ankle work of the muscles (alpha*M): +" << fmt(t.muscle_work_pos) << " J / " << fmt(t.muscle_work_neg)
      << " J;  with alpha = 1 (no orthosis relief): +" << fmt(t.muscle_work_unscaled_pos) << " J / "
      << fmt(t.muscle_work_unscaled_neg) << " J\n";
    o << "  AFO spring: stored " << fmt(t.afo_stored) << " J, returned " << fmt(t.afo_returned) << " J\n";
    if (t.vertical.measured) {
      const auto& v = t.vertical;
      auto pk = [&](const GrfPeak& a) { return fmt(a.value_N) + " N at " + fmt(a.time_pct) + " %"; };
      o << "  vertical GRF: RMSE " << fmt(v.rmse_N) << " N (" << fmt(100 * v.rmse_bw) << " % body weight), r " << fmt(v.r)
        << ", impulse ratio " << fmt(v.impulse_ratio) << ", bias " << fmt(v.bias_N) << " N\n";
      o << "    first peak  measured " << pk(v.peak1_measured) << ", simulated " << pk(v.peak1_simulated) << "\n";
      o << "    valley      measured " << pk(v.valley_measured) << ", simulated " << pk(v.valley_simulated) << "\n";
      o << "    second peak measured " << pk(v.peak2_measured) << ", simulated " << pk(v.peak2_simulated) << "\n";
    } else {
      o << "  vertical GRF: not measured in this trial\n";
    }
    if (t.fore_aft.measured)
      o << "  fore-aft GRF: RMSE " << fmt(t.fore_aft.rmse_N) << " N (" << fmt(100 * t.fore_aft.rmse_bw) << " % body weight), r "
        << fmt(t.fore_aft.r) << ", bias " << fmt(t.fore_aft.bias_N) << " N\n";
    o << "  penetration:";
    for (const auto& sp : t.spheres) o << " " << sp.name << " " << fmt(1e3 * sp.max_depth) << " mm / r " << fmt(1e3 * sp.radius) << " mm;";
    o << " largest " << fmt(t.max_penetration_ratio) << " of its radius\n";
  }
  if (!r.warnings.empty()) {
    o << "\nWarnings:\n";
    for (const auto& w : r.warnings) o << "  " << w << "\n";
  }
  o << "\nEvaluations " << r.evaluations << " (failed simulations " << r.failures << "), wall time " << fmt(r.wall_s)
    << " s\n";
  o << "Termination: " << r.termination << "\n";
  return o.str();
}

}  // namespace gaitid::identify
