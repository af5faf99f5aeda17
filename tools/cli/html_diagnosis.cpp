// DIR/diagnosis.html: the diagnosis' page (html_report.hpp): the verdict and its gain, the residual
// evidence, each candidate's profile against the lines the verdict compares it with, and the baseline fit.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "html_parts.hpp"
#include "html_report.hpp"

namespace gaitid::cli {

using plot::escape;
namespace color = plot::color;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// chi2(1) quantile with upper tail p: the likelihood-ratio statistic the test needs (bisection on
/// the survival function erfc(sqrt(x/2)), the one diagnose uses).
double chi2_1_quantile(double p) {
  double lo = 0, hi = 100;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erfc(std::sqrt(0.5 * mid)) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

const identify::CandidateResult* named(const identify::Diagnosis& d) {
  const std::string& n = d.verdict.flagged.empty() ? d.verdict.cause : d.verdict.flagged;
  for (const auto& c : d.candidates)
    if (c.name == n && c.note.empty()) return &c;
  return nullptr;
}

std::string verdict_section(const identify::Diagnosis& d) {
  const identify::Verdict& v = d.verdict;
  const std::string cls = v.cause == "none" ? "v-none" : v.cause == "inconclusive" ? "v-inconclusive" : "v-cause";
  std::ostringstream o;
  o << "<section id=\"verdict\">\n<h2>Verdict</h2>\n<div class=\"verdict " << cls << "\">\n<h3>"
    << (v.cause == "none" ? std::string("No catalogue extension earns its parameter")
                          : v.cause == "inconclusive" ? "Inconclusive: " + escape(v.flagged) + " moves the answer"
                                                      : "Cause: " + escape(v.cause))
    << "</h3>\n<p>" << escape(v.statement) << "</p>\n<div class=\"kv\">";
  auto kv = [&](const std::string& k, const std::string& val) { o << "<div><b>" << k << "</b><span>" << val << "</span></div>"; };
  const double gain = v.rmse_before_deg > 0 ? 100.0 * (v.rmse_before_deg - v.rmse_after_deg) / v.rmse_before_deg : kNaN;
  kv("ankle RMSE, before &rarr; after", html::num(v.rmse_before_deg, 3) + " &rarr; " + html::num(v.rmse_after_deg, 3) + " deg");
  kv("gain", v.cause == "none" ? std::string("&ndash;") : html::num(gain, 3) + " % lower RMSE");
  if (v.cause != "none") {
    kv("&Delta;BIC / LRT p", html::num(v.delta_bic, 3) + " / " + html::num(v.lrt_p, 3));
    kv(escape(v.key) + " (" + escape(v.unit) + ")", html::num(v.value, 4) + " [" + html::num(v.ci_lo, 4) + ", " + html::num(v.ci_hi, 4) + "]" +
                                                          (v.ci_open != "no" ? " " + html::badge("interval cut at the catalogue's outer limit (" + v.ci_open + ")", "warn") : ""));
  }
  if (v.heldout_before_deg >= 0) kv("held-out RMSE, before &rarr; after", html::num(v.heldout_before_deg, 3) + " &rarr; " + html::num(v.heldout_after_deg, 3) + " deg");
  kv("systematic residual left", v.systematic_left ? "yes" : "no");
  o << "</div>\n</div>\n";
  if (!d.robust.empty()) {
    // What a user reads off the fit: each headline parameter's interval under the baseline model, and
    // its range over every candidate model the data cannot rule out.
    o << "<table>\n<tr><th>headline parameter</th><th>baseline value</th><th>95 % interval (baseline model)</th>"
         "<th>range not ruled out (every candidate)</th><th>as wide</th><th>ends set by</th></tr>\n";
    for (const auto& r : d.robust)
      o << "<tr>" << html::td(escape(r.name)) << html::td(r.value, 4)
        << html::td("[" + html::num(r.lo, 4) + ", " + html::num(r.hi, 4) + "]")
        << html::td("[" + html::num(r.robust_lo, 4) + ", " + html::num(r.robust_hi, 4) + "]") << html::td(html::num(r.widening(), 3) + "&times;")
        << html::td(escape(r.lo_by.empty() ? std::string("baseline") : r.lo_by) + " / " + escape(r.hi_by.empty() ? std::string("baseline") : r.hi_by))
        << "</tr>\n";
    o << "</table>\n<p class=\"note\">The baseline's interval holds if the baseline model is right. The range takes in every fit of a catalogue "
         "extension that the data cannot reject (below the extension's own 95 % profile line): where it is much wider, an effect the data "
         "cannot tell from none would move the answer that far.</p>\n";
  }
  o << "</section>\n";
  return o.str();
}

std::string residual_section(const identify::Diagnosis& d, const html::TimeAxis& ta) {
  const identify::ResidualStats& r = d.residual;
  std::ostringstream o;
  o << "<section id=\"residual\">\n<h2>Residual evidence</h2>\n";
  o << "<table>\n<tr><th>RMSE (deg)</th><th>bias (deg)</th><th>lag-1 autocorrelation</th><th>Durbin&ndash;Watson</th><th>sign runs (expected)</th>"
       "<th>runs test p</th><th>noise level (deg)</th><th>judgement</th></tr>\n<tr>"
    << html::td(r.rmse_deg, 3) << html::td(r.bias_deg, 3) << html::td(r.lag1_autocorrelation, 3) << html::td(r.durbin_watson, 3)
    << "<td class=\"num\">" << r.runs << " (" << html::num(r.runs_expected, 3) << ")</td>" << html::td(r.runs_p, 3)
    << html::td(html::num(r.noise_deg, 3) + (r.noise_estimated ? " (estimated)" : " (given)"))
    << html::td(r.systematic ? html::badge("systematic", "warn") : std::string("consistent with noise")) << "</tr>\n</table>\n";
  // Per fit trial: the residual before and with the named candidate, stance sub-phases shaded.
  const identify::CandidateResult* k = named(d);
  o << "<div class=\"grid\">\n";
  for (std::size_t i = 0; i < d.baseline.trials.size(); ++i) {
    const identify::TrialFit& t = d.baseline.trials[i];
    plot::Chart c;
    c.title = "Residual over stance, trial " + std::to_string(i);
    c.x = ta.axis();
    c.width = 600;
    plot::Panel p;
    p.y = {"residual, simulated \xe2\x88\x92 measured", "deg", {0.0}};
    p.height = 200;
    plot::Line base{"baseline", color::kSimulated, {}, {}}, with{k ? "with " + k->name : "", color::kCandidate, {}, {}};
    for (std::size_t s = 0; s < d.t.size() && s < d.residual_deg.size(); ++s) {
      if (s >= d.trial_of_sample.size() || d.trial_of_sample[s] != static_cast<int>(i)) continue;
      const double x = ta.at(t, d.t[s]);
      base.x.push_back(x);
      base.y.push_back(d.residual_deg[s]);
      if (k && s < k->residual_deg.size()) {
        with.x.push_back(x);
        with.y.push_back(k->residual_deg[s]);
      }
    }
    p.lines.push_back(base);
    if (k) p.lines.push_back(with);
    p.hlines.push_back({0.0, "", "#444", "", false});
    if (r.noise_deg > 0) {
      p.hlines.push_back({r.noise_deg, "\xc2\xb1 noise level", color::kReference, "1 3"});
      p.hlines.push_back({-r.noise_deg, "", color::kReference, "1 3", false});
    }
    c.panels = {p};
    c.spans = ta.phases(t);
    std::string cap = "Per stance sub-phase:";
    if (i < d.phases.size())
      for (const auto& ph : d.phases[i]) cap += " " + escape(ph.name) + " RMSE " + html::num(ph.rmse_deg, 3) + ", bias " + html::num(ph.bias_deg, 2) + ";";
    o << html::figure(plot::render(c), cap + " deg.");
  }
  // Correlation with the physical regressors.
  if (!d.regressors.empty()) {
    plot::BarChart b;
    b.title = "Correlation of the residual with physical regressors";
    b.x = {"Pearson r with the residual", "1", {-1.0, 1.0}};
    b.width = 600;
    b.series = {{"", color::kSimulated, {}}};
    for (std::size_t j = 0; j < d.regressors.size() && j < 12; ++j) {
      b.categories.push_back(d.regressors[j].name);
      b.series[0].values.push_back(d.regressors[j].r);
    }
    o << html::figure(plot::render(b), "The strongest first (at most twelve); slopes in diagnosis.txt.");
  }
  o << "</div>\n</section>\n";
  return o.str();
}

/// The metatarsal check (identify::MetatarsalCheck): evidence from an angle the fit does not use.
std::string metatarsal_section(const identify::Diagnosis& d) {
  const identify::MetatarsalCheck& m = d.metatarsal;
  std::ostringstream o;
  o << "<section id=\"metatarsal\">\n<h2>Metatarsal joint against its measured angle</h2>\n";
  if (!m.computed) {
    o << "<p class=\"note\">" << escape(m.note) << "</p>\n</section>\n";
    return o.str();
  }
  o << "<p class=\"note\">The stance metatarsal joint as simulated against the trial's measured angle (markers), which no fit uses; "
       "and the baseline refitted with the joint driven by that angle (a model the catalogue's one-parameter entries are not: compared "
       "by BIC). Measured largest angle "
    << html::num(m.measured_peak_deg, 3) << " deg.</p>\n";
  o << "<table>\n<tr><th>model</th><th>joint RMSE from the measured angle (deg)</th><th>largest angle (deg)</th></tr>\n";
  o << "<tr>" << html::td(std::string("baseline")) << html::td(m.baseline_rmse_deg, 3) << html::td(m.baseline_peak_deg, 3) << "</tr>\n";
  for (const auto& k : m.candidates)
    if (k.rmse_deg >= 0) o << "<tr>" << html::td(escape(k.name)) << html::td(k.rmse_deg, 3) << html::td(k.peak_deg, 3) << "</tr>\n";
  o << "</table>\n";
  if (m.driven_ok)
    o << "<p>Driven by the measured angle: ankle RMSE " << html::num(m.baseline_ankle_rmse_deg, 4) << " &rarr; " << html::num(m.driven_ankle_rmse_deg, 4)
      << " deg" << (m.driven_heldout_rmse_deg >= 0 ? " (held out " + html::num(d.heldout_rmse_deg, 4) + " &rarr; " + html::num(m.driven_heldout_rmse_deg, 4) + " deg)" : std::string())
      << ", &Delta;BIC " << html::num(m.driven_delta_bic, 3) << (m.driven_inflation != 1.0 ? " (sandwich-adjusted, inflation " + html::num(m.driven_inflation, 3) + ")" : "")
      << (m.contradicts_verdict ? " " + html::badge("explains more than the verdict's entry", "warn") : "")
      << (m.unexplained ? " " + html::badge("the toes move otherwise than modelled", "warn") : "") << ".</p>\n";
  else
    o << "<p class=\"note\">The driven refit: " << escape(m.driven_note) << "</p>\n";
  o << "</section>\n";
  return o.str();
}

std::string candidates_section(const identify::Diagnosis& d, const identify::DiagnoseOptions& opt) {
  std::ostringstream o;
  // Measured trials: the candidates' intervals and statistics adjusted for the residual's autocorrelation.
  const bool adjusted =
      std::any_of(d.candidates.begin(), d.candidates.end(), [](const identify::CandidateResult& c) { return c.interval_inflation > 1.0; });
  o << "<section id=\"candidates\">\n<h2>Candidates</h2>\n<p class=\"note\">Ranked by the residual's share along each extension's sensitivity. A candidate "
       "earns its parameter when &Delta;BIC &lt; &minus;"
    << html::num(opt.min_delta_bic, 3) << " and the likelihood-ratio p &lt; " << html::num(opt.lrt_alpha, 3)
    << (d.heldout_rmse_deg >= 0 ? " and it does no worse on the held-out trials" : "") << "."
    << (adjusted
            ? " Measured trials: each interval and its &Delta;BIC, &Delta;AIC and LRT p are sandwich-adjusted for the residual's "
              "autocorrelation (the likelihood ratio divided by the AR(1) long-run variance factor along the candidate's effect; "
              "&times;: the interval's half-width over the white-noise one)."
            : "")
    << (std::any_of(d.candidates.begin(), d.candidates.end(), [](const identify::CandidateResult& c) { return c.strides.done; })
            ? " Across strides: each candidate a verdict could take, refitted with each stride left out, and the jackknife 95 % interval of "
              "its value from their spread; where they spread more than the candidate's interval allows and that interval holds the off "
              "value, the candidate is not named."
            : "")
    << "</p>\n";
  o << "<table>\n<tr><th>candidate</th><th>score</th><th>fitted</th><th>95 % interval</th><th>RMSE (deg)</th><th>&Delta;BIC</th><th>&Delta;AIC</th><th>LRT p</th>"
    << (d.heldout_rmse_deg >= 0 ? "<th>held-out RMSE (deg)</th>" : "") << "<th>largest shift of a headline parameter</th></tr>\n";
  for (const auto& c : d.candidates) {
    const bool chosen = c.name == d.verdict.cause || c.name == d.verdict.flagged;
    o << "<tr>" << html::td("<a href=\"#cand-" + escape(c.name) + "\">" + escape(c.name) + "</a>" + (chosen ? " " + html::badge("verdict", "orthosis") : ""));
    if (!c.note.empty()) {
      o << "<td colspan=\"" << (d.heldout_rmse_deg >= 0 ? 9 : 8) << "\">" << escape(c.note) << "</td></tr>\n";
      continue;
    }
    o << html::td(c.score, 3) << html::td(html::num(c.value, 4) + " " + escape(c.unit) + (c.at_bound != "no" ? " " + html::badge("at " + c.at_bound + " bound", "warn") : ""))
      << "<td class=\"num\">[" << html::num(c.ci_lo, 4) << ", " << html::num(c.ci_hi, 4) << "]"
      << (c.ci_open != "no" ? " " + html::badge(c.ci_open == "both" ? "both ends at the bounds" : c.ci_open + " end at the bound", "warn") : "")
      << (c.interval_inflation > 1.0 ? " <span class=\"note\">(&times;" + html::num(std::sqrt(c.interval_inflation), 3) + " for autocorrelation)</span>" : "")
      << (c.strides.done ? std::string("<br>across strides ") + (c.strides.stopped_early() ? "at least " : "") + "[" + html::num(c.strides.lo, 4) + ", " + html::num(c.strides.hi, 4) + "]" +
                               (c.strides.disagree ? " " + html::badge(c.strides.rejects() ? "strides disagree: not named" : "strides disagree", "warn")
                                                   : " <span class=\"note\">(strides alike)</span>")
                         : std::string())
      << "</td>"
      << html::td(c.rmse_deg, 4) << html::td(c.delta_bic, 3)
      << html::td(c.delta_aic, 3) << html::td(c.lrt_p, 3);
    if (d.heldout_rmse_deg >= 0) o << html::td(c.heldout_rmse_deg, 4);
    o << html::td(c.max_shift_parameter.empty() ? std::string("&ndash;") : escape(c.max_shift_parameter) + " " + html::num(c.max_shift_ratio, 3) + "&times; its interval")
      << "</tr>\n";
  }
  o << "</table>\n";
  // Each candidate's profile: the RMSE with the baseline parameters refitted at each value of its
  // parameter, against the lines the verdict compares with (RSS = n RMSE^2, so each line is the
  // baseline's RMSE times exp(-statistic / 2n)).
  const double n = static_cast<double>(d.n_residuals);
  const double r0 = d.baseline.cost_final;
  const double q = chi2_1_quantile(opt.lrt_alpha);
  // The lines for a candidate whose statistic the fixed rule reads over f (its interval inflation; 1 on
  // white-noise trials).
  auto bic_line_at = [&](double f) { return n > 0 ? r0 * std::exp(-f * (opt.min_delta_bic + std::log(n)) / (2 * n)) : kNaN; };
  auto lrt_line_at = [&](double f) { return n > 0 ? r0 * std::exp(-f * q / (2 * n)) : kNaN; };
  o << "<div class=\"grid\">\n";
  for (const auto& c : d.candidates) {
    const double bic_line = bic_line_at(c.interval_inflation), lrt_line = lrt_line_at(c.interval_inflation);
    o << "<div id=\"cand-" << escape(c.name) << "\">";
    if (c.profile_values.empty()) {
      o << "<h3>" << escape(c.name) << "</h3><p class=\"note\">" << escape(c.note.empty() ? "no profile" : c.note) << "</p></div>\n";
      continue;
    }
    plot::Chart ch;
    ch.title = "Profile of " + c.name;
    ch.x = {c.key, c.unit == "" ? "1" : c.unit, {}};
    ch.width = 600;
    plot::Panel p;
    p.y = {"RMSE, baseline refitted", d.baseline.channels.size() > 1 ? "\xcf\x83 units" : "deg", {}};
    p.height = 200;
    // Sorted by value: the refinement appends points out of order.
    std::vector<std::size_t> idx(std::min(c.profile_values.size(), c.profile_rmse_deg.size()));
    for (std::size_t j = 0; j < idx.size(); ++j) idx[j] = j;
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return c.profile_values[a] < c.profile_values[b]; });
    plot::Line l{"profile", color::kCandidate, {}, {}};
    for (std::size_t j : idx) {
      l.x.push_back(c.profile_values[j]);
      l.y.push_back(c.profile_rmse_deg[j]);
    }
    l.points = true;
    p.lines.push_back(l);
    // Points whose polish stopped far above the line (identify: LmSettings::give_up_above): their RMSE is an
    // upper bound of the profile there, drawn over the profile's own marker.
    plot::Line stopped{"polish stopped far above the line (the profile at most this)", color::kReference, {}, {}};
    stopped.line = false;
    for (std::size_t j : idx)
      if (j < c.profile_stopped.size() && c.profile_stopped[j]) {
        stopped.x.push_back(c.profile_values[j]);
        stopped.y.push_back(c.profile_rmse_deg[j]);
      }
    if (!stopped.x.empty()) p.lines.push_back(stopped);
    p.hlines.push_back({r0, "baseline", color::kSimulated, "5 3"});
    p.hlines.push_back({bic_line, "\xce\x94" "BIC = \xe2\x88\x92" + html::num(opt.min_delta_bic, 3), color::kReference, "5 3"});
    p.hlines.push_back({lrt_line, "LRT p = " + html::num(opt.lrt_alpha, 3), color::kReference, "1 3"});
    // Under it the same profile near the lines, where the verdict is read: from below the lowest line
    // (or the profile's minimum) to 1.5 line-gaps above the baseline; points above that are not drawn.
    plot::Panel z;
    z.y = {"near the lines", p.y.unit, {}};
    z.height = 120;
    const double gap = std::max(r0 - std::min(bic_line, lrt_line), 1e-6 * std::max(1.0, r0));
    const double top = r0 + 1.5 * gap;
    plot::Line zl = l;
    zl.legend = false;
    bool any = false;
    for (double& y : zl.y) {
      if (y > top) y = kNaN;
      else any = true;
    }
    z.y.include = {std::min(bic_line, lrt_line) - 0.5 * gap, top};
    z.lines.push_back(zl);
    for (const auto& h : p.hlines) {
      plot::HLine hz = h;
      hz.legend = false;
      z.hlines.push_back(hz);
    }
    ch.panels = {p};
    if (any) ch.panels.push_back(z);
    if (c.note.empty() && std::isfinite(c.ci_lo) && std::isfinite(c.ci_hi)) {
      plot::Span s;
      s.x0 = c.ci_lo;
      s.x1 = c.ci_hi;
      s.fill = "#ece4f5";
      s.label = "95 % interval";
      s.legend = true;
      ch.spans.push_back(s);
      ch.vlines.push_back({c.value, "fitted", color::kCandidate, "2 2"});
    }
    std::string cap = escape(c.description) + (c.note.empty() ? " &Delta;BIC " + html::num(c.delta_bic, 3) + ", LRT p " + html::num(c.lrt_p, 3) + "." : "");
    if (!c.shifts.empty()) {
      cap += " Headline parameters with it:";
      for (const auto& sh : c.shifts)
        cap += " " + escape(sh.name) + " " + html::num(sh.baseline, 4) + " &rarr; " + html::num(sh.with_candidate, 4) + " (" + html::num(sh.ratio, 2) + "&times;);";
    }
    o << html::figure(plot::render(ch), cap) << "</div>\n";
  }
  o << "</div>\n<p class=\"note\">The lower panel of each profile is the upper one near the lines (points above its top left out). Below the grey lines the candidate earns its parameter by that test (&Delta;BIC line: RMSE " << html::num(bic_line_at(1.0), 4)
    << ", likelihood-ratio line: " << html::num(lrt_line_at(1.0), 4) << ", from the baseline's " << html::num(r0, 4) << " over "
    << d.n_residuals << " residuals"
    << (adjusted
            ? "; on measured trials each candidate's lines lie lower by its autocorrelation factor, the likelihood ratio it must reach that "
              "many times larger"
            : "")
    << ").</p>\n";
  o << "</section>\n";
  return o.str();
}
}  // namespace

