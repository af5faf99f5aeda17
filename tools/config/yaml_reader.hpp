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
  /// Keys given by --set: a message about one of them (or a key inside one) says so.
  std::vector<std::string> overridden;

  /// Throws ConfigError("<path>: <key>: <what>"), with " (from --set K=...)" when the key was overridden.
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  /// `node` must be a mapping whose keys are all in `allowed`; an unknown key is an error naming the
  /// closest allowed one. `key` is the node's dotted key ("" for the file's top level).
  void keys(const YAML::Node& node, const std::string& key, const std::vector<std::string>& allowed) const;
  double num(const YAML::Node& n, const std::string& key) const;
  std::string str(const YAML::Node& n, const std::string& key) const;
  bool flag(const YAML::Node& n, const std::string& key) const;
  /// [a, b]
  std::array<double, 2> pair(const YAML::Node& n, const std::string& key) const;
  /// A number in [lower, upper] (finite; NaN, inf and anything outside are errors naming the range and
  /// what was found).
  double num_in(const YAML::Node& n, const std::string& key, double lower, double upper) const;
  /// A number > lower (open at the bottom), finite and <= upper.
  double num_above(const YAML::Node& n, const std::string& key, double lower, double upper = 1.7976931348623157e308) const;
  /// A whole number in [lower, upper]: read as a double first, so 1e308, .nan or 2.5 are errors, never an
  /// undefined cast.
  long long count(const YAML::Node& n, const std::string& key, long long lower, long long upper) const;
};

/// "1.5", "nan", "-inf": a number as the messages show it (identify::value_text).
std::string number_text(double v);

/// Sets `value` (YAML text) at a dotted key of `root` (--set key=value). Parameter names contain dots:
/// parameters.<name>.<field> and synthetic.truth.<name> keep <name> whole.
/// A value that is not valid YAML is a ConfigError naming --set and the key.
void set_dotted(YAML::Node root, const std::string& key, const std::string& value);

}  // namespace gaitid::config
