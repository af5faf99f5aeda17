// gaitid: the command line. Registers the commands and their options; each command lives in its
// cmd_<name>.cpp (config -> tools/config, trials -> tools/lab, fits -> identify/).
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cmd_diagnose.hpp"
#include "cmd_fit.hpp"
#include "cmd_inspect.hpp"
#include "cmd_parameters.hpp"
#include "cmd_simulate.hpp"
#include "config.hpp"
#include "fit_yaml.hpp"
#include "gaitid/identify/report.hpp"
#include "html_report.hpp"
#include "run_options.hpp"

#ifndef GAITID_VERSION
#define GAITID_VERSION "0.0.0"
#endif

using namespace gaitid;

namespace {
std::string command_line(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gaitid: parameter identification for planar gait models with an ankle-foot orthosis"};
  app.set_version_flag("--version", std::string("gaitid ") + GAITID_VERSION);
  app.require_subcommand(1);
  std::vector<std::string> overrides;
  app.add_option("--set", overrides, "override a config value: dotted.key=value (repeatable)");

  std::string cfg, out, fit_file, fixed_from;
  double noise = 0.0;
  long long seed = 1;
  auto* sim = app.add_subcommand("simulate", "simulate a config's synthetic trial and write it in gaitid's CSV layout");
  sim->add_option("CONFIG", cfg, "config file")->required();
  sim->add_option("--out", out, "trial CSV to write")->required();
  auto* noise_opt = sim->add_option("--noise-deg", noise, "Gaussian noise on the stance ankle angle (deg)");
  auto* sim_seed = sim->add_option("--seed", seed, "noise seed (0 to 4294967295)")->check(CLI::Range(0LL, 4294967295LL));
  sim->add_option("--set", overrides, "override a config value: dotted.key=value");

  cli::RunOptions fit_opts, diag_opts;
  fit_opts.out = "fit";
  diag_opts.out = "diagnosis";
  auto* fit = app.add_subcommand("fit", "fit the config's free parameters to its trial(s)");
  cli::add_run_options(fit, fit_opts, overrides, "fit.yaml, report.txt, SVG plots", "no progress line on stderr");
  fit->add_option("--fixed-from", fixed_from, "fix every parameter at its value in this fit.yaml (evaluate on other trials)");

  auto* rep = app.add_subcommand("report", "print the fitted-parameter report of a fit.yaml");
  rep->add_option("FIT", fit_file, "fit.yaml written by gaitid fit")->required();
  bool rep_html = false;
  std::string rep_out, rep_axis = "s";
  rep->add_flag("--html", rep_html, "write the fit's HTML page (report.html beside FIT, or --out) instead of printing the text report");
  rep->add_option("--out", rep_out, "with --html: the page to write (default: report.html in FIT's folder)");
  rep->add_option("--time-axis", rep_axis, "with --html: s (since heel strike, default) or percent (of stance)")->check(CLI::IsMember({"s", "percent"}));

  auto* diag = app.add_subcommand("diagnose", "fit, analyse the residual, refit the catalogue's extensions and name the cause");
  cli::add_run_options(diag, diag_opts, overrides, "diagnosis.yaml, diagnosis.txt, SVG plots", "no progress lines on stderr");

  auto* params = app.add_subcommand("parameters", "list the fit parameters: name, unit, where it acts (the model.<name> keys)");

  std::string inspect_target, inspect_out;
  auto* insp = app.add_subcommand("inspect", "summarise a trial config or a lab file (stance windows, geometry, replay)");
  insp->add_option("CONFIG|FILE", inspect_target, "config (.yaml) or lab file (.c3d, .trc, .mot, .sto, Moore .csv)")->required();
  insp->add_option("--out", inspect_out, "also write the summary as YAML");
  insp->add_option("--set", overrides, "override a config value: dotted.key=value");
  cli::InspectOptions insp_opts;
  insp->add_flag("--strict", insp_opts.strict, "refuse a truncated C3D file instead of reading it up to its end");
  insp->add_option("--export", insp_opts.export_dir, "a .c3d file: write DIR/markers.csv and DIR/plates.csv (lab frame, SI)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*sim) {
      config::Config c = config::load_config(cfg, overrides);
      return cli::cmd_simulate(c, out, noise, noise_opt->count() > 0, static_cast<unsigned>(seed), sim_seed->count() > 0, command_line(argc, argv));
    }
    if (*fit) {
      config::Config c = config::load_config(fit_opts.config, overrides);
      if (!fixed_from.empty()) cli::fix_from_fit(c, fixed_from);
      return cli::cmd_fit(c, fit_opts);
    }
    if (*insp) return cli::cmd_inspect(inspect_target, inspect_out, overrides, insp_opts);
    if (*diag) {
      config::Config c = config::load_config(diag_opts.config, overrides);
      cli::install_sigint();
      return cli::cmd_diagnose(c, diag_opts, &cli::g_cancel);
    }
    if (*params) {
      std::cout << cli::parameters_text();
      return 0;
    }
    if (*rep) {
      std::string fitted_config;
      const identify::FitReport r = cli::fit_from_yaml(fit_file, &fitted_config);
      if (!rep_html) {
        std::cout << identify::full_report(r);
        return 0;
      }
      const std::string page = rep_out.empty() ? (std::filesystem::path(fit_file).parent_path() / "report.html").string() : rep_out;
      cli::write_atomic(page, cli::fit_html(r, {rep_axis, fitted_config}));
      std::cout << page << "\n";
      return 0;
    }
  } catch (const std::exception& e) {
    std::cerr << "gaitid: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

