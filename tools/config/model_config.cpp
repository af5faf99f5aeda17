#include "model_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "gaitid/identify/parameter_registry.hpp"

namespace gaitid::config {

namespace {
using identify::ModelOptions;

/// The model's options that are not fit parameters, with their fields (numbers in SI).
struct Option {
  const char* key;
  double& (*field)(ModelOptions& o);
};
const std::vector<Option>& number_options() {
  static const std::vector<Option> v = {
      {"output_dt", [](ModelOptions& o) -> double& { return o.output_dt; }},
      {"smoothing_deg", [](ModelOptions& o) -> double& { return o.smoothing_deg; }},
      {"end_trim", [](ModelOptions& o) -> double& { return o.end_trim; }},
      {"initial_window", [](ModelOptions& o) -> double& { return o.initial_window; }},
      {"contact.heel.v_impact_min", [](ModelOptions& o) -> double& { return o.heel.v_impact_min; }},
      {"contact.heel.vT_ref_min", [](ModelOptions& o) -> double& { return o.heel.vT_ref_min; }},
      {"contact.heel.pad_depth", [](ModelOptions& o) -> double& { return o.heel_pad_depth; }},
      {"contact.forefoot.v_impact_min", [](ModelOptions& o) -> double& { return o.forefoot.v_impact_min; }},
      {"contact.forefoot.vT_ref_min", [](ModelOptions& o) -> double& { return o.forefoot.vT_ref_min; }},
      {"integrator.rtol", [](ModelOptions& o) -> double& { return o.integrator.rtol; }},
      {"integrator.atol", [](ModelOptions& o) -> double& { return o.integrator.atol; }},
      {"integrator.atol_tangential", [](ModelOptions& o) -> double& { return o.integrator.atol_tangential; }},
      {"integrator.max_step", [](ModelOptions& o) -> double& { return o.integrator.max_step; }},
  };
  return v;
}
/// Options of other types (read one by one below).
const std::vector<std::string> kOtherOptions = {"free", "law", "afo.worn", "integrator.max_steps", "other_foot", "initial_height",
                                                "contact.heel.friction", "contact.forefoot.friction"};

/// Every leaf key of the model section, dotted.
const std::vector<std::string>& leaf_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const auto& p : identify::parameter_table()) k.push_back(p.name);
    for (const auto& o : number_options()) k.push_back(o.key);
    for (const auto& o : kOtherOptions) k.push_back(o);
    return k;
  }();
  return keys;
}

/// The keys directly under `path` ("" = the section itself), in first-seen order.
std::vector<std::string> children(const std::string& path) {
  std::vector<std::string> out;
  const std::string prefix = path.empty() ? "" : path + ".";
  for (const auto& k : leaf_keys()) {
    if (k.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = k.substr(prefix.size());
    const std::string child = rest.substr(0, rest.find('.'));
    if (std::find(out.begin(), out.end(), child) == out.end()) out.push_back(child);
  }
  return out;
}

bool is_leaf(const std::string& k) { return std::find(leaf_keys().begin(), leaf_keys().end(), k) != leaf_keys().end(); }

core::ContactLaw read_law(const YamlReader& y, const std::string& s) {
  if (s == "source") return core::ContactLaw::Source;
  if (s == "hunt_crossley") return core::ContactLaw::HuntCrossley;
  if (s == "lankarani_nikravesh") return core::ContactLaw::LankaraniNikravesh;
  if (s == "flores") return core::ContactLaw::Flores;
  if (s == "restitution") return core::ContactLaw::Restitution;
  y.fail("model.law", "expected source, hunt_crossley, lankarani_nikravesh, flores or restitution, found '" + s + "'");
}

void read_node(const YamlReader& y, const YAML::Node& node, const std::string& path, ModelOptions& m, std::set<std::string>& given) {
  const std::string where = path.empty() ? "model" : "model." + path;
  if (path == "midfoot" && node.IsScalar())
    y.fail(where, "expected {cN: N/m^n, radius: m} (the midfoot sphere, put on by this key), found '" + node.Scalar() + "'");
  y.keys(node, where, children(path));
  for (const auto& kv : node) {
    const std::string k = (path.empty() ? "" : path + ".") + kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    const std::string key = "model." + k;
    if (const identify::ParameterInfo* p = identify::find_parameter(k)) {
      p->field(m) = y.num(v, key);
      given.insert(k);
      if (p->switches_on == &ModelOptions::midfoot) m.midfoot = true;  // the AFO is put on by afo.worn alone
      continue;
    }
    const auto opt = std::find_if(number_options().begin(), number_options().end(), [&](const Option& o) { return k == o.key; });
    if (opt != number_options().end()) {
      opt->field(m) = y.num(v, key);
    } else if (k == "free") {
      // A scalar (free: ankle_r) is not a list of one: yaml-cpp would give it size 0, an empty list.
      if (!v.IsSequence())
        y.fail(key, "expected a list of coordinate names ([ankle_*, mtp_r]), found " +
                        (v.IsScalar() ? "the single value '" + v.Scalar() + "' (write [" + v.Scalar() + "])" : std::string("a mapping")));
      m.free_coordinates.clear();
      for (std::size_t i = 0; i < v.size(); ++i) m.free_coordinates.push_back(y.str(v[i], "model.free"));
    } else if (k == "law") {
      m.heel.law = m.forefoot.law = read_law(y, y.str(v, "model.law"));
    } else if (k == "afo.worn") {
      m.afo = y.flag(v, key);
    } else if (k == "integrator.max_steps") {
      // Fewer than 100 steps cannot integrate a stance (every simulation would fail).
      m.integrator.max_steps = static_cast<long>(y.count(v, key, 100, 1000000000));
    } else if (k == "other_foot") {
      m.other_foot = y.str(v, key);
      if (m.other_foot != "contact" && m.other_foot != "measured") y.fail(key, "expected contact or measured, found '" + m.other_foot + "'");
    } else if (k == "initial_height") {
      m.initial_height = y.str(v, key);
      if (m.initial_height != "measured" && m.initial_height != "stance_contact")
        y.fail(key, "expected measured or stance_contact, found '" + m.initial_height + "'");
    } else if (k == "contact.heel.friction" || k == "contact.forefoot.friction") {
      const std::string f = y.str(v, key);
      core::ContactParams& cp = k == "contact.heel.friction" ? m.heel : m.forefoot;
      if (f == "stick_slip") cp.friction = core::FrictionLaw::StickSlip;
      else if (f == "regularized") cp.friction = core::FrictionLaw::Regularized;
      else y.fail(key, "expected stick_slip or regularized, found '" + f + "'");
    } else if (!is_leaf(k)) {
      read_node(y, v, k, m, given);
    }
  }
}

}  // namespace

