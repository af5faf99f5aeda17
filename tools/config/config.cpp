#include "config.hpp"

#include <cmath>
#include <tuple>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <limits>
#include <set>

#include "gaitid/identify/optimizer.hpp"
#include "gaitid/identify/parameter_registry.hpp"
#include "model_config.hpp"
#include "trial_config.hpp"

namespace gaitid::config {

namespace fs = std::filesystem;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr long long kMaxCount = 100000000;   ///< evaluations, starts, points: 1e8 is days of simulations
constexpr long long kMaxSeed = 4294967295LL;  ///< seeds are 32-bit unsigned
constexpr double kMaxRateHz = 100000.0;       ///< a synthetic pattern's sample rate
}  // namespace

Config load_config(const std::string& path, const std::vector<std::string>& overrides) {
  Config c;
  c.path = path;
  if (!fs::exists(path)) throw ConfigError(path + ": config file does not exist");
  if (!fs::is_regular_file(path)) throw ConfigError(path + ": expected a YAML config file, found " + (fs::is_directory(path) ? "a directory" : "not a regular file"));
  try {
    c.root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": line " + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  } catch (const std::exception& e) {
    throw ConfigError(path + ": cannot read the config file (" + e.what() + ")");
  }
  c.dir = fs::path(path).parent_path().string();
  YamlReader y{c.path, {}};
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw ConfigError("--set " + o + ": expected dotted.key=value");
    try {
      set_dotted(c.root, o.substr(0, eq), o.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw ConfigError("--set " + o + ": cannot set this key in " + path + " (" + e.msg + ")");
    }
    y.overridden.push_back(o.substr(0, eq));
  }
  try {
    read_config(c, y);
  } catch (const YAML::Exception& e) {
    // yaml-cpp's own message (a conversion it refused): with the file and the line it came from.
    throw ConfigError(path + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return c;
}

namespace {
/// A model value outside its physical range, against the row's range (identify::model_option_problems),
/// named with the config file.
void check_model(const Config& c, const YamlReader& y) {
  const auto problems = identify::model_option_problems(c.model, c.stance_side);
  if (!problems.empty()) y.fail(problems.front().key, "expected " + problems.front().expected + ", found " + problems.front().found);
  for (const auto& s : c.parameters) {
    const identify::ParameterInfo* p = identify::find_parameter(identify::split_trial_suffix(s.name));
    if (!p) continue;
    for (const auto& [field, v] : {std::pair<const char*, double>{"initial", s.initial}, {"lower", s.lower}, {"upper", s.upper}})
      if (!p->range.contains(v))
        y.fail("parameters." + s.name + "." + field, "expected " + p->range.text() + " (model." + p->name + "'s physical range), found " +
                                                           identify::value_text(v));
  }
}
}  // namespace

void read_config(Config& c, const YamlReader& y) {
  const YAML::Node& R = c.root;
  y.keys(R, "", {"trial", "model", "parameters", "search", "objective", "synthetic", "extensions", "diagnose", "report"});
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
  std::set<std::string> given;  // parameters set under model:
  if (R["model"]) read_model(y, R["model"], m, given);
  if (R["extensions"]) read_deprecated_extensions(y, R["extensions"], m, given, c.deprecations);
  for (const auto& d : c.deprecations) std::cerr << "gaitid: warning: " << d << "\n";
  if (R["parameters"]) {
    const YAML::Node& P = R["parameters"];
    if (!P.IsMap()) y.fail("parameters", "expected a mapping of parameter names");
    for (const auto& kv : P) {
      identify::ParameterSpec s;
      s.name = kv.first.as<std::string>();
      const std::string key = "parameters." + s.name;
      if (const std::string e = identify::parameter_name_error(s.name); !e.empty()) y.fail(key, e);
      const YAML::Node& v = kv.second;
      y.keys(v, key, {"initial", "lower", "upper", "fixed", "log"});
      s.initial = v["initial"] ? y.num(v["initial"], key + ".initial") : identify::get_parameter(m, identify::split_trial_suffix(s.name));
      s.fixed = v["fixed"] ? y.flag(v["fixed"], key + ".fixed") : false;
      // Without `log:`, a free parameter takes the registry's transform (log for stiffnesses, linear otherwise).
      s.log_scale = v["log"] ? y.flag(v["log"], key + ".log")
                             : !s.fixed && identify::find_parameter(identify::split_trial_suffix(s.name))->log_default;
      s.lower = v["lower"] ? y.num(v["lower"], key + ".lower") : s.initial;
      s.upper = v["upper"] ? y.num(v["upper"], key + ".upper") : s.initial;
      if (!s.fixed && (!v["lower"] || !v["upper"])) y.fail(key, "a free parameter needs lower and upper");
      c.parameters.push_back(s);
    }
    try {
      identify::validate(c.parameters);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(c.path + ": " + e.what());
    }
  }
  check_model(c, y);
  if (R["search"]) {
    const YAML::Node& S = R["search"];
    y.keys(S, "search", {"global", "local", "starts", "max_evals", "local_max_evals", "max_time_s", "xtol_rel", "ftol_abs", "seed", "threads", "jacobian"});
    auto& s = c.search;
    if (S["global"]) s.global = y.str(S["global"], "search.global");
    if (S["local"]) s.local = y.str(S["local"], "search.local");
    if (S["starts"]) s.starts = static_cast<int>(y.count(S["starts"], "search.starts", 1, kMaxCount));
    if (S["max_evals"]) s.max_evals = static_cast<int>(y.count(S["max_evals"], "search.max_evals", 1, kMaxCount));
    if (S["local_max_evals"]) s.local_max_evals = static_cast<int>(y.count(S["local_max_evals"], "search.local_max_evals", 1, kMaxCount));
    if (S["max_time_s"]) s.max_time_s = y.num_in(S["max_time_s"], "search.max_time_s", 0.0, kInf);
    if (S["xtol_rel"]) s.xtol_rel = y.num_in(S["xtol_rel"], "search.xtol_rel", 0.0, kInf);
    if (S["ftol_abs"]) s.ftol_abs = y.num_in(S["ftol_abs"], "search.ftol_abs", 0.0, kInf);
    if (S["seed"]) s.seed = static_cast<unsigned>(y.count(S["seed"], "search.seed", 0, kMaxSeed));
    if (S["threads"]) s.threads = static_cast<int>(y.count(S["threads"], "search.threads", 0, kMaxThreads));
    if (S["jacobian"]) s.jacobian = y.str(S["jacobian"], "search.jacobian");
    const auto& globals = identify::global_search_names();
    const auto& locals = identify::local_optimizer_names();
    if (std::find(globals.begin(), globals.end(), s.global) == globals.end())
      y.fail("search.global", "expected " + identify::names_text(globals) + ", found '" + s.global + "'");
    if (std::find(locals.begin(), locals.end(), s.local) == locals.end())
      y.fail("search.local", "expected " + identify::names_text(locals) + ", found '" + s.local + "'");
    const auto& jacobians = identify::jacobian_names();
    if (std::find(jacobians.begin(), jacobians.end(), s.jacobian) == jacobians.end())
      y.fail("search.jacobian", "expected " + identify::names_text(jacobians) + ", found '" + s.jacobian + "'");
  }
  if (R["objective"]) {
    const YAML::Node& O = R["objective"];
    y.keys(O, "objective", {"failure_penalty_deg", "ankle", "grf_y", "grf_x", "weighting", "grf_weight"});
    if (O["grf_weight"])
      y.fail("objective.grf_weight", "replaced by objective.grf_y: {sigma_bw: S} (the vertical force's residual scale as a fraction of "
                                     "body weight; with weighting: likelihood only its starting value)");
    if (O["failure_penalty_deg"]) c.objective.failure_penalty_deg = y.num_above(O["failure_penalty_deg"], "objective.failure_penalty_deg", 0.0);
    for (const auto& [key, unit, ch] : {std::tuple<const char*, const char*, identify::ChannelOptions*>{"ankle", "sigma_deg", &c.objective.ankle},
                                        {"grf_y", "sigma_bw", &c.objective.grf_y}, {"grf_x", "sigma_bw", &c.objective.grf_x}}) {
      if (!O[key]) continue;
      const std::string k = std::string("objective.") + key;
      y.keys(O[key], k, {"use", unit});
      ch->use = true;
      if (O[key]["use"]) ch->use = y.flag(O[key]["use"], k + ".use");
      if (O[key][unit]) ch->sigma = y.num_above(O[key][unit], k + "." + unit, 0.0);
    }
    if (!c.objective.ankle.use) y.fail("objective.ankle.use", "the stance ankle angle is always fitted");
    if (O["weighting"]) {
      c.objective.weighting = y.str(O["weighting"], "objective.weighting");
      if (c.objective.weighting != "fixed" && c.objective.weighting != "likelihood")
        y.fail("objective.weighting", "expected fixed or likelihood, found '" + c.objective.weighting + "'");
    }
  }
  if (R["report"]) {
    y.keys(R["report"], "report", {"profile_max_free", "profile_inner_evals", "uncertainty"});
    if (R["report"]["uncertainty"]) {
      c.report.uncertainty = y.str(R["report"]["uncertainty"], "report.uncertainty");
      if (c.report.uncertainty != "auto" && c.report.uncertainty != "white" && c.report.uncertainty != "ar1" && c.report.uncertainty != "newey_west" &&
          c.report.uncertainty != "stride_jackknife")
        y.fail("report.uncertainty", "expected auto, white, ar1, newey_west or stride_jackknife, found '" + c.report.uncertainty + "'");
    }
    if (R["report"]["profile_max_free"])
      c.report.profile_max_free = static_cast<int>(y.count(R["report"]["profile_max_free"], "report.profile_max_free", 0, kMaxCount));
    if (R["report"]["profile_inner_evals"])
      c.report.profile_inner_evals = static_cast<int>(y.count(R["report"]["profile_inner_evals"], "report.profile_inner_evals", 1, kMaxCount));
  }
  if (R["diagnose"]) {
    const YAML::Node& D = R["diagnose"];
    y.keys(D, "diagnose", {"candidates", "min_delta_bic", "lrt_alpha", "noise_deg", "profile_points", "iterations", "heldout",
                                   "threshold", "bootstrap", "rounds", "uncertainty", "stride_check", "stride_check_early_stop",
                                   "metatarsal_check"});
    auto& d = c.diagnose;
    if (D["candidates"]) {
      if (!D["candidates"].IsSequence()) y.fail("diagnose.candidates", "expected a list of extension names, found '" + (D["candidates"].IsScalar() ? D["candidates"].Scalar() : std::string("a mapping")) + "'");
      for (std::size_t i = 0; i < D["candidates"].size(); ++i) {
        const std::string n = y.str(D["candidates"][i], "diagnose.candidates");
        try {
          identify::find_extension(n);
        } catch (const std::invalid_argument& e) {
          y.fail("diagnose.candidates", e.what());
        }
        d.candidates.push_back(n);
      }
    }
    if (D["min_delta_bic"]) d.min_delta_bic = y.num_in(D["min_delta_bic"], "diagnose.min_delta_bic", -kInf, kInf);
    if (D["lrt_alpha"]) d.lrt_alpha = y.num(D["lrt_alpha"], "diagnose.lrt_alpha");
    if (D["noise_deg"]) d.noise_deg = y.num_in(D["noise_deg"], "diagnose.noise_deg", 0.0, kInf);
    if (D["profile_points"]) d.profile_points = static_cast<int>(y.count(D["profile_points"], "diagnose.profile_points", 3, kMaxCount));
    if (D["iterations"]) d.refit.local_max_evals = static_cast<int>(y.count(D["iterations"], "diagnose.iterations", 1, kMaxCount));
    if (D["heldout"]) {
      if (!D["heldout"].IsSequence()) y.fail("diagnose.heldout", "expected a list of trial indices");
      for (std::size_t i = 0; i < D["heldout"].size(); ++i)
        c.diagnose_heldout.push_back(static_cast<int>(y.count(D["heldout"][i], "diagnose.heldout", 0, kMaxCount)));
    }
    // The verdict's threshold: bic (the fixed Delta BIC rule) or bootstrap (calibrated by null trials
    // simulated from the baseline fit; diagnose.bootstrap.{trials, seed, false_alarm}).
    std::string rule = "bic";
    if (D["threshold"]) rule = y.str(D["threshold"], "diagnose.threshold");
    if (rule != "bic" && rule != "bootstrap") y.fail("diagnose.threshold", "expected bic or bootstrap, found '" + rule + "'");
    if (D["bootstrap"]) {
      const YAML::Node& B = D["bootstrap"];
      y.keys(B, "diagnose.bootstrap", {"trials", "seed", "false_alarm"});
      if (B["trials"]) d.bootstrap_trials = static_cast<int>(y.count(B["trials"], "diagnose.bootstrap.trials", 0, kMaxCount));
      if (B["seed"]) d.bootstrap_seed = static_cast<unsigned>(y.count(B["seed"], "diagnose.bootstrap.seed", 0, 4294967295LL));
      if (B["false_alarm"]) d.false_alarm = y.num(B["false_alarm"], "diagnose.bootstrap.false_alarm");
      if (!(d.false_alarm > 0 && d.false_alarm < 1))
        y.fail("diagnose.bootstrap.false_alarm", "expected a number in (0, 1), found " + number_text(d.false_alarm));
      if (rule == "bootstrap" && d.bootstrap_trials < 20) y.fail("diagnose.bootstrap.trials", "expected at least 20");
    }
    if (rule == "bootstrap" && d.bootstrap_trials <= 0) d.bootstrap_trials = 400;
    if (rule == "bic") d.bootstrap_trials = 0;
    if (D["uncertainty"]) {
      d.uncertainty = y.str(D["uncertainty"], "diagnose.uncertainty");
      if (d.uncertainty != "auto" && d.uncertainty != "white" && d.uncertainty != "ar1")
        y.fail("diagnose.uncertainty", "expected auto, white or ar1, found '" + d.uncertainty + "'");
    }
    if (D["stride_check_early_stop"]) d.stride_check_early_stop = y.flag(D["stride_check_early_stop"], "diagnose.stride_check_early_stop");
    if (D["stride_check"]) {
      d.stride_check = y.str(D["stride_check"], "diagnose.stride_check");
      if (d.stride_check != "auto" && d.stride_check != "on" && d.stride_check != "off")
        y.fail("diagnose.stride_check", "expected auto, on or off, found '" + d.stride_check + "'");
    }
    if (D["metatarsal_check"]) {
      d.metatarsal_check = y.str(D["metatarsal_check"], "diagnose.metatarsal_check");
      if (d.metatarsal_check != "auto" && d.metatarsal_check != "off")
        y.fail("diagnose.metatarsal_check", "expected auto or off, found '" + d.metatarsal_check + "'");
    }
    if (D["rounds"]) d.max_rounds = static_cast<int>(y.count(D["rounds"], "diagnose.rounds", 1, 100));
    if (!(d.lrt_alpha > 0 && d.lrt_alpha < 1))
      y.fail("diagnose.lrt_alpha", "expected a number in (0, 1), found " + number_text(d.lrt_alpha));
  }
  if (R["synthetic"]) {
    const YAML::Node& Y = R["synthetic"];
    y.keys(Y, "synthetic", {"base", "pattern", "truth", "noise_deg", "seed"});
    if (Y["base"]) {
      c.synthetic_base = y.str(Y["base"], "synthetic.base");
      if (c.synthetic_base != "pattern" && c.synthetic_base != "trial")
        y.fail("synthetic.base", "expected pattern (gaitid's gait pattern) or trial (the config's trial), found '" +
                          c.synthetic_base + "'");
      if (c.synthetic_base == "trial" && Y["pattern"])
        y.fail("synthetic.pattern", "base: trial takes the kinematics from the trial section, not a pattern");
      if (c.synthetic_base == "trial" && !R["trial"])
        y.fail("synthetic.base", "base: trial needs a trial section");
    }
    if (Y["pattern"]) {
      const YAML::Node& P = Y["pattern"];
      y.keys(P, "synthetic.pattern", {"period", "stance_fraction", "belt_speed", "mass", "height", "rate", "peak_moment_per_kg", "load_fraction", "consistent", "swing_clearance"});
      auto& p = c.pattern;
      // (lower, upper], the lower end open where the value divides or scales a body.
      auto get = [&](const char* f, double& v, double lower, double upper, bool open) {
        if (!P[f]) return;
        const std::string k = std::string("synthetic.pattern.") + f;
        v = open ? y.num_above(P[f], k, lower, upper) : y.num_in(P[f], k, lower, upper);
      };
      get("period", p.period, 0.0, 100.0, true); get("stance_fraction", p.stance_fraction, 0.0, 1.0, true);
      get("belt_speed", p.belt_speed, -kInf, kInf, false);
      get("mass", p.mass, 0.0, 1000.0, true); get("height", p.height, 0.0, 3.0, true);
      get("rate", p.rate, 0.0, kMaxRateHz, true);  // samples per second: 1e9 would run for hours
      get("peak_moment_per_kg", p.peak_moment_per_kg, -kInf, kInf, false);
      get("load_fraction", p.load_fraction, 0.0, 1.0, false);
      get("swing_clearance", p.swing_clearance, -kInf, kInf, false);
      if (P["consistent"]) p.consistent = y.flag(P["consistent"], "synthetic.pattern.consistent");
    }
    if (Y["truth"]) {
      for (const auto& kv : Y["truth"]) {
        const std::string n = kv.first.as<std::string>();
        const auto& known = identify::known_parameter_names();
        if (std::find(known.begin(), known.end(), n) == known.end())
          y.fail("synthetic.truth." + n, "unknown parameter (did you mean '" + identify::closest_name(n, known) + "'?)");
        c.truth.emplace_back(n, y.num(kv.second, "synthetic.truth." + n));
      }
    }
    if (Y["noise_deg"]) c.noise_deg = y.num_in(Y["noise_deg"], "synthetic.noise_deg", 0.0, kInf);
    if (Y["seed"]) c.synthetic_seed = static_cast<unsigned>(y.count(Y["seed"], "synthetic.seed", 0, kMaxSeed));
  }
}

identify::FitSetup fit_setup(const Config& c, std::vector<identify::Trial> trials) {
  identify::FitSetup s;
  s.trials = std::move(trials);
  s.model = c.model;
  s.parameters = c.parameters;
  s.objective = c.objective;
  s.search = c.search;
  s.report = c.report;
  return s;
}

}  // namespace gaitid::config
