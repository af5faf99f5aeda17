#pragma once
// Reading gaitid's YAML configs (trial, model, parameters, search, synthetic) into identify/'s
// structures. Every error names the file and the key, what was expected and what was found.
#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "gaitid/identify/report.hpp"
#include "gaitid/identify/diagnose.hpp"
#include "gaitid/identify/fit.hpp"
#include "gaitid/identify/forward_model.hpp"
#include "gaitid/identify/objective.hpp"
#include "gaitid/identify/parameters.hpp"
#include "gaitid/identify/search.hpp"
#include "gaitid/identify/synthetic.hpp"
#include "gaitid/lab/trial_spec.hpp"
#include "yaml_reader.hpp"

namespace gaitid::config {

struct Config {
  std::string path, dir;                  ///< the file and its folder (relative paths resolve from there)
  YAML::Node root;
  std::vector<std::string> trial_files;   ///< resolved paths (gaitid_csv trials)
  lab::TrialSpec trial_spec;                   ///< the trial section, parsed (any format); lab::load_trials(trial_spec) reads it
  std::string stance_side = "r";
  identify::ModelOptions model;
  std::vector<identify::ParameterSpec> parameters;
  identify::SearchOptions search;
  identify::ObjectiveOptions objective;
  identify::ReportOptions report{3};      ///< the report section (profile intervals up to 3 free parameters by default)
  identify::DiagnoseOptions diagnose;     ///< the diagnose section (candidates, criterion, noise level)
  std::vector<int> diagnose_heldout;      ///< indices of loaded trials only evaluated, never fitted
  // synthetic trial generation (gaitid simulate)
  std::string synthetic_base = "pattern";  ///< pattern: gaitid's gait pattern; trial: the config's (real) trial section
  identify::GaitPatternSpec pattern;
  std::vector<std::pair<std::string, double>> truth;
  double noise_deg = 0.3;
  unsigned synthetic_seed = 1;
  std::string trial_name = "trial";
  /// Deprecated spellings read (one line each: the key and what to write instead); load_config also
  /// prints them on stderr.
  std::vector<std::string> deprecations;
};

/// The most worker threads a config or --threads may ask for (a count far above any machine's cores
/// is a typo, and the report's "used" column would repeat it).
constexpr int kMaxThreads = 1024;

/// Load a config, apply `--set key=value` overrides (dotted keys), validate everything. Throws
/// ConfigError naming the file and the key. The model section: model_config.hpp.
/// Every model value against its physical range (identify::model_option_problems: the parameter
/// table's ranges, the integrator, the free coordinates with the stance side) and every parameter's
/// initial value and bounds against its row's range, before the first simulation.
Config load_config(const std::string& path, const std::vector<std::string>& overrides);

/// The sections of an already loaded c.root into `c` (load_config's body; `y` names the file).
void read_config(Config& c, const YamlReader& y);

/// The fit pipeline's input (identify/fit.hpp) from a config and its loaded trials: model,
/// parameters, objective, search and report settings.
identify::FitSetup fit_setup(const Config& c, std::vector<identify::Trial> trials);

}  // namespace gaitid::config
