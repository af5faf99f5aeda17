// gaitid: the command line. Wires tools/io (files) and identify/ (fits) together.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cmd_diagnose.hpp"
#include "cmd_inspect.hpp"
#include "config.hpp"
#include "fit_yaml.hpp"
#include "gaitid/identify/parameters.hpp"
#include "gaitid/identify/report.hpp"
#include "gaitid/identify/search.hpp"
#include "gaitid/identify/synthetic.hpp"
#include "svg.hpp"
#include "trial_io.hpp"

#ifndef GAITID_VERSION
#define GAITID_VERSION "0.0.0"
#endif

namespace fs = std::filesystem;
using namespace gaitid;

namespace {
std::atomic<bool> g_cancel{false};
extern "C" void on_sigint(int) { g_cancel.store(true); }

std::string command_line(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

void ensure_writable_dir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw std::runtime_error(dir + ": output folder cannot be created (" + ec.message() + ")");
  const std::string probe = (fs::path(dir) / ".gaitid_write_test").string();
  std::FILE* f = std::fopen(probe.c_str(), "w");
  if (!f) throw std::runtime_error(dir + ": output folder is not writable");
  std::fclose(f);
  std::remove(probe.c_str());
}

identify::ModelOptions truth_options(const cli::Config& c) {
  identify::ModelOptions o = c.model;
  for (const auto& [k, v] : c.truth) identify::apply_parameter(o, k, v);
  return o;
}

int cmd_simulate(const cli::Config& c, const std::string& out, double noise, bool noise_set, unsigned seed,
                 bool seed_set, const std::string& cmdline) {
  const identify::ModelOptions truth = truth_options(c);
  const double nd = noise_set ? noise : c.noise_deg;
  const unsigned sd = seed_set ? seed : c.synthetic_seed;
  std::vector<std::pair<std::string, identify::Trial>> outputs;  // path, trial
  if (c.synthetic_base == "trial") {
    // The source's recipe for orthosis trials: the measured (barefoot) trial's driven kinematics and
    // ankle moment; only the stance ankle (and toes) are replaced by the simulation with the truth.
    // Several stance windows (trial.strides) give one trial file per stride: OUT_0.csv, OUT_1.csv, ...
    // (stride j's noise seeded by identify::stride_seed), fitted together with trial.files.
    const std::vector<identify::Trial> base = cli::load_trials(c.trial_spec);
    if (base.empty()) throw std::runtime_error(c.path + ": synthetic.base: trial: the trial section yields no stance window");
    for (std::size_t j = 0; j < base.size(); ++j) {
      identify::Trial pattern = base[j];
      std::ostringstream prov;
      prov << "SYNTHETIC (gaitid simulate from the measured trial '" << pattern.name << "': its driven kinematics and measured ankle "
           << "moment, the stance ankle and toes simulated; not measured; base " << pattern.provenance << "). truth:";
      // Sample-aligned, fixed-point truth (identify::measured_truth_base); fit it at the trial's own samples.
      identify::MeasuredTruthBase b = identify::measured_truth_base(pattern, truth);
      std::cerr << pattern.name << ": stance start moved onto the sample at " << b.trial.stance_start
                << " s; the noise-free truth reproduces its own trial to " << b.self_rmse_deg << " deg RMSE; fit it with model.output_dt = "
                << b.trial.time[1] - b.trial.time[0] << " s\n";
      const std::string name = (base.size() > 1 ? pattern.name : c.trial_name) + "_synthetic" + (truth.afo ? "_orthosis" : "");
      for (const auto& [k, v] : c.truth) prov << " " << k << "=" << v;
      const unsigned sj = identify::stride_seed(sd, j);
      prov << "; noise " << nd << " deg; seed " << sj;
      identify::Trial trial = identify::synthesize_trial(b.trial, truth, nd, sj, prov.str());
      trial.name = name;
      std::string path = out;
      if (base.size() > 1) {
        const fs::path o(out);
        path = (o.parent_path() / (o.stem().string() + "_" + std::to_string(j) + o.extension().string())).string();
      }
      outputs.emplace_back(path, std::move(trial));
    }
  } else {
    identify::GaitPatternSpec sp = c.pattern;
    sp.heel = truth.heel;
    sp.forefoot = truth.forefoot;
    identify::Trial pattern = identify::make_gait_pattern(sp);
    std::ostringstream prov;
    prov << "SYNTHETIC (gaitid simulate; gait pattern of gaitid, not measured). truth:";
    for (const auto& [k, v] : c.truth) prov << " " << k << "=" << v;
    prov << "; noise " << nd << " deg; seed " << sd;
    identify::Trial trial = identify::synthesize_trial(pattern, truth, nd, sd, prov.str());
    trial.name = c.trial_name;
    outputs.emplace_back(out, std::move(trial));
  }
  for (const auto& [path, trial] : outputs) {  // every truth simulated before the first file is written
    cli::write_trial_csv(path, trial, cmdline);
    std::cerr << "wrote " << path << " (" << trial.time.size() << " samples, stance " << trial.stance_start << "-"
              << trial.stance_end << " s)\n";
  }
  return 0;
}

void write_plots(const identify::FitReport& r, const std::string& dir) {
  for (std::size_t i = 0; i < r.trials.size(); ++i) {
    const auto& t = r.trials[i];
    const std::string suffix = r.trials.size() > 1 ? "_" + std::to_string(i) : "";
    std::vector<double> res;
    for (std::size_t k = 0; k < t.t.size(); ++k) res.push_back(t.simulated_deg[k] - t.measured_deg[k]);
    cli::write_atomic((fs::path(dir) / ("ankle_angle" + suffix + ".svg")).string(),
                      cli::svg_plot("Stance ankle angle: " + t.name, "time (s)", "ankle angle (deg, dorsiflexion +)",
                                    {{"measured", "black", t.t, t.measured_deg}, {"simulated", "#d62728", t.t, t.simulated_deg}}));
    cli::write_atomic((fs::path(dir) / ("residual" + suffix + ".svg")).string(),
                      cli::svg_plot("Residual over stance: " + t.name, "time (s)", "simulated - measured (deg)",
                                    {{"residual", "#1f77b4", t.t, res}}));
    if (!t.grf_y_measured.empty() || !t.grf_x_measured.empty()) {
      std::vector<cli::Series> g;
      if (!t.grf_y_measured.empty()) g.push_back({"vertical, measured", "black", t.t, t.grf_y_measured});
      g.push_back({"vertical, simulated", "#d62728", t.t, t.grf_y_simulated});
      if (!t.grf_x_measured.empty()) {
        g.push_back({"fore-aft, measured", "#555555", t.t, t.grf_x_measured});
        g.push_back({"fore-aft, simulated", "#ff9896", t.t, t.grf_x_simulated});
      }
      cli::write_atomic((fs::path(dir) / ("grf" + suffix + ".svg")).string(),
                        cli::svg_plot("Ground reaction force of the stance foot: " + t.name, "time (s)", "force (N)", g));
    }
    cli::write_atomic((fs::path(dir) / ("moment_angle" + suffix + ".svg")).string(),
                      cli::svg_plot("Ankle moment-angle loop: " + t.name, "ankle angle (deg)", "applied moment alpha*M (N m)",
                                    {{"simulated angle", "#2ca02c", t.simulated_deg, t.moment},
                                     {"measured angle", "black", t.measured_deg, t.moment}}));
  }
}

/// --fixed-from FIT.yaml: every parameter of that fit, fixed at its fitted value (declared in the
/// config or not), so that `fit` evaluates the fitted model on the config's trials, e.g. held-out
/// strides. A parameter the config frees but the fit file lacks is an error: it would be fitted to
/// the held-out trials.
void fix_from_fit(cli::Config& c, const std::string& fit_path) {
  const identify::FitReport prev = cli::fit_from_yaml(fit_path);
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

int cmd_fit(const cli::Config& c, const std::string& out_dir, unsigned seed, bool seed_set, int threads, bool quiet,
            const std::string& config_path) {
  if (c.parameters.empty()) throw std::runtime_error(c.path + ": parameters: nothing to fit");
  const std::vector<identify::Trial> trials = cli::load_trials(c.trial_spec);  // any trial format (lab_trial.hpp)
  std::vector<std::shared_ptr<const identify::StanceModel>> models;
  for (const auto& t : trials) models.push_back(std::make_shared<identify::StanceModel>(t, c.model));
  const identify::ParameterTransform transform(c.parameters);
  try {
    (void)identify::Objective(models, transform, c.objective);  // parameter names against the trials
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(c.path + ": " + e.what());
  }
  ensure_writable_dir(out_dir);
  identify::SearchOptions so = c.search;
  if (seed_set) so.seed = seed;
  if (threads > 0) so.threads = threads;
  std::signal(SIGINT, on_sigint);
  auto progress = [&](const identify::Progress& p) {
    if (quiet) return;
    std::fprintf(stderr, "\r  evaluations %6ld  best RMSE %8.4f deg  %6.1f eval/s  %6.1f s%s   ", p.evaluations, p.best_cost,
                 p.rate, p.elapsed_s, p.budget_left_s >= 0 ? (" (" + std::to_string(static_cast<int>(p.budget_left_s)) + " s left)").c_str() : "");
  };
  const identify::ChannelFit cf = identify::fit_channels(models, transform, c.objective, so, &g_cancel, progress);
  const identify::SearchResult& sr = cf.search;
  const identify::Objective obj(models, transform, cf.options);
  if (!quiet) std::fprintf(stderr, "\n");
  identify::ReportOptions ro = c.report;
  ro.threads = so.threads;
  identify::FitReport rep = identify::make_report(obj, sr, ro);
  cli::write_atomic((fs::path(out_dir) / "fit.yaml").string(), cli::fit_to_yaml(rep, config_path));
  const std::string text = identify::full_report(rep);
  cli::write_atomic((fs::path(out_dir) / "report.txt").string(), text);
  write_plots(rep, out_dir);
  std::cout << text;
  return sr.interrupted ? 130 : 0;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gaitid: parameter identification for planar gait models with an ankle-foot orthosis"};
  app.set_version_flag("--version", std::string("gaitid ") + GAITID_VERSION);
  app.require_subcommand(1);
  std::vector<std::string> overrides;
  app.add_option("--set", overrides, "override a config value: dotted.key=value (repeatable)");

  std::string cfg, out, fit_file, fixed_from, out_dir = "fit";
  double noise = 0.0;
  unsigned seed = 1;
  int threads = 0;
  bool quiet = false;
  auto* sim = app.add_subcommand("simulate", "simulate a config's synthetic trial and write it in gaitid's CSV layout");
  sim->add_option("CONFIG", cfg, "config file")->required();
  sim->add_option("--out", out, "trial CSV to write")->required();
  auto* noise_opt = sim->add_option("--noise-deg", noise, "Gaussian noise on the stance ankle angle (deg)");
  auto* sim_seed = sim->add_option("--seed", seed, "noise seed");
  sim->add_option("--set", overrides, "override a config value: dotted.key=value");

  auto* fit = app.add_subcommand("fit", "fit the config's free parameters to its trial(s)");
  fit->add_option("CONFIG", cfg, "config file")->required();
  fit->add_option("--out", out_dir, "output folder (fit.yaml, report.txt, SVG plots)");
  auto* fit_seed = fit->add_option("--seed", seed, "search seed");
  fit->add_option("--threads", threads, "worker threads (default: all cores)");
  fit->add_flag("--quiet", quiet, "no progress line on stderr");
  fit->add_option("--fixed-from", fixed_from, "fix every parameter at its value in this fit.yaml (evaluate on other trials)");
  fit->add_option("--set", overrides, "override a config value: dotted.key=value");

  auto* rep = app.add_subcommand("report", "print the fitted-parameter report of a fit.yaml");
  rep->add_option("FIT", fit_file, "fit.yaml written by gaitid fit")->required();

  std::string diag_dir = "diagnosis";
  auto* diag = app.add_subcommand("diagnose", "fit, analyse the residual, refit the catalogue's extensions and name the cause");
  diag->add_option("CONFIG", cfg, "config file")->required();
  diag->add_option("--out", diag_dir, "output folder (diagnosis.yaml, diagnosis.txt, SVG plots)");
  auto* diag_seed = diag->add_option("--seed", seed, "search seed");
  diag->add_option("--threads", threads, "worker threads (default: all cores)");
  diag->add_flag("--quiet", quiet, "no progress lines on stderr");
  diag->add_option("--set", overrides, "override a config value: dotted.key=value");

  std::string inspect_target, inspect_out;
  auto* insp = app.add_subcommand("inspect", "summarise a trial config or a lab file (stance windows, geometry, replay)");
  insp->add_option("CONFIG|FILE", inspect_target, "config (.yaml) or lab file (.c3d, .trc, .mot, .sto, Moore .csv)")->required();
  insp->add_option("--out", inspect_out, "also write the summary as YAML");
  insp->add_option("--set", overrides, "override a config value: dotted.key=value");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*sim) {
      cli::Config c = cli::load_config(cfg, overrides);
      return cmd_simulate(c, out, noise, noise_opt->count() > 0, seed, sim_seed->count() > 0, command_line(argc, argv));
    }
    if (*fit) {
      cli::Config c = cli::load_config(cfg, overrides);
      if (!fixed_from.empty()) fix_from_fit(c, fixed_from);
      return cmd_fit(c, out_dir, seed, fit_seed->count() > 0, threads, quiet, cfg);
    }
    if (*insp) return cli::cmd_inspect(inspect_target, inspect_out, overrides);
    if (*diag) {
      cli::Config c = cli::load_config(cfg, overrides);
      std::signal(SIGINT, on_sigint);
      return cli::cmd_diagnose(c, diag_dir, seed, diag_seed->count() > 0, threads, quiet, &g_cancel);
    }
    if (*rep) {
      std::cout << identify::full_report(cli::fit_from_yaml(fit_file));
      return 0;
    }
  } catch (const std::exception& e) {
    std::cerr << "gaitid: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
