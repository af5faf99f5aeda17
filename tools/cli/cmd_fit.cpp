// `gaitid fit CONFIG [--out DIR] [--fixed-from FIT.yaml]`: the one fit pipeline (identify/fit.hpp) on the
// config's trials; DIR/fit.yaml, report.txt, report.html and SVG plots.
#include "cmd_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "fit_yaml.hpp"
#include "result_set.hpp"
#include "gaitid/identify/fit.hpp"
#include "gaitid/identify/parameters.hpp"
#include "gaitid/identify/report.hpp"
#include "gaitid/lab/trial_formats.hpp"
#include "html_report.hpp"
#include "svg.hpp"

namespace gaitid::cli {

namespace fs = std::filesystem;

namespace {
void write_plots(const identify::FitReport& r, ResultSet& set) {
  for (std::size_t i = 0; i < r.trials.size(); ++i) {
    const auto& t = r.trials[i];
    const std::string suffix = r.trials.size() > 1 ? "_" + std::to_string(i) : "";
    std::vector<double> res;
    for (std::size_t k = 0; k < t.t.size(); ++k) res.push_back(t.simulated_deg[k] - t.measured_deg[k]);
    set.add("ankle_angle" + suffix + ".svg",
                      svg_plot("Stance ankle angle: " + t.name, "time (s)", "ankle angle (deg, dorsiflexion +)",
                                    {{"measured", "black", t.t, t.measured_deg}, {"simulated", "#d62728", t.t, t.simulated_deg}}));
    set.add("residual" + suffix + ".svg",
                      svg_plot("Residual over stance: " + t.name, "time (s)", "simulated - measured (deg)",
                                    {{"residual", "#1f77b4", t.t, res}}));
    if (!t.grf_y_measured.empty() || !t.grf_x_measured.empty()) {
      std::vector<Series> g;
      if (!t.grf_y_measured.empty()) g.push_back({"vertical, measured", "black", t.t, t.grf_y_measured});
      g.push_back({"vertical, simulated", "#d62728", t.t, t.grf_y_simulated});
      if (!t.grf_x_measured.empty()) {
        g.push_back({"fore-aft, measured", "#555555", t.t, t.grf_x_measured});
        g.push_back({"fore-aft, simulated", "#ff9896", t.t, t.grf_x_simulated});
      }
      set.add("grf" + suffix + ".svg",
                   svg_plot("Ground reaction force of the stance foot: " + t.name, "time (s)", "force (N)", g));
    }
    set.add("moment_angle" + suffix + ".svg",
                      svg_plot("Ankle moment-angle loop: " + t.name, "ankle angle (deg)", "applied moment alpha*M (N m)",
                                    {{"simulated angle", "#2ca02c", t.simulated_deg, t.moment},
                                     {"measured angle", "black", t.measured_deg, t.moment}}));
  }
}

/// --fixed-from FIT.yaml: every parameter of that fit, fixed at its fitted value (declared in the
/// config or not), so that `fit` evaluates the fitted model on the config's trials, e.g. held-out
/// strides. A parameter the config frees but the fit file lacks is an error: it would be fitted to
}  // namespace

void fix_from_fit(config::Config& c, const std::string& fit_path) {
  const identify::FitReport prev = fit_from_yaml(fit_path);
  if (prev.parameters.empty()) throw std::runtime_error(fit_path + ": parameters: the fit has none");
  for (const auto& p : prev.parameters) {
    if (!std::isfinite(p.value))
      throw std::runtime_error(fit_path + ": parameters." + p.name + ".value: expected a finite number, found " + std::to_string(p.value));
    if (const std::string e = identify::parameter_name_error(p.name); !e.empty())
      throw std::runtime_error(fit_path + ": parameters." + p.name + ": " + e);
  }
  for (const auto& s : c.parameters) {
    const bool in_fit = std::any_of(prev.parameters.begin(), prev.parameters.end(), [&](const auto& p) { return p.name == s.name; });
    if (!s.fixed && !in_fit)
      throw std::runtime_error(c.path + ": parameters." + s.name + ": free here but absent from " + fit_path +
                               " (--fixed-from would fit it to these trials); fix it with --set parameters." + s.name + ".fixed=true");
  }
  for (const auto& p : prev.parameters) {
    // Fixed at the fitted value; the bounds collapse onto it (a fixed parameter needs no transform).
    const identify::ParameterSpec fixed{p.name, p.value, p.value, p.value, true, false};
    auto it = std::find_if(c.parameters.begin(), c.parameters.end(), [&](const identify::ParameterSpec& s) { return s.name == p.name; });
    if (it == c.parameters.end()) c.parameters.push_back(fixed);
    else *it = fixed;
  }
}

int cmd_fit(const config::Config& c, const RunOptions& o) {
  const std::string& out_dir = o.out;
  const bool quiet = o.quiet;
  if (c.parameters.empty()) throw std::runtime_error(c.path + ": parameters: nothing to fit");
  // The one fit pipeline (identify/fit.hpp): the config's trials (any format, gaitid/lab/trial_formats.hpp)
  // and settings -> models -> objective -> search -> report.
  identify::FitSetup setup = config::fit_setup(c, lab::load_trials(c.trial_spec));
  setup.search = o.search(setup.search);
  const identify::Fit fit = [&] {
    try {
      return identify::Fit(std::move(setup));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(c.path + ": " + e.what());
    }
  }();
  check_not_input(out_dir, c.trial_files, {"fit.yaml", "report.txt"});
  check_not_input(out_dir, {c.path});
  ensure_writable_dir(out_dir);
  for (const char* f : {"fit.yaml", "report.txt", "report.html"}) check_output_target((fs::path(out_dir) / f).string());
  install_sigint();
  auto progress = [&](const identify::Progress& p) {
    if (quiet) return;
    std::fprintf(stderr, "\r  evaluations %6ld  best RMSE %8.4f deg  %6.1f eval/s  %6.1f s%s   ", p.evaluations, p.best_cost,
                 p.rate, p.elapsed_s, p.budget_left_s >= 0 ? (" (" + std::to_string(static_cast<int>(p.budget_left_s)) + " s left)").c_str() : "");
  };
  const identify::FitOutcome outcome = fit.run(&g_cancel, progress);
  if (!quiet) std::fprintf(stderr, "\n");
  if (outcome.failed && g_cancel.load()) {
    std::cerr << "gaitid: interrupted before the search reached a point that simulates: nothing was written to " << out_dir << "\n";
    return interrupted_exit_code();
  }
  if (outcome.failed) {
    const auto& s = outcome.search;
    const std::string what = s.evaluations > 0 && s.failures >= s.evaluations
                                 ? "every one of its " + std::to_string(s.evaluations) + " evaluations failed to simulate"
                                 : "its best point (" + std::to_string(s.failures) + " of " + std::to_string(s.evaluations) +
                                       " evaluations failed) is a failed simulation, whose cost is the failure penalty";
    throw std::runtime_error(c.path + ": the fit did not happen: " + what + "; nothing was written to " + out_dir + ". First failure: " +
                             outcome.failure);
  }
  const identify::FitReport& rep = outcome.report;
  if (rep.evaluations > 0 && static_cast<double>(rep.failures) > identify::FitOutcome::kFailureShareWarning * static_cast<double>(rep.evaluations))
    std::cerr << "gaitid: warning: " << rep.warnings.front() << "\n";
  // One set: fit.yaml renamed into place last (result_set.hpp).
  ResultSet set(out_dir);
  const std::string text = identify::full_report(rep);
  set.add("report.txt", text);
  write_plots(rep, set);
  set.add("report.html", fit_html(rep, {o.time_axis, o.config}));
  set.add("fit.yaml", fit_to_yaml(rep, o.config));
  set.commit("fit.yaml");
  std::cout << text;
  return outcome.search.interrupted || g_cancel.load() ? interrupted_exit_code() : 0;
}

}  // namespace gaitid::cli
