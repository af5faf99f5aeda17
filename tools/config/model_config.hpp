#pragma once
// The `model:` section of a config -> identify::ModelOptions. One spelling and one unit per quantity:
// every fit parameter is written under its registry name in SI (model.<name>, the name `parameters:`
// and `synthetic.truth:` use too), e.g. model.moment_delay: 0.02 (s), model.afo.theta0: 0.05 (rad),
// model.midfoot: {cN: 1e6, radius: 0.015} (puts the midfoot sphere on). The model's other options
// (free, law, output_dt, integrator, ...) sit beside them. The keys come from the parameter table
// (identify/parameter_registry.hpp): a new parameter is a new model key without a change here.
//
// Deprecated (read for this release, with a message on stderr): extensions.<entry>.<key> in the
// diagnosis' display units (extensions.moment_delay.delay_ms: 20).
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "gaitid/identify/forward_model.hpp"
#include "yaml_reader.hpp"

namespace gaitid::config {

/// Reads `model:` into m; `given` gets the parameter names it set.
void read_model(const YamlReader& y, const YAML::Node& model, identify::ModelOptions& m, std::set<std::string>& given);

/// Reads the deprecated `extensions:` section into m (each entry switched on, as before); each key read
/// adds a line to `deprecations` saying what to write instead. A quantity that `model:` sets too is an error.
void read_deprecated_extensions(const YamlReader& y, const YAML::Node& extensions, identify::ModelOptions& m,
                                const std::set<std::string>& given, std::vector<std::string>& deprecations);

/// "model.moment_delay: 0.02 (s)": how a parameter is written in a config's model section.
std::string model_key_text(const std::string& parameter, double si_value);

}  // namespace gaitid::config
