#pragma once
// gaitid's one set of YAML helpers for reading configs: every message names the config file and the
// dotted key, what was expected and what was found ("configs/x.yaml: search.starts: expected a number,
// found 'many'"). Used by the config reader (config.cpp) and the trial section's reader
// (trial_config.cpp).
#include <yaml-cpp/yaml.h>

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace gaitid::config {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Reads values out of one config file's YAML.
struct YamlReader {
  std::string path;  ///< the config file, first in every message

  /// Throws ConfigError("<path>: <key>: <what>").
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  /// `node` must be a mapping whose keys are all in `allowed`; an unknown key is an error naming the
  /// closest allowed one. `key` is the node's dotted key ("" for the file's top level).
  void keys(const YAML::Node& node, const std::string& key, const std::vector<std::string>& allowed) const;
  double num(const YAML::Node& n, const std::string& key) const;
  std::string str(const YAML::Node& n, const std::string& key) const;
  bool flag(const YAML::Node& n, const std::string& key) const;
  /// [a, b]
  std::array<double, 2> pair(const YAML::Node& n, const std::string& key) const;
};

/// Sets `value` (YAML text) at a dotted key of `root` (--set key=value). Parameter names contain dots:
/// parameters.<name>.<field> and synthetic.truth.<name> keep <name> whole.
void set_dotted(YAML::Node root, const std::string& key, const std::string& value);

}  // namespace gaitid::config
