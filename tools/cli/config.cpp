#include "config.hpp"

#include <filesystem>
#include <set>
#include <sstream>

namespace gaitid::cli {

namespace fs = std::filesystem;

namespace {
std::string where(const Config& c, const std::string& key) { return c.path + ": " + key; }

void check_keys(const Config& c, const YAML::Node& node, const std::string& prefix, const std::vector<std::string>& allowed) {
  if (!node.IsMap()) throw ConfigError(where(c, prefix) + ": expected a mapping");
  for (const auto& kv : node) {
    const std::string k = kv.first.as<std::string>();
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == k;
    if (!ok) {
      std::vector<std::string> full;
      for (const auto& a : allowed) full.push_back(a);
      throw ConfigError(where(c, prefix.empty() ? k : prefix + "." + k) + ": unknown key (did you mean '" +
                        (prefix.empty() ? "" : prefix + ".") + identify::closest_name(k, full) + "'?)");
    }
  }
}

double num(const Config& c, const YAML::Node& n, const std::string& key) {
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    throw ConfigError(where(c, key) + ": expected a number, found '" + (n.IsScalar() ? n.Scalar() : std::string("a structure")) + "'");
  }
}

bool boolean(const Config& c, const YAML::Node& n, const std::string& key) {
  if (n.IsScalar()) {
    const std::string v = n.Scalar();
    if (v == "true" || v == "yes" || v == "on") return true;
    if (v == "false" || v == "no" || v == "off") return false;
  }
  throw ConfigError(where(c, key) + ": expected true or false, found '" + (n.IsScalar() ? n.Scalar() : std::string("a structure")) + "'");
}

std::string str(const Config& c, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) throw ConfigError(where(c, key) + ": expected a string");
  return n.Scalar();
}

void set_dotted(YAML::Node root, const std::string& key, const std::string& value) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  std::string p;
  while (std::getline(ss, p, '.')) parts.push_back(p);
  // synthetic.truth.<name>: the truth's parameter names contain dots (afo.k), keep them whole.
  if (parts.size() >= 4 && parts[0] == "synthetic" && parts[1] == "truth") {
    std::string name;
    for (std::size_t i = 2; i < parts.size(); ++i) name += (i > 2 ? "." : "") + parts[i];
    root["synthetic"]["truth"][name] = YAML::Load(value);
    return;
  }
  // Parameter names contain dots: parameters.<name>.<field> keeps <name> whole.
  if (parts.size() >= 3 && (parts[0] == "parameters" || parts[0] == "truth")) {
    std::string name;
    for (std::size_t i = 1; i + 1 < parts.size(); ++i) name += (i > 1 ? "." : "") + parts[i];
    const std::string field = parts.back();
    if (parts[0] == "truth") {
      name += "." + field;
      root["synthetic"]["truth"][name] = YAML::Load(value);
    } else {
      root["parameters"][name][field] = YAML::Load(value);
    }
    return;
  }
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) chain.push_back(chain.back()[parts[i]]);
  chain.back()[parts.back()] = YAML::Load(value);
}

void read_contact(const Config& c, const YAML::Node& n, const std::string& key, core::ContactParams& p) {
  check_keys(c, n, key, {"cN", "n", "e", "cT", "nT", "eT", "mu_st", "mu_sl", "v_impact_min", "vT_ref_min", "friction", "v_t", "mu_v"});
  auto get = [&](const char* f, double& v) { if (n[f]) v = num(c, n[f], key + "." + f); };
  get("cN", p.cN); get("n", p.n); get("e", p.e); get("cT", p.cT); get("nT", p.nT); get("eT", p.eT);
  get("mu_st", p.mu_st); get("mu_sl", p.mu_sl); get("v_impact_min", p.v_impact_min); get("vT_ref_min", p.vT_ref_min);
  get("v_t", p.v_t); get("mu_v", p.mu_v);
  if (n["friction"]) {
    const std::string f = str(c, n["friction"], key + ".friction");
    if (f == "stick_slip") p.friction = core::FrictionLaw::StickSlip;
    else if (f == "regularized") p.friction = core::FrictionLaw::Regularized;
    else throw ConfigError(where(c, key + ".friction") + ": expected stick_slip or regularized, found '" + f + "'");
  }
}

core::ContactLaw read_law(const Config& c, const std::string& s) {
  if (s == "source") return core::ContactLaw::Source;
  if (s == "hunt_crossley") return core::ContactLaw::HuntCrossley;
  if (s == "lankarani_nikravesh") return core::ContactLaw::LankaraniNikravesh;
  if (s == "flores") return core::ContactLaw::Flores;
  if (s == "restitution") return core::ContactLaw::Restitution;
  throw ConfigError(where(c, "model.law") + ": expected source, hunt_crossley, lankarani_nikravesh, flores or restitution, found '" + s + "'");
}
}  // namespace

