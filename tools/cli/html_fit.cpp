// DIR/report.html: the fit's page (html_report.hpp). Built from the FitReport alone, which fit.yaml
// carries whole, so `gaitid report DIR/fit.yaml --html` gives the same page.
#include <algorithm>
#include <sstream>

#include "html_parts.hpp"
#include "html_report.hpp"

namespace gaitid::cli {

using plot::escape;

std::string fit_html(const identify::FitReport& r, const HtmlOptions& o) {
  check_time_axis(o.time_axis);
  const html::TimeAxis ta(o.time_axis);
  // No free parameter: an earlier fit evaluated on these trials (--fixed-from), so they are held out.
  const bool held = r.n_free == 0 && !r.parameters.empty();
  std::vector<html::TrialView> views;
  for (std::size_t i = 0; i < r.trials.size(); ++i) views.push_back({&r.trials[i], static_cast<int>(i), held});
  const bool synthetic = std::any_of(r.trials.begin(), r.trials.end(), [](const identify::TrialFit& t) { return t.synthetic; });
  const bool measured = std::any_of(r.trials.begin(), r.trials.end(), [](const identify::TrialFit& t) { return !t.synthetic; });
  std::string name = r.trials.empty() ? std::string("no trial") : r.trials.front().name;
  if (r.trials.size() > 1) name += " and " + std::to_string(r.trials.size() - 1) + " more";

  std::ostringstream p;
  p << html::head("gaitid fit: " + name);
  p << "<header>\n<h1>" << (held ? "Evaluation of a fitted model" : "Fit report") << ": " << escape(name) << "</h1>\n<p>";
  if (synthetic) p << html::badge("SYNTHETIC", "synthetic") << " ";
  if (measured) p << html::badge("measured", "measured") << " ";
  if (held) p << html::badge("held out", "heldout") << " ";
  p << r.trials.size() << (r.trials.size() == 1 ? " trial" : " trials") << ", " << r.n_free << " free parameter" << (r.n_free == 1 ? "" : "s")
    << ", ankle RMSE " << html::num(r.ankle_rmse_deg, 3) << " deg</p>\n";
  if (!o.config_path.empty()) p << "<p>Config: <code>" << escape(o.config_path) << "</code></p>\n";
  if (synthetic)
    p << "<p class=\"note\"><b>SYNTHETIC</b> trials were made by gaitid (simulated, with noise added), not measured on a person: their provenance says how.</p>\n";
  if (held)
    p << "<p class=\"note\">Every parameter is fixed (an earlier fit, <code>--fixed-from</code>): these trials were not fitted, the curves in blue are the fitted model "
         "held out on them.</p>\n";
  p << "</header>\n<nav><a href=\"#summary\">Summary</a><a href=\"#trials\">Trials</a><a href=\"#parameters\">Parameters</a><a href=\"#correlations\">Correlations</a>";
  for (const auto& v : views) p << "<a href=\"#" << v.id() << "\">" << (held ? "Held out " : "Trial ") << v.index << "</a>";
  p << "<a href=\"#energy\">Energy</a><a href=\"#settings\">Settings</a></nav>\n";
  p << html::summary_section(r, "Summary");
  p << "<section id=\"trials\">\n<h2>Trials and provenance</h2>\n" << html::trials_table(views) << "</section>\n";
  p << html::parameters_section(r, "parameters", "Parameters against their bounds");
  p << html::correlation_section(r, "correlations");
  for (const auto& v : views) p << html::trial_section(v, ta);
  p << html::energy_section(views);
  p << html::settings_section(r);
  p << html::foot("Written by gaitid from the fit's numbers, which fit.yaml holds: <code>gaitid report DIR/fit.yaml --html</code> rebuilds this page. "
                  "Colours: measured black, simulated red, held out blue. Time axis: " +
                  std::string(ta.percent ? "percent of stance" : "seconds since heel strike") + ".");
  return p.str();
}

}  // namespace gaitid::cli
