#include "html_parts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "gaitid/identify/parameter_registry.hpp"
#include "gaitid/identify/parameters.hpp"

namespace gaitid::cli {

void check_time_axis(const std::string& s) {
  if (s != "s" && s != "percent") throw std::invalid_argument("--time-axis: expected s or percent, found '" + s + "'");
}

namespace html {

using plot::escape;
namespace color = plot::color;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const char* const kCss = R"(
:root { --measured: #000; --simulated: #d62728; --heldout: #1f77b4; }
* { box-sizing: border-box; }
body { margin: 0; background: #f3f3f1; color: #1d1d1d; font: 14px/1.45 -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; }
main { max-width: 1180px; margin: 0 auto; padding: 18px 28px 40px; background: #fff; }
header h1 { font-size: 23px; margin: 4px 0 2px; }
header p { margin: 2px 0; color: #555; }
nav { font-size: 13px; margin: 10px 0 4px; padding: 6px 0; border-top: 1px solid #ddd; border-bottom: 1px solid #ddd; }
nav a { margin-right: 14px; color: #1f4e85; text-decoration: none; white-space: nowrap; }
h2 { font-size: 18px; margin: 30px 0 8px; padding-bottom: 3px; border-bottom: 2px solid #e2e2e2; }
h3 { font-size: 15px; margin: 18px 0 6px; }
p.note, figcaption, .small { font-size: 12px; color: #555; }
table { border-collapse: collapse; font-size: 12.5px; margin: 6px 0 10px; }
th, td { padding: 3px 8px; border-bottom: 1px solid #ececec; text-align: left; vertical-align: middle; }
th { background: #f6f6f6; font-weight: 600; border-bottom: 1px solid #d8d8d8; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.fixed, tr.fixed td { color: #888; }
td.prov { font-size: 11.5px; color: #555; overflow-wrap: anywhere; padding-top: 0; }
tr.provrow td { border-bottom: 1px solid #ddd; }
tr.heldout td:first-child { border-left: 3px solid var(--heldout); }
.badge { display: inline-block; padding: 0 6px; margin: 0 2px; border-radius: 3px; font-size: 11px; font-weight: 700; letter-spacing: .03em; vertical-align: 1px; }
.b-synthetic { background: #fff1c2; color: #6b4e00; border: 1px solid #d9b84a; }
.b-measured { background: #e8f3e8; color: #22602a; border: 1px solid #8fc096; }
.b-orthosis { background: #e6f4e6; color: #1f6b1f; border: 1px solid #2ca02c; }
.b-barefoot { background: #f1f1f1; color: #444; border: 1px solid #bbb; }
.b-heldout { background: #e4eef9; color: #1f5f99; border: 1px solid #1f77b4; }
.b-warn { background: #fde8e8; color: #9b1c1c; border: 1px solid #e09a9a; }
.warnings { background: #fff6f5; border-left: 4px solid #d62728; padding: 6px 12px; margin: 8px 0; font-size: 13px; }
.warnings ul { margin: 4px 0; padding-left: 18px; }
.kv { display: grid; grid-template-columns: repeat(auto-fill, minmax(210px, 1fr)); gap: 4px 18px; margin: 8px 0; }
.kv div { font-size: 13px; } .kv b { display: block; font-size: 11px; color: #666; font-weight: 600; text-transform: uppercase; letter-spacing: .03em; }
.kv span { font-size: 16px; font-variant-numeric: tabular-nums; }
.grid { display: grid; grid-template-columns: repeat(auto-fit, minmax(470px, 1fr)); gap: 14px 22px; align-items: start; }
figure { margin: 6px 0; break-inside: avoid; page-break-inside: avoid; }
figure svg { width: 100%; height: auto; max-width: 640px; display: block; }
svg.strip { width: 230px; height: auto; display: block; }
figure.corr svg { width: auto; max-width: 100%; }
td.unit { white-space: nowrap; }
.legend-inline span { margin-right: 14px; font-size: 12px; white-space: nowrap; }
.sw { display: inline-block; width: 14px; height: 9px; margin-right: 4px; vertical-align: 0; border: 1px solid #999; }
.verdict { border: 2px solid #444; border-radius: 4px; padding: 10px 14px; margin: 10px 0; background: #fbfbfb; }
.verdict.v-cause { border-color: #2ca02c; background: #f4fbf4; }
.verdict.v-inconclusive { border-color: #e08a00; background: #fff8ec; }
.verdict.v-none { border-color: #888; }
.verdict h3 { margin: 0 0 4px; font-size: 17px; }
.trial { break-before: auto; }
footer { margin-top: 36px; font-size: 12px; color: #666; border-top: 1px solid #ddd; padding-top: 8px; }
@page { size: A4; margin: 12mm; }
@media print {
  body { background: #fff; font-size: 11px; }
  main { max-width: none; padding: 0; }
  nav { display: none; }
  h2 { break-after: avoid; page-break-after: avoid; }
  .grid { grid-template-columns: 1fr 1fr; gap: 6px 12px; }
  table { font-size: 9px; break-inside: auto; }
  th, td { padding: 2px 4px; }
  td.prov { font-size: 8.5px; }
  svg.strip { width: 140px; }
  td.num { white-space: normal; }
  .small, p.note, figcaption { font-size: 8.5px; }
  tr { break-inside: avoid; }
  .trial { break-before: page; }
  a { color: inherit; text-decoration: none; }
}
)";

std::string swatch(const std::string& c, const std::string& label) {
  return "<span><i class=\"sw\" style=\"background:" + c + "\"></i>" + escape(label) + "</span>";
}
}  // namespace

std::string TrialView::title() const {
  return (held_out ? "Held-out trial " : "Trial ") + std::to_string(index) + ": " + fit->name;
}

plot::Axis TimeAxis::axis() const {
  plot::Axis a = percent ? plot::Axis{"stance from heel strike to toe off", "%", {0.0, 100.0}} : plot::Axis{"time since heel strike", "s", {0.0}};
  a.tight = true;
  return a;
}
double TimeAxis::at(const identify::TrialFit& t, double time) const {
  const double T = t.stance_end - t.stance_start;
  return percent ? (T > 0 ? 100.0 * (time - t.stance_start) / T : kNaN) : time - t.stance_start;
}
std::vector<double> TimeAxis::of(const identify::TrialFit& t) const {
  std::vector<double> o;
  o.reserve(t.t.size());
  for (double v : t.t) o.push_back(at(t, v));
  return o;
}
std::vector<plot::Span> TimeAxis::phases(const identify::TrialFit& t) const {
  std::vector<plot::Span> s;
  const double T = t.stance_end - t.stance_start;
  for (std::size_t i = 0; i < t.phases.size(); ++i) {
    const auto& ph = t.phases[i];
    std::string tag = ph.name == "loading response" ? "LR" : ph.name == "mid-stance" ? "MSt" : ph.name == "terminal stance" ? "TSt" : ph.name == "pre-swing" ? "PSw" : ph.name;
    plot::Span sp;
    sp.x0 = percent ? 100.0 * ph.from : ph.from * T;
    sp.x1 = percent ? 100.0 * ph.to : ph.to * T;
    sp.fill = i % 2 ? "#f7f7f7" : "#ececec";
    sp.tag = tag;
    s.push_back(sp);
  }
  return s;
}

std::string head(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
         "<title>" + escape(title) + "</title>\n<style>" + kCss + "</style>\n</head>\n<body>\n<main>\n";
}
std::string foot(const std::string& note) {
  return "<footer>" + note + "</footer>\n</main>\n</body>\n</html>\n";
}
std::string badge(const std::string& text, const std::string& cls) { return "<span class=\"badge b-" + cls + "\">" + escape(text) + "</span>"; }
std::string num(double v, int digits) { return plot::number(v, digits); }
std::string td(double v, int digits) { return "<td class=\"num\">" + num(v, digits) + "</td>"; }
std::string td(const std::string& text, const std::string& cls) {
  return cls.empty() ? "<td>" + text + "</td>" : "<td class=\"" + cls + "\">" + text + "</td>";
}
std::string figure(const std::string& svg, const std::string& caption) {
  return "<figure>\n" + svg + "<figcaption>" + caption + "</figcaption>\n</figure>\n";
}
std::string unit_of(const std::string& parameter) {
  const identify::ParameterInfo* p = identify::find_parameter(identify::split_trial_suffix(parameter));
  return p ? p->unit : "";
}

std::string trials_table(const std::vector<TrialView>& trials) {
  std::ostringstream o;
  o << "<table>\n<tr><th>#</th><th>trial</th><th>data</th><th>stance window (s)</th><th>samples</th><th>ankle RMSE (deg)</th>"
       "<th>vertical GRF RMSE (% BW)</th><th>fore-aft GRF RMSE (% BW)</th><th>vertical impulse ratio</th><th>toe off, simulated &minus; measured (s)</th>"
       "</tr>\n";
  for (const auto& v : trials) {
    const auto& t = *v.fit;
    o << "<tr" << (v.held_out ? " class=\"heldout\"" : "") << ">" << td(std::to_string(v.index)) << td("<a href=\"#" + v.id() + "\">" + escape(t.name) + "</a>");
    o << td(badge(t.synthetic ? "SYNTHETIC" : "measured", t.synthetic ? "synthetic" : "measured") + badge(t.orthosis ? "orthosis" : "barefoot", t.orthosis ? "orthosis" : "barefoot") +
            (v.held_out ? badge("held out", "heldout") : std::string()) + (t.simulation_ok ? std::string() : badge("simulation failed", "warn")));
    o << "<td class=\"num\">" << num(t.stance_start) << " &ndash; " << num(t.stance_end) << "</td>" << td(static_cast<double>(t.t.size()), 6) << td(t.rmse_deg, 3)
      << td(t.vertical.measured ? 100.0 * t.vertical.rmse_bw : kNaN, 3) << td(t.fore_aft.measured ? 100.0 * t.fore_aft.rmse_bw : kNaN, 3)
      << td(t.vertical.measured ? t.vertical.impulse_ratio : kNaN, 3) << td(t.toe_off_simulated >= 0 ? t.toe_off_simulated - t.toe_off_measured : kNaN, 3)
      << "</tr>\n";
    // Provenance on a row of its own: file paths are long and would widen the table past the page.
    o << "<tr class=\"provrow" << (v.held_out ? " heldout" : "") << "\"><td></td><td colspan=\"9\" class=\"prov\">" << escape(t.provenance)
      << (t.simulation_ok ? "" : "<br><b>" + escape(t.simulation_message) + "</b>") << "</td></tr>\n";
  }
  o << "</table>\n";
  return o.str();
}

std::string summary_section(const identify::FitReport& r, const std::string& title) {
  std::ostringstream o;
  o << "<section id=\"summary\">\n<h2>" << escape(title) << "</h2>\n<div class=\"kv\">";
  auto kv = [&](const std::string& k, const std::string& v) { o << "<div><b>" << k << "</b><span>" << v << "</span></div>"; };
  kv("ankle angle RMSE", (r.ankle_rmse_initial_deg >= 0 ? num(r.ankle_rmse_initial_deg, 3) + " &rarr; " : std::string()) + num(r.ankle_rmse_deg, 3) + " deg");
  kv(r.cost_in_deg() ? "cost (deg), initial &rarr; final" : "cost (sigma units), initial &rarr; final", num(r.cost_initial, 4) + " &rarr; " + num(r.cost_final, 4));
  kv("free parameters / residuals", std::to_string(r.n_free) + " / " + std::to_string(r.n_residuals));
  kv("evaluations (failed)", std::to_string(r.evaluations) + " (" + std::to_string(r.failures) + ")");
  kv("wall time", num(r.wall_s, 3) + " s");
  kv("intervals", escape(r.uncertainty_method));
  o << "</div>\n<p class=\"small\">Termination: " << escape(r.termination) << (r.interrupted ? " <b>(interrupted: the best point so far)</b>" : "")
    << ". Intervals: " << escape(r.uncertainty_note) << ".</p>\n";
  if (!r.channels.empty()) {
    o << "<table>\n<tr><th>channel</th><th>unit</th><th>sigma</th><th>RMSE</th><th>lag-1 autocorrelation</th><th>samples</th></tr>\n";
    for (const auto& c : r.channels)
      o << "<tr>" << td(escape(c.name)) << td(escape(c.unit)) << td(c.sigma) << td(c.rmse) << td(c.lag1, 3) << td(static_cast<double>(c.samples), 6) << "</tr>\n";
    o << "</table>\n<p class=\"note\">Weighting: " << escape(r.weighting) << (r.weighting == "likelihood" ? " (each channel's sigma is its RMSE at the fit)" : "") << ".</p>\n";
  }
  if (!r.warnings.empty()) {
    o << "<div class=\"warnings\"><b>Warnings</b><ul>";
    for (const auto& w : r.warnings) o << "<li>" << escape(w) << "</li>";
    o << "</ul></div>\n";
  }
  o << "</section>\n";
  return o.str();
}

std::string parameters_section(const identify::FitReport& r, const std::string& id, const std::string& title) {
  std::ostringstream o;
  o << "<section id=\"" << id << "\">\n<h2>" << escape(title) << "</h2>\n";
  o << "<p class=\"legend-inline\">" << "<span><svg width=\"12\" height=\"10\"><circle cx=\"6\" cy=\"5\" r=\"3.5\" fill=\"" << color::kSimulated
    << "\"/></svg> fitted value</span>" << swatch("rgba(214,39,40,0.35)", "95 % interval (method: " + r.uncertainty_method + ")")
    << "<span><svg width=\"16\" height=\"10\"><path d=\"M2 3 v4 M2 5 H14 M14 3 v4\" stroke=\"#7a0f10\" stroke-width=\"1.5\" fill=\"none\"/></svg> profile-likelihood 95 % interval</span>"
    << "<span><svg width=\"12\" height=\"12\"><path d=\"M6 1 l5 5 l-5 5 l-5 -5 Z\" fill=\"white\" stroke=\"black\" stroke-width=\"1.2\"/></svg> the source's hand-tuned value</span>"
    << "<span><svg width=\"8\" height=\"12\"><line x1=\"4\" y1=\"0\" x2=\"4\" y2=\"12\" stroke=\"#888\" stroke-width=\"1.2\"/></svg> initial value</span>"
    << "<span>strip: lower to upper bound</span></p>\n";
  o << "<table>\n<tr><th>parameter</th><th>unit</th><th>fitted</th><th>std. error</th><th>95 % interval</th><th>profile 95 %</th><th>lower</th><th>upper</th>"
       "<th>hand-tuned</th><th>against the bounds</th></tr>\n";
  for (const auto& p : r.parameters) {
    o << "<tr" << (p.fixed ? " class=\"fixed\"" : "") << ">" << td("<b>" + escape(p.name) + "</b>" + (p.fixed ? " (fixed)" : "") +
                                                                  (p.at_bound != "no" ? " " + badge("at " + p.at_bound + " bound", "warn") : "") +
                                                                  (!p.fixed && !p.identifiable ? " " + badge("not identifiable", "warn") : ""))
      << td(escape(unit_of(p.name)), "unit") << td(p.value);
    if (p.fixed) {
      o << td("&ndash;") << td("&ndash;") << td("&ndash;");
    } else {
      o << td(p.identifiable ? p.stderr_ : std::numeric_limits<double>::infinity(), 3) << "<td class=\"num\">[" << num(p.ci_lo) << ", " << num(p.ci_hi) << "]</td>"
        << (p.profiled ? "<td class=\"num\">[" + num(p.profile_lo) + ", " + num(p.profile_hi) + "]" + (p.profile_note.empty() ? "" : "<br><span class=\"small\">" + escape(p.profile_note) + "</span>") + "</td>"
                       : td("&ndash;"));
    }
    o << td(p.lower) << td(p.upper) << (p.source_value >= 0 ? td(p.source_value) : td("&ndash;"));
    if (p.fixed || !(p.upper > p.lower)) {
      o << td("") << "</tr>\n";
      continue;
    }
    plot::IntervalRow s;
    s.lower = p.lower;
    s.upper = p.upper;
    s.value = p.value;
    s.initial = p.initial;
    s.ci_lo = p.ci_lo;
    s.ci_hi = p.ci_hi;
    s.identifiable = p.identifiable;
    s.has_profile = p.profiled;
    s.profile_lo = p.profile_lo;
    s.profile_hi = p.profile_hi;
    s.has_source = p.source_value >= 0;
    s.source = p.source_value;
    s.log = p.log_scale;
    o << td(plot::interval_strip(s, 230)) << "</tr>\n";
  }
  o << "</table>\n";
  if (!r.unidentifiable.empty()) {
    o << "<p class=\"note\">Not identifiable from these data:";
    for (const auto& u : r.unidentifiable) o << " " << escape(u);
    o << ".</p>\n";
  }
  if (!r.minima.empty()) {
    o << "<h3>Other minima within &chi;&sup2;(1, 0.95) of the best</h3>\n<table>\n<tr><th>cost</th><th>&Delta;RSS / s&sup2;</th>";
    for (const auto& p : r.parameters) o << "<th>" << escape(p.name) << "</th>";
    o << "</tr>\n";
    for (const auto& m : r.minima) {
      o << "<tr>" << td(m.cost) << td(m.delta_rss, 3);
      for (double v : m.values) o << td(v);
      o << "</tr>\n";
    }
    o << "</table>\n";
  }
  o << "</section>\n";
  return o.str();
}

std::string correlation_section(const identify::FitReport& r, const std::string& id) {
  std::ostringstream o;
  o << "<section id=\"" << id << "\">\n<h2>Correlations of the estimates</h2>\n";
  if (r.correlation_names.size() < 2) {
    o << "<p class=\"note\">" << (r.correlation_names.empty() ? "No free parameter." : "One free parameter: nothing to correlate.") << "</p>\n";
  } else {
    o << "<figure class=\"corr\">\n" << plot::correlation_matrix(r.correlation_names, r.correlation) << "<figcaption>" <<
                "From the covariance the intervals use (" + escape(r.uncertainty_method) + "); |r| above 0.9 means the data move the two together.</figcaption>\n</figure>\n";
  }
  if (!r.correlated_pairs.empty()) {
    o << "<p class=\"note\">Strongly correlated:";
    for (const auto& c : r.correlated_pairs) o << " " << escape(c) << ";";
    o << "</p>\n";
  }
  o << "</section>\n";
  return o.str();
}

namespace {
std::string angle_figure(const TrialView& v, const TimeAxis& ta) {
  const auto& t = *v.fit;
  plot::Chart c;
  c.title = "Stance ankle angle";
  c.x = ta.axis();
  c.width = 600;
  const std::vector<double> x = ta.of(t);
  plot::Panel a;
  a.y = {"ankle angle, dorsiflexion +", "deg", {}};
  a.height = 200;
  a.lines.push_back({"measured", color::kMeasured, x, t.measured_deg});
  a.lines.push_back({v.held_out ? "simulated (held out: not fitted to it)" : "simulated", v.color(), x, t.simulated_deg});
  plot::Panel res;
  res.y = {"residual", "deg", {}};
  res.height = 95;
  std::vector<double> d;
  for (std::size_t i = 0; i < t.t.size() && i < t.simulated_deg.size() && i < t.measured_deg.size(); ++i) d.push_back(t.simulated_deg[i] - t.measured_deg[i]);
  plot::Line rl{"residual, simulated \xe2\x88\x92 measured", v.color(), x, d};
  rl.width = 1.2;
  res.lines.push_back(rl);
  res.hlines.push_back({0.0, "", "#444", "", false});
  c.panels = {a, res};
  c.spans = ta.phases(t);
  if (t.toe_off_simulated >= 0) c.vlines.push_back({ta.at(t, t.toe_off_simulated), "simulated toe off (force < 20 N)", v.color(), "2 3"});
  std::string cap = "Measured (black) and simulated stance ankle angle, the residual under it. Shaded: the stance sub-phases (LR loading response, "
                    "MSt mid-stance, TSt terminal stance, PSw pre-swing). RMSE " + num(t.rmse_deg, 3) + " deg; per phase:";
  for (const auto& ph : t.phases) cap += " " + escape(ph.name) + " " + num(ph.rmse_deg, 3) + " (bias " + num(ph.bias_deg, 2) + ")";
  return figure(plot::render(c), cap + " deg.");
}

std::string grf_figure(const TrialView& v, const TimeAxis& ta) {
  const auto& t = *v.fit;
  plot::Chart c;
  c.title = "Ground reaction force of the stance foot";
  c.x = ta.axis();
  c.width = 600;
  const std::vector<double> x = ta.of(t);
  plot::Panel y;
  y.y = {"vertical", "N", {0.0}};
  y.height = 170;
  if (!t.grf_y_measured.empty()) y.lines.push_back({"measured", color::kMeasured, x, t.grf_y_measured});
  y.lines.push_back({v.held_out ? "simulated (held out)" : "simulated", v.color(), x, t.grf_y_simulated});
  if (t.body_weight_N > 0) y.hlines.push_back({t.body_weight_N, "body weight", color::kReference, "1 3"});
  plot::Panel f;
  f.y = {"fore-aft", "N", {0.0}};
  f.height = 120;
  if (!t.grf_x_measured.empty()) f.lines.push_back({"measured", color::kMeasured, x, t.grf_x_measured, 1.6, "", false, true, false});
  f.lines.push_back({"simulated", v.color(), x, t.grf_x_simulated, 1.6, "", false, true, false});
  f.hlines.push_back({0.0, "", "#444", "", false});
  c.panels = {y, f};
  c.spans = ta.phases(t);
  std::string cap = "Fore-aft force positive forward. ";
  if (t.vertical.measured) {
    cap += "Vertical: RMSE " + num(t.vertical.rmse_N, 3) + " N (" + num(100 * t.vertical.rmse_bw, 3) + " % BW), r " + num(t.vertical.r, 3) + ", impulse ratio " +
          num(t.vertical.impulse_ratio, 3) + "; first peak " + num(t.vertical.peak1_simulated.value_N, 3) + " N at " + num(t.vertical.peak1_simulated.time_pct, 2) +
          " % against " + num(t.vertical.peak1_measured.value_N, 3) + " N at " + num(t.vertical.peak1_measured.time_pct, 2) + " %, second peak " +
          num(t.vertical.peak2_simulated.value_N, 3) + " N against " + num(t.vertical.peak2_measured.value_N, 3) + " N.";
    if (t.fore_aft.measured) cap += " Fore-aft: RMSE " + num(t.fore_aft.rmse_N, 3) + " N (" + num(100 * t.fore_aft.rmse_bw, 3) + " % BW), r " + num(t.fore_aft.r, 3) + ".";
  } else {
    cap += "The trial has no measured force of the stance foot: the simulated force alone, against body weight.";
  }
  cap += " Largest penetration over its sphere's radius: " + num(t.max_penetration_ratio, 3) + ".";
  return figure(plot::render(c), cap);
}

std::string contact_figure(const TrialView& v, const TimeAxis& ta) {
  const auto& t = *v.fit;
  plot::BandChart b;
  b.title = "Contact of each sphere over stance";
  b.x = ta.axis();
  b.width = 600;
  b.x_values = ta.of(t);
  for (std::size_t s = 0; s < t.sphere_names.size(); ++s) {
    plot::BandRow row;
    row.label = t.sphere_names[s];
    if (s < t.sphere_contact.size())
      for (identify::SphereContact m : t.sphere_contact[s]) row.state.push_back(static_cast<int>(m));
    if (s < t.sphere_fn.size()) row.load = t.sphere_fn[s];
    b.rows.push_back(row);
  }
  b.spans = ta.phases(t);
  std::string cap = "Per sphere and sample: stick (inside the friction cone), slide, or off the floor; the line is its normal force.";
  for (const auto& sp : t.spheres) cap += " " + escape(sp.name) + " penetrates at most " + num(1e3 * sp.max_depth, 3) + " mm (radius " + num(1e3 * sp.radius, 3) + " mm).";
  if (t.sphere_contact.empty()) cap += " This fit file has no contact states (written before they were recorded).";
  return figure(plot::render(b), cap);
}

std::string loop_figure(const TrialView& v) {
  const auto& t = *v.fit;
  plot::Chart c;
  c.title = "Ankle moment against ankle angle";
  c.x = {"ankle angle, dorsiflexion +", "deg", {}};
  c.width = 600;
  plot::Panel p;
  p.y = {"moment on the foot, dorsiflexing +", "N m", {0.0}};
  p.height = 250;
  const bool afo = t.orthosis && std::any_of(t.afo_moment.begin(), t.afo_moment.end(), [](double m) { return m != 0.0; });
  p.lines.push_back({"\xce\xb1\xc2\xb7M against the measured angle", color::kMeasured, t.measured_deg, t.moment, 1.2});
  p.lines.push_back({"\xce\xb1\xc2\xb7M against the simulated angle", v.color(), t.simulated_deg, t.moment});
  std::string cap = t.alpha != 1.0 ? "The measured ankle moment M scaled by \xce\xb1 = " + num(t.alpha, 4) + " (the muscles' share), against the measured and the simulated angle."
                                    : std::string("The measured ankle moment M (\xce\xb1 = 1), against the measured and the simulated angle.");
  if (afo) {
    std::vector<double> total, unscaled;
    for (std::size_t i = 0; i < t.moment.size() && i < t.afo_moment.size(); ++i) total.push_back(t.moment[i] + t.afo_moment[i]);
    for (double m : t.moment) unscaled.push_back(t.alpha != 0.0 ? m / t.alpha : kNaN);
    p.lines.push_back({"with the orthosis: \xce\xb1\xc2\xb7M + AFO", "#7a0f10", t.simulated_deg, total, 1.6, "6 3"});
    p.lines.push_back({"AFO alone", color::kOrthosis, t.simulated_deg, t.afo_moment});
    p.lines.push_back({"without the orthosis: M (\xce\xb1 = 1)", color::kReference, t.simulated_deg, unscaled, 1.4, "2 2"});
    cap += " With the orthosis the ankle carries the muscles' \xce\xb1\xc2\xb7M plus the AFO's moment; without it the muscles carry M (\xce\xb1 = 1), all against the simulated angle.";
  }
  c.panels = {p};
  return figure(plot::render(c), cap);
}

std::string power_figure(const TrialView& v, const TimeAxis& ta) {
  const auto& t = *v.fit;
  plot::Chart c;
  c.title = "Ankle power over stance";
  c.x = ta.axis();
  c.width = 600;
  const std::vector<double> x = ta.of(t);
  plot::Panel p;
  p.y = {"power, + into the foot", "W", {0.0}};
  p.height = 200;
  std::vector<double> pm, pa;
  for (std::size_t i = 0; i < t.ankle_velocity.size() && i < t.moment.size(); ++i) pm.push_back(t.moment[i] * t.ankle_velocity[i]);
  for (std::size_t i = 0; i < t.ankle_velocity.size() && i < t.afo_moment.size(); ++i) pa.push_back(t.afo_moment[i] * t.ankle_velocity[i]);
  p.lines.push_back({"muscles, \xce\xb1\xc2\xb7M \xc3\x97 angular velocity", color::kMuscle, x, pm});
  if (t.orthosis) p.lines.push_back({"AFO", color::kOrthosis, x, pa});
  p.hlines.push_back({0.0, "", "#444", "", false});
  c.panels = {p};
  c.spans = ta.phases(t);
  std::string cap = "Work over stance: muscles +" + num(t.muscle_work_pos, 3) + " / " + num(t.muscle_work_neg, 3) + " J";
  if (t.alpha != 1.0) cap += " (with \xce\xb1 = 1: +" + num(t.muscle_work_unscaled_pos, 3) + " / " + num(t.muscle_work_unscaled_neg, 3) + " J)";
  if (t.orthosis) cap += "; the AFO stores " + num(t.afo_stored, 3) + " J and returns " + num(t.afo_returned, 3) + " J";
  if (t.ankle_velocity.empty()) cap += ". This fit file has no angular velocity (written before it was recorded)";
  return figure(plot::render(c), cap + ".");
}
}  // namespace

std::string trial_section(const TrialView& v, const TimeAxis& ta) {
  const auto& t = *v.fit;
  std::ostringstream o;
  o << "<section class=\"trial\" id=\"" << v.id() << "\">\n<h2>" << escape(v.title()) << " "
    << badge(t.synthetic ? "SYNTHETIC" : "measured", t.synthetic ? "synthetic" : "measured") << badge(t.orthosis ? "orthosis" : "barefoot", t.orthosis ? "orthosis" : "barefoot")
    << (v.held_out ? badge("held out", "heldout") : "") << "</h2>\n";
  if (!t.provenance.empty()) o << "<p class=\"note\">" << escape(t.provenance) << "</p>\n";
  if (!t.simulation_ok) o << "<div class=\"warnings\">The simulation stopped early: " << escape(t.simulation_message) << "</div>\n";
  if (!t.warnings.empty()) {
    o << "<div class=\"warnings\"><ul>";
    for (const auto& w : t.warnings) o << "<li>" << escape(w) << "</li>";
    o << "</ul></div>\n";
  }
  o << "<div class=\"grid\">\n" << angle_figure(v, ta) << grf_figure(v, ta) << contact_figure(v, ta) << loop_figure(v) << power_figure(v, ta) << "</div>\n</section>\n";
  return o.str();
}

std::string energy_section(const std::vector<TrialView>& trials) {
  std::ostringstream o;
  o << "<section id=\"energy\">\n<h2>Energy</h2>\n<table>\n<tr><th>trial</th><th>&alpha;</th><th>muscle work + (J)</th><th>muscle work &minus; (J)</th>"
       "<th>with &alpha; = 1: + (J)</th><th>with &alpha; = 1: &minus; (J)</th><th>AFO stored (J)</th><th>AFO returned (J)</th></tr>\n";
  plot::BarChart b;
  b.title = "Ankle work over stance";
  b.x = {"work", "J", {}};
  b.width = 720;
  b.series = {{"muscles +", color::kMuscle, {}}, {"muscles \xe2\x88\x92", "#ffbb78", {}}, {"muscles + (\xce\xb1 = 1)", "#8c8c8c", {}},
              {"muscles \xe2\x88\x92 (\xce\xb1 = 1)", "#c7c7c7", {}}, {"AFO stored", color::kOrthosis, {}}, {"AFO returned", "#98df8a", {}}};
  bool afo = false;
  for (const auto& v : trials) {
    const auto& t = *v.fit;
    afo = afo || t.orthosis;
    o << "<tr" << (v.held_out ? " class=\"heldout\"" : "") << ">" << td(escape(v.title())) << td(t.alpha) << td(t.muscle_work_pos, 3) << td(t.muscle_work_neg, 3)
      << td(t.muscle_work_unscaled_pos, 3) << td(t.muscle_work_unscaled_neg, 3) << td(t.orthosis ? t.afo_stored : kNaN, 3) << td(t.orthosis ? t.afo_returned : kNaN, 3)
      << "</tr>\n";
    b.categories.push_back((v.held_out ? "held out " : "trial ") + std::to_string(v.index));
    const double vals[] = {t.muscle_work_pos, t.muscle_work_neg, t.muscle_work_unscaled_pos, t.muscle_work_unscaled_neg,
                           t.orthosis ? t.afo_stored : kNaN, t.orthosis ? t.afo_returned : kNaN};
    for (std::size_t s = 0; s < b.series.size(); ++s) b.series[s].values.push_back(vals[s]);
  }
  // With alpha = 1 everywhere the "alpha = 1" bars repeat the others.
  const bool scaled = std::any_of(trials.begin(), trials.end(), [](const TrialView& v) { return v.fit->alpha != 1.0; });
  if (!afo) b.series.resize(4);
  if (!scaled) b.series.erase(b.series.begin() + 2, b.series.begin() + 4);
  o << "</table>\n"
    << figure(plot::render(b), "Positive and negative work of the muscles' moment &alpha;&middot;M on the simulated ankle motion, the same with &alpha; = 1 (the "
                               "moment as measured), and the energy the AFO stores (dorsiflexing against it) and returns.")
    << "</section>\n";
  return o.str();
}

std::string settings_section(const identify::FitReport& r) {
  std::ostringstream o;
  o << "<section id=\"settings\">\n<h2>Search settings</h2>\n<table>\n<tr><th>setting</th><th>used</th></tr>\n";
  for (const auto& [k, v] : r.settings) o << "<tr>" << td(escape(k)) << td(escape(v)) << "</tr>\n";
  o << "</table>\n<p class=\"note\">Seed " << r.seed << "; singular values of the scaled Jacobian:";
  for (double s : r.singular_values) o << " " << num(s, 3);
  o << "; profile evaluations " << r.profile_evaluations << ".</p>\n</section>\n";
  return o.str();
}

}  // namespace html
}  // namespace gaitid::cli