Config load_config(const std::string& path, const std::vector<std::string>& overrides) {
  Config c;
  c.path = path;
  if (!fs::exists(path)) throw ConfigError(path + ": config file does not exist");
  try {
    c.root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": line " + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  c.dir = fs::path(path).parent_path().string();
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw ConfigError("--set " + o + ": expected dotted.key=value");
    set_dotted(c.root, o.substr(0, eq), o.substr(eq + 1));
  }
  const YAML::Node& R = c.root;
  check_keys(c, R, "", {"trial", "model", "parameters", "search", "objective", "synthetic", "extensions", "diagnose", "report"});
  c.trial_spec.config_path = c.path;
  c.trial_spec.config_dir = c.dir;
  if (R["trial"]) {
    try {
      c.trial_spec = parse_trial_spec(R["trial"], c.path, c.dir);
    } catch (const std::runtime_error& e) {
      throw ConfigError(e.what());
    }
    c.trial_files = c.trial_spec.csv_files;
    c.stance_side = c.trial_spec.stance_side;
    c.trial_name = c.trial_spec.name;
  }
  identify::ModelOptions& m = c.model;
  if (R["model"]) {
    const YAML::Node& M = R["model"];
    check_keys(c, M, "model", {"free", "law", "contact", "metatarsal", "afo", "alpha", "output_dt", "integrator",
                               "smoothing_deg", "moment_delay", "ground_offset", "midfoot", "end_trim", "initial_window", "other_foot", "initial_height"});
    if (M["free"]) {
      m.free_coordinates.clear();
      for (std::size_t i = 0; i < M["free"].size(); ++i) m.free_coordinates.push_back(str(c, M["free"][i], "model.free"));
    }
    if (M["law"]) m.heel.law = m.forefoot.law = read_law(c, str(c, M["law"], "model.law"));
    if (M["contact"]) {
      check_keys(c, M["contact"], "model.contact", {"heel", "forefoot"});
      if (M["contact"]["heel"]) read_contact(c, M["contact"]["heel"], "model.contact.heel", m.heel);
      if (M["contact"]["forefoot"]) read_contact(c, M["contact"]["forefoot"], "model.contact.forefoot", m.forefoot);
    }
    if (M["metatarsal"]) {
      check_keys(c, M["metatarsal"], "model.metatarsal", {"k", "c"});
      if (M["metatarsal"]["k"]) m.metatarsal_k = num(c, M["metatarsal"]["k"], "model.metatarsal.k");
      if (M["metatarsal"]["c"]) m.metatarsal_c = num(c, M["metatarsal"]["c"], "model.metatarsal.c");
    }
    if (M["afo"]) {
      const YAML::Node& A = M["afo"];
      check_keys(c, A, "model.afo", {"worn", "k", "k_pf", "c", "theta0"});
      if (A["worn"]) m.afo = A["worn"].as<bool>();
      if (A["k"]) m.afo_k = num(c, A["k"], "model.afo.k");
      if (A["k_pf"]) m.afo_k_pf = num(c, A["k_pf"], "model.afo.k_pf");
      if (A["c"]) m.afo_c = num(c, A["c"], "model.afo.c");
      if (A["theta0"]) m.afo_theta0 = num(c, A["theta0"], "model.afo.theta0");
    }
    if (M["alpha"]) m.alpha = num(c, M["alpha"], "model.alpha");
    if (M["output_dt"]) m.output_dt = num(c, M["output_dt"], "model.output_dt");
    if (M["smoothing_deg"]) m.smoothing_deg = num(c, M["smoothing_deg"], "model.smoothing_deg");
    if (M["end_trim"]) m.end_trim = num(c, M["end_trim"], "model.end_trim");
    if (M["initial_window"]) m.initial_window = num(c, M["initial_window"], "model.initial_window");
    if (M["initial_height"]) m.initial_height = str(c, M["initial_height"], "model.initial_height");
    if (M["other_foot"]) {
      m.other_foot = str(c, M["other_foot"], "model.other_foot");
      if (m.other_foot != "contact" && m.other_foot != "measured")
        throw ConfigError(where(c, "model.other_foot") + ": expected contact or measured, found '" + m.other_foot + "'");
    }
    if (M["moment_delay"]) m.moment_delay = num(c, M["moment_delay"], "model.moment_delay");
    if (M["ground_offset"]) m.ground_offset = num(c, M["ground_offset"], "model.ground_offset");
    if (M["integrator"]) {
      const YAML::Node& I = M["integrator"];
      check_keys(c, I, "model.integrator", {"rtol", "atol", "atol_tangential", "max_steps", "max_step"});
      if (I["rtol"]) m.integrator.rtol = num(c, I["rtol"], "model.integrator.rtol");
      if (I["atol"]) m.integrator.atol = num(c, I["atol"], "model.integrator.atol");
      if (I["atol_tangential"]) m.integrator.atol_tangential = num(c, I["atol_tangential"], "model.integrator.atol_tangential");
      if (I["max_steps"]) m.integrator.max_steps = static_cast<long>(num(c, I["max_steps"], "model.integrator.max_steps"));
      if (I["max_step"]) m.integrator.max_step = num(c, I["max_step"], "model.integrator.max_step");
    }
    if (!(m.output_dt > 0)) throw ConfigError(where(c, "model.output_dt") + ": expected > 0");
  }
  if (R["extensions"]) {
    // extensions.<name>.<parameter>: switch a catalogue entry on in the model (and so in simulate's truth).
    const YAML::Node& E = R["extensions"];
    std::vector<std::string> names;
    for (const auto& e : identify::extension_catalogue()) names.push_back(e.name);
    check_keys(c, E, "extensions", names);
    for (const auto& kv : E) {
      const std::string n = kv.first.as<std::string>();
      const identify::Extension& e = identify::find_extension(n);
      const std::string key = "extensions." + n;
      std::vector<std::string> keys{e.parameter.key};
      if (n == "midfoot_contact") keys.push_back("radius_mm");
      check_keys(c, kv.second, key, keys);
      if (n == "midfoot_contact" && kv.second["radius_mm"])
        m.midfoot_radius = num(c, kv.second["radius_mm"], key + ".radius_mm") * 1e-3;
      if (!kv.second[e.parameter.key]) throw ConfigError(where(c, key) + ": expected '" + e.parameter.key + "' (" + e.parameter.unit + ")");
      const double v = num(c, kv.second[e.parameter.key], key + "." + e.parameter.key);
      identify::enable_extension(m, e, v);
    }
  }
  if (R["parameters"]) {
    const YAML::Node& P = R["parameters"];
    if (!P.IsMap()) throw ConfigError(where(c, "parameters") + ": expected a mapping of parameter names");
    for (const auto& kv : P) {
      identify::ParameterSpec s;
      s.name = kv.first.as<std::string>();
      const std::string key = "parameters." + s.name;
      if (const std::string e = identify::parameter_name_error(s.name); !e.empty()) throw ConfigError(where(c, key) + ": " + e);
      const YAML::Node& v = kv.second;
      check_keys(c, v, key, {"initial", "lower", "upper", "fixed", "log"});
      s.initial = v["initial"] ? num(c, v["initial"], key + ".initial") : identify::get_parameter(m, identify::split_trial_suffix(s.name));
      s.fixed = v["fixed"] ? v["fixed"].as<bool>() : false;
      s.log_scale = v["log"] ? v["log"].as<bool>() : false;
      s.lower = v["lower"] ? num(c, v["lower"], key + ".lower") : s.initial;
      s.upper = v["upper"] ? num(c, v["upper"], key + ".upper") : s.initial;
      if (!s.fixed && (!v["lower"] || !v["upper"])) throw ConfigError(where(c, key) + ": a free parameter needs lower and upper");
      c.parameters.push_back(s);
    }
    try {
      identify::validate(c.parameters);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(c.path + ": " + e.what());
    }
  }
  if (R["search"]) {
    const YAML::Node& S = R["search"];
    check_keys(c, S, "search", {"global", "local", "starts", "max_evals", "local_max_evals", "max_time_s", "xtol_rel", "ftol_abs", "seed", "threads"});
    auto& s = c.search;
    if (S["global"]) s.global = str(c, S["global"], "search.global");
    if (S["local"]) s.local = str(c, S["local"], "search.local");
    if (S["starts"]) s.starts = static_cast<int>(num(c, S["starts"], "search.starts"));
    if (S["max_evals"]) s.max_evals = static_cast<int>(num(c, S["max_evals"], "search.max_evals"));
    if (S["local_max_evals"]) s.local_max_evals = static_cast<int>(num(c, S["local_max_evals"], "search.local_max_evals"));
    if (S["max_time_s"]) s.max_time_s = num(c, S["max_time_s"], "search.max_time_s");
    if (S["xtol_rel"]) s.xtol_rel = num(c, S["xtol_rel"], "search.xtol_rel");
    if (S["ftol_abs"]) s.ftol_abs = num(c, S["ftol_abs"], "search.ftol_abs");
    if (S["seed"]) s.seed = static_cast<unsigned>(num(c, S["seed"], "search.seed"));
    if (S["threads"]) s.threads = static_cast<int>(num(c, S["threads"], "search.threads"));
    const std::set<std::string> globals{"lhs", "crs2", "mlsl", "isres", "none"}, locals{"bobyqa", "sbplx", "neldermead", "lm"};
    if (!globals.count(s.global)) throw ConfigError(where(c, "search.global") + ": expected lhs, crs2, mlsl, isres or none, found '" + s.global + "'");
    if (!locals.count(s.local)) throw ConfigError(where(c, "search.local") + ": expected bobyqa, sbplx, neldermead or lm, found '" + s.local + "'");
  }
  if (R["objective"]) {
    const YAML::Node& O = R["objective"];
    check_keys(c, O, "objective", {"failure_penalty_deg", "ankle", "grf_y", "grf_x", "weighting", "grf_weight"});
    if (O["grf_weight"])
      throw ConfigError(where(c, "objective.grf_weight") + ": replaced by objective.grf_y: {sigma_bw: S} (the vertical force's residual scale "
                                                             "as a fraction of body weight; with weighting: likelihood only its starting value)");
    if (O["failure_penalty_deg"]) c.objective.failure_penalty_deg = num(c, O["failure_penalty_deg"], "objective.failure_penalty_deg");
    for (const auto& [key, unit, ch] : {std::tuple<const char*, const char*, identify::ChannelOptions*>{"ankle", "sigma_deg", &c.objective.ankle},
                                        {"grf_y", "sigma_bw", &c.objective.grf_y}, {"grf_x", "sigma_bw", &c.objective.grf_x}}) {
      if (!O[key]) continue;
      const std::string k = std::string("objective.") + key;
      check_keys(c, O[key], k, {"use", unit});
      ch->use = true;
      if (O[key]["use"]) ch->use = boolean(c, O[key]["use"], k + ".use");
      if (O[key][unit]) ch->sigma = num(c, O[key][unit], k + "." + unit);
      if (!(ch->sigma > 0.0) || !std::isfinite(ch->sigma))
        throw ConfigError(where(c, k + "." + unit) + ": expected a number > 0, found " + std::to_string(ch->sigma));
    }
    if (!c.objective.ankle.use) throw ConfigError(where(c, "objective.ankle.use") + ": the stance ankle angle is always fitted");
    if (O["weighting"]) {
      c.objective.weighting = str(c, O["weighting"], "objective.weighting");
      if (c.objective.weighting != "fixed" && c.objective.weighting != "likelihood")
        throw ConfigError(where(c, "objective.weighting") + ": expected fixed or likelihood, found '" + c.objective.weighting + "'");
    }
  }
  if (R["report"]) {
    check_keys(c, R["report"], "report", {"profile_max_free", "profile_inner_evals", "uncertainty"});
    if (R["report"]["uncertainty"]) {
      c.report.uncertainty = str(c, R["report"]["uncertainty"], "report.uncertainty");
      if (c.report.uncertainty != "auto" && c.report.uncertainty != "white" && c.report.uncertainty != "ar1" && c.report.uncertainty != "newey_west")
        throw ConfigError(where(c, "report.uncertainty") + ": expected auto, white, ar1 or newey_west, found '" + c.report.uncertainty + "'");
    }
    if (R["report"]["profile_max_free"]) {
      const double v = num(c, R["report"]["profile_max_free"], "report.profile_max_free");
      if (!(v >= 0)) throw ConfigError(where(c, "report.profile_max_free") + ": expected a count >= 0, found " + std::to_string(v));
      c.report.profile_max_free = static_cast<int>(v);
    }
    if (R["report"]["profile_inner_evals"]) {
      const double v = num(c, R["report"]["profile_inner_evals"], "report.profile_inner_evals");
      if (!(v >= 1)) throw ConfigError(where(c, "report.profile_inner_evals") + ": expected a count >= 1, found " + std::to_string(v));
      c.report.profile_inner_evals = static_cast<int>(v);
    }
  }
  if (R["diagnose"]) {
    const YAML::Node& D = R["diagnose"];
    check_keys(c, D, "diagnose", {"candidates", "min_delta_bic", "lrt_alpha", "noise_deg", "profile_points", "iterations", "heldout"});
    auto& d = c.diagnose;
    if (D["candidates"]) {
      for (std::size_t i = 0; i < D["candidates"].size(); ++i) {
        const std::string n = str(c, D["candidates"][i], "diagnose.candidates");
        try {
          identify::find_extension(n);
        } catch (const std::invalid_argument& e) {
          throw ConfigError(where(c, "diagnose.candidates") + ": " + e.what());
        }
        d.candidates.push_back(n);
      }
    }
    if (D["min_delta_bic"]) d.min_delta_bic = num(c, D["min_delta_bic"], "diagnose.min_delta_bic");
    if (D["lrt_alpha"]) d.lrt_alpha = num(c, D["lrt_alpha"], "diagnose.lrt_alpha");
    if (D["noise_deg"]) d.noise_deg = num(c, D["noise_deg"], "diagnose.noise_deg");
    if (D["profile_points"]) d.profile_points = static_cast<int>(num(c, D["profile_points"], "diagnose.profile_points"));
    if (D["iterations"]) d.refit.local_max_evals = static_cast<int>(num(c, D["iterations"], "diagnose.iterations"));
    if (D["heldout"])
      for (std::size_t i = 0; i < D["heldout"].size(); ++i)
        c.diagnose_heldout.push_back(static_cast<int>(num(c, D["heldout"][i], "diagnose.heldout")));
    if (!(d.lrt_alpha > 0 && d.lrt_alpha < 1)) throw ConfigError(where(c, "diagnose.lrt_alpha") + ": expected a number in (0, 1)");
    if (d.profile_points < 3) throw ConfigError(where(c, "diagnose.profile_points") + ": expected at least 3");
  }
  if (R["synthetic"]) {
    const YAML::Node& Y = R["synthetic"];
    check_keys(c, Y, "synthetic", {"base", "pattern", "truth", "noise_deg", "seed"});
    if (Y["base"]) {
      c.synthetic_base = str(c, Y["base"], "synthetic.base");
      if (c.synthetic_base != "pattern" && c.synthetic_base != "trial")
        throw ConfigError(where(c, "synthetic.base") + ": expected pattern (gaitid's gait pattern) or trial (the config's trial), found '" +
                          c.synthetic_base + "'");
      if (c.synthetic_base == "trial" && Y["pattern"])
        throw ConfigError(where(c, "synthetic.pattern") + ": base: trial takes the kinematics from the trial section, not a pattern");
      if (c.synthetic_base == "trial" && !R["trial"])
        throw ConfigError(where(c, "synthetic.base") + ": base: trial needs a trial section");
    }
    if (Y["pattern"]) {
      const YAML::Node& P = Y["pattern"];
      check_keys(c, P, "synthetic.pattern", {"period", "stance_fraction", "belt_speed", "mass", "height", "rate", "peak_moment_per_kg", "load_fraction", "consistent", "swing_clearance"});
      auto& p = c.pattern;
      auto get = [&](const char* f, double& v) { if (P[f]) v = num(c, P[f], std::string("synthetic.pattern.") + f); };
      get("period", p.period); get("stance_fraction", p.stance_fraction); get("belt_speed", p.belt_speed);
      get("mass", p.mass); get("height", p.height); get("rate", p.rate); get("peak_moment_per_kg", p.peak_moment_per_kg);
      get("load_fraction", p.load_fraction);
      get("swing_clearance", p.swing_clearance);
      if (P["consistent"]) {
        try {
          p.consistent = P["consistent"].as<bool>();
        } catch (const YAML::Exception&) {
          throw ConfigError(where(c, "synthetic.pattern.consistent") + ": expected true or false, found '" +
                            (P["consistent"].IsScalar() ? P["consistent"].Scalar() : std::string("a structure")) + "'");
        }
      }
    }
    if (Y["truth"]) {
      for (const auto& kv : Y["truth"]) {
        const std::string n = kv.first.as<std::string>();
        const auto& known = identify::known_parameter_names();
        if (std::find(known.begin(), known.end(), n) == known.end())
          throw ConfigError(where(c, "synthetic.truth." + n) + ": unknown parameter (did you mean '" + identify::closest_name(n, known) + "'?)");
        c.truth.emplace_back(n, num(c, kv.second, "synthetic.truth." + n));
      }
    }
    if (Y["noise_deg"]) c.noise_deg = num(c, Y["noise_deg"], "synthetic.noise_deg");
    if (Y["seed"]) c.synthetic_seed = static_cast<unsigned>(num(c, Y["seed"], "synthetic.seed"));
  }
  return c;
}

}  // namespace gaitid::cli