std::string diagnosis_html(const identify::Diagnosis& d, const identify::FitReport* heldout, const identify::DiagnoseOptions& options,
                           const HtmlOptions& o) {
  check_time_axis(o.time_axis);
  const html::TimeAxis ta(o.time_axis);
  const identify::FitReport& b = d.baseline;
  std::vector<html::TrialView> views;
  for (std::size_t i = 0; i < b.trials.size(); ++i) views.push_back({&b.trials[i], static_cast<int>(i), false});
  if (heldout)
    for (std::size_t i = 0; i < heldout->trials.size(); ++i) views.push_back({&heldout->trials[i], static_cast<int>(i), true});
  const bool synthetic = std::any_of(views.begin(), views.end(), [](const html::TrialView& v) { return v.fit->synthetic; });
  std::string name = b.trials.empty() ? std::string("no trial") : b.trials.front().name;
  if (views.size() > 1) name += " and " + std::to_string(views.size() - 1) + " more";

  std::ostringstream p;
  p << html::head("gaitid diagnosis: " + name);
  p << "<header>\n<h1>Diagnosis: " << escape(name) << "</h1>\n<p>";
  if (synthetic) p << html::badge("SYNTHETIC", "synthetic") << " ";
  p << "verdict <b>" << escape(d.verdict.cause) << "</b>, " << d.candidates.size() << " candidates, " << d.evaluations << " evaluations, "
    << html::num(d.wall_s, 3) << " s</p>\n";
  if (!o.config_path.empty()) p << "<p>Config: <code>" << escape(o.config_path) << "</code></p>\n";
  if (synthetic)
    p << "<p class=\"note\"><b>SYNTHETIC</b> trials were made by gaitid (simulated, with noise added), not measured on a person: their provenance says how.</p>\n";
  p << "</header>\n<nav><a href=\"#verdict\">Verdict</a><a href=\"#residual\">Residual</a><a href=\"#candidates\">Candidates</a><a href=\"#trials\">Trials</a>"
       "<a href=\"#parameters\">Baseline parameters</a><a href=\"#correlations\">Correlations</a>";
  for (const auto& v : views) p << "<a href=\"#" << v.id() << "\">" << (v.held_out ? "Held out " : "Trial ") << v.index << "</a>";
  p << "</nav>\n";
  p << verdict_section(d) << residual_section(d, ta) << metatarsal_section(d) << candidates_section(d, options);
  p << "<section id=\"trials\">\n<h2>Trials and provenance</h2>\n" << html::trials_table(views) << "</section>\n";
  p << html::parameters_section(b, "parameters", "Baseline parameters against their bounds");
  p << html::correlation_section(b, "correlations");
  for (const auto& v : views) p << html::trial_section(v, ta);
  p << html::foot("Written by gaitid diagnose; the numbers are diagnosis.yaml's. Colours: measured black, baseline red, the candidate purple, held out blue. "
                  "Time axis: " + std::string(ta.percent ? "percent of stance" : "seconds since heel strike") + ".");
  return p.str();
}

}  // namespace gaitid::cli
