#include "yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "gaitid/identify/parameter_registry.hpp"
#include "gaitid/identify/parameters.hpp"

namespace gaitid::config {

void YamlReader::fail(const std::string& key, const std::string& what) const {
  std::string from;
  for (const auto& o : overridden)
    if (key == o || key.rfind(o + ".", 0) == 0 || o.rfind(key + ".", 0) == 0 || key.rfind(o + "[", 0) == 0) from = " (from --set " + o + "=...)";
  throw ConfigError(path + ": " + key + ": " + what + from);
}

void YamlReader::keys(const YAML::Node& node, const std::string& key, const std::vector<std::string>& allowed) const {
  if (!node.IsMap()) fail(key, "expected a mapping");
  const std::string prefix = key.empty() ? "" : key + ".";
  for (const auto& kv : node) {
    const std::string k = kv.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
      throw ConfigError(path + ": " + prefix + k + ": unknown key (did you mean '" + prefix + identify::closest_name(k, allowed) + "'?)");
  }
}

double YamlReader::num(const YAML::Node& n, const std::string& key) const {
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number, found '" + (n.IsScalar() ? n.Scalar() : std::string("a structure")) + "'");
  }
}

std::string YamlReader::str(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(key, "expected a string");
  return n.Scalar();
}

bool YamlReader::flag(const YAML::Node& n, const std::string& key) const {
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "expected true or false, found '" + (n.IsScalar() ? n.Scalar() : std::string("a structure")) + "'");
  }
}

std::string number_text(double v) { return identify::value_text(v); }

double YamlReader::num_in(const YAML::Node& n, const std::string& key, double lower, double upper) const {
  const double v = num(n, key);
  if (!(v >= lower && v <= upper) || !std::isfinite(v)) {
    const std::string range = std::isinf(upper) || upper >= 1e300 ? "a number >= " + number_text(lower)
                                                                   : "a number in [" + number_text(lower) + ", " + number_text(upper) + "]";
    fail(key, "expected " + range + ", found " + number_text(v));
  }
  return v;
}

double YamlReader::num_above(const YAML::Node& n, const std::string& key, double lower, double upper) const {
  const double v = num(n, key);
  if (!(v > lower && v <= upper) || !std::isfinite(v)) {
    const std::string range = upper >= 1e300 ? "a number > " + number_text(lower)
                                             : "a number in (" + number_text(lower) + ", " + number_text(upper) + "]";
    fail(key, "expected " + range + ", found " + number_text(v));
  }
  return v;
}

long long YamlReader::count(const YAML::Node& n, const std::string& key, long long lower, long long upper) const {
  const double v = num(n, key);
  if (!(v >= static_cast<double>(lower) && v <= static_cast<double>(upper)) || v != std::floor(v))
    fail(key, "expected a whole number in [" + std::to_string(lower) + ", " + std::to_string(upper) + "], found " + number_text(v));
  return static_cast<long long>(v);
}

std::array<double, 2> YamlReader::pair(const YAML::Node& n, const std::string& key) const {
  if (!n.IsSequence() || n.size() != 2) fail(key, "expected [a, b]");
  return {num(n[0], key + "[0]"), num(n[1], key + "[1]")};
}

namespace {
YAML::Node load_set_value(const std::string& key, const std::string& value) {
  try {
    return YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + key + "=" + value + ": expected a YAML value, found text that is not valid YAML (" + e.msg + ")");
  }
}
}  // namespace

void set_dotted(YAML::Node root, const std::string& key, const std::string& value) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  std::string p;
  while (std::getline(ss, p, '.')) parts.push_back(p);
  // synthetic.truth.<name>: the truth's parameter names contain dots (afo.k), keep them whole.
  if (parts.size() >= 4 && parts[0] == "synthetic" && parts[1] == "truth") {
    std::string name;
    for (std::size_t i = 2; i < parts.size(); ++i) name += (i > 2 ? "." : "") + parts[i];
    root["synthetic"]["truth"][name] = load_set_value(key, value);
    return;
  }
  // Parameter names contain dots: parameters.<name>.<field> keeps <name> whole.
  if (parts.size() >= 3 && (parts[0] == "parameters" || parts[0] == "truth")) {
    std::string name;
    for (std::size_t i = 1; i + 1 < parts.size(); ++i) name += (i > 1 ? "." : "") + parts[i];
    const std::string field = parts.back();
    if (parts[0] == "truth") {
      name += "." + field;
      root["synthetic"]["truth"][name] = load_set_value(key, value);
    } else {
      root["parameters"][name][field] = load_set_value(key, value);
    }
    return;
  }
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) chain.push_back(chain.back()[parts[i]]);
  chain.back()[parts.back()] = load_set_value(key, value);
}

}  // namespace gaitid::config