void read_model(const YamlReader& y, const YAML::Node& model, ModelOptions& m, std::set<std::string>& given) {
  read_node(y, model, "", m, given);
  if (!(m.output_dt > 0) || !std::isfinite(m.output_dt)) y.fail("model.output_dt", "expected a number > 0, found " + number_text(m.output_dt));
}

std::string model_key_text(const std::string& parameter, double si_value) {
  const identify::ParameterInfo* p = identify::find_parameter(parameter);
  return "model." + parameter + ": " + number_text(si_value) + (p ? " (" + p->unit + ")" : "");
}

void read_deprecated_extensions(const YamlReader& y, const YAML::Node& E, ModelOptions& m, const std::set<std::string>& given,
                                std::vector<std::string>& deprecations) {
  // extensions.<name>.<key> (display units): switch a catalogue entry on in the model, as model.<parameter> does.
  std::vector<std::string> names;
  for (const auto& e : identify::extension_catalogue()) names.push_back(e.name);
  y.keys(E, "extensions", names);
  for (const auto& kv : E) {
    const std::string n = kv.first.as<std::string>();
    const identify::Extension& e = identify::find_extension(n);
    const std::string key = "extensions." + n;
    std::vector<std::string> keys{e.parameter.key};
    for (const auto& x : e.extra_keys) keys.push_back(x.key);
    y.keys(kv.second, key, keys);
    auto deprecated = [&](const std::string& k, const std::string& parameter, double si) {
      if (given.count(parameter)) y.fail(key + "." + k, "sets " + parameter + ", which model." + parameter + " sets too: keep model." + parameter);
      deprecations.push_back(y.path + ": " + key + "." + k + " is deprecated (read in this release, not in the next): write " +
                             model_key_text(parameter, si));
    };
    for (const auto& x : e.extra_keys)
      if (kv.second[x.key]) {
        const double v = y.num(kv.second[x.key], key + "." + x.key) * x.to_model;
        deprecated(x.key, x.parameter, v);
        identify::find_parameter(x.parameter)->field(m) = v;
      }
    if (!kv.second[e.parameter.key]) y.fail(key, "expected '" + e.parameter.key + "' (" + e.parameter.unit + ")");
    const double v = y.num(kv.second[e.parameter.key], key + "." + e.parameter.key);
    deprecated(e.parameter.key, e.parameter.parameter, v * e.parameter.to_model);
    identify::enable_extension(m, e, v);
  }
}

}  // namespace gaitid::config
