#pragma once
// The `trial:` section of a config (YAML) -> lab::TrialSpec (tools/lab/include/gaitid/lab/trial_spec.hpp
// documents the keys). The format's default mapping (lab::TrialFormat::defaults) is applied first, the
// config's keys on top; the format's own consistency check (lab::TrialFormat::check) last.
#include <yaml-cpp/yaml.h>

#include <string>

#include "gaitid/lab/trial_spec.hpp"
#include "yaml_reader.hpp"

namespace gaitid::config {

/// Reads and checks the trial section (keys, formats, paths); does not read data files.
/// Throws ConfigError naming the config file and the key.
lab::TrialSpec parse_trial_spec(const YAML::Node& trial, const std::string& config_path, const std::string& config_dir);

}  // namespace gaitid::config
