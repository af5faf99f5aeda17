#include "fit_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <unistd.h>

namespace gaitid::cli {

namespace {
YAML::Node number(double v) {
  if (std::isfinite(v)) return YAML::Node(v);
  return YAML::Node(v > 0 ? ".inf" : (v < 0 ? "-.inf" : ".nan"));
}
double as_num(const YAML::Node& n) {
  const std::string s = n.Scalar();
  if (s == ".inf") return std::numeric_limits<double>::infinity();
  if (s == "-.inf") return -std::numeric_limits<double>::infinity();
  if (s == ".nan") return std::nan("");
  return n.as<double>();
}
YAML::Node vec(const std::vector<double>& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double x : v) n.push_back(number(x));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}
std::vector<double> unvec(const YAML::Node& n) {
  std::vector<double> v;
  if (n) for (std::size_t i = 0; i < n.size(); ++i) v.push_back(as_num(n[i]));
  return v;
}
}  // namespace

void write_atomic(const std::string& path, const std::string& text) {
  const std::filesystem::path p(path);
  const std::string tmp = (p.parent_path() / ("." + p.filename().string() + ".tmp." + std::to_string(::getpid()))).string();
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw std::runtime_error(path + ": cannot write (the folder does not exist or is not writable)");
    f << text;
    f.flush();
    if (!f) {
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename the temporary file into place");
  }
}

std::string fit_to_yaml(const identify::FitReport& r, const std::string& config_path) {
  YAML::Node root;
  root["gaitid_fit"] = 1;
  root["config"] = config_path;
  root["rmse_deg"] = number(r.cost_final);
  root["rmse_initial_deg"] = number(r.cost_initial);
  root["evaluations"] = r.evaluations;
  root["failures"] = r.failures;
  root["wall_s"] = number(r.wall_s);
  root["termination"] = r.termination;
  root["interrupted"] = r.interrupted;
  root["seed"] = r.seed;
  root["n_residuals"] = r.n_residuals;
  root["n_free"] = r.n_free;
  root["s2_deg2"] = number(r.s2);
  for (const auto& [k, v] : r.settings) root["settings"][k] = v;
  for (const auto& p : r.parameters) {
    YAML::Node n;
    n["value"] = number(p.value);
    n["initial"] = number(p.initial);
    n["lower"] = number(p.lower);
    n["upper"] = number(p.upper);
    n["fixed"] = p.fixed;
    n["log"] = p.log_scale;
    n["stderr"] = number(p.identifiable ? p.stderr_ : std::numeric_limits<double>::infinity());
    n["ci95"] = vec({p.ci_lo, p.ci_hi});
    n["at_bound"] = p.at_bound != "no";
    n["bound"] = p.at_bound;
    n["identifiable"] = p.identifiable;
    if (p.source_value >= 0) n["source_hand_tuned"] = p.source_value;
    if (p.profiled) {
      n["ci95_profile"] = vec({p.profile_lo, p.profile_hi});
      if (!p.profile_note.empty()) n["profile_note"] = p.profile_note;
    }
    root["parameters"][p.name] = n;
  }
  root["parameter_order"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& p : r.parameters) root["parameter_order"].push_back(p.name);
  for (const auto& c : r.correlated_pairs) root["correlated_pairs"].push_back(c);
  for (const auto& u : r.unidentifiable) root["unidentifiable"].push_back(u);
  root["singular_values"] = vec(r.singular_values);
  root["jacobian_steps"] = vec(r.jacobian_steps);
  root["profile_evaluations"] = r.profile_evaluations;
  for (int j : r.jacobian_jumps) root["jacobian_jumps"].push_back(j);
  for (const auto& t : r.trials) {
    YAML::Node n;
    n["name"] = t.name;
    n["provenance"] = t.provenance;
    n["synthetic"] = t.synthetic;
    n["orthosis"] = t.orthosis;
    n["stance"] = vec({t.stance_start, t.stance_end});
    n["rmse_deg"] = number(t.rmse_deg);
    n["simulation_ok"] = t.simulation_ok;
    n["simulation_message"] = t.simulation_message;
    n["toe_off_measured_s"] = number(t.toe_off_measured);
    n["toe_off_simulated_s"] = number(t.toe_off_simulated);
    n["toe_off_error_s"] = number(t.toe_off_simulated >= 0 ? t.toe_off_simulated - t.toe_off_measured : std::nan(""));
    for (const auto& ph : t.phases) {
      YAML::Node p;
      p["name"] = ph.name;
      p["from"] = ph.from;
      p["to"] = ph.to;
      p["rmse_deg"] = number(ph.rmse_deg);
      p["bias_deg"] = number(ph.bias_deg);
      p["samples"] = ph.samples;
      n["phases"].push_back(p);
    }
    n["energy"]["muscle_work_positive_J"] = number(t.muscle_work_pos);
    n["energy"]["muscle_work_negative_J"] = number(t.muscle_work_neg);
    n["energy"]["muscle_work_alpha1_positive_J"] = number(t.muscle_work_unscaled_pos);
    n["energy"]["muscle_work_alpha1_negative_J"] = number(t.muscle_work_unscaled_neg);
    n["energy"]["afo_stored_J"] = number(t.afo_stored);
    n["energy"]["afo_returned_J"] = number(t.afo_returned);
    n["curves"]["t"] = vec(t.t);
    n["curves"]["measured_deg"] = vec(t.measured_deg);
    n["curves"]["simulated_deg"] = vec(t.simulated_deg);
    n["curves"]["moment_Nm"] = vec(t.moment);
    root["trials"].push_back(n);
  }
  YAML::Emitter e;
  e << root;
  return std::string(e.c_str()) + "\n";
}

identify::FitReport fit_from_yaml(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open the fit file");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": line " + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  if (!root["gaitid_fit"]) throw std::runtime_error(path + ": not a gaitid fit.yaml (key 'gaitid_fit' missing)");
  identify::FitReport r;
  try {
    r.cost_final = as_num(root["rmse_deg"]);
    r.cost_initial = as_num(root["rmse_initial_deg"]);
    r.evaluations = root["evaluations"].as<long>();
    r.failures = root["failures"].as<long>();
    r.wall_s = as_num(root["wall_s"]);
    r.termination = root["termination"].as<std::string>();
    r.seed = root["seed"].as<unsigned>();
    r.n_residuals = root["n_residuals"].as<int>();
    r.n_free = root["n_free"].as<int>();
    r.s2 = as_num(root["s2_deg2"]);
    for (const auto& kv : root["settings"]) r.settings.emplace_back(kv.first.as<std::string>(), kv.second.as<std::string>());
    for (std::size_t i = 0; i < root["parameter_order"].size(); ++i) {
      const std::string name = root["parameter_order"][i].as<std::string>();
      const YAML::Node n = root["parameters"][name];
      identify::ParameterReport p;
      p.name = name;
      p.value = as_num(n["value"]);
      p.initial = as_num(n["initial"]);
      p.lower = as_num(n["lower"]);
      p.upper = as_num(n["upper"]);
      p.fixed = n["fixed"].as<bool>();
      p.log_scale = n["log"].as<bool>();
      p.stderr_ = as_num(n["stderr"]);
      p.ci_lo = as_num(n["ci95"][0]);
      p.ci_hi = as_num(n["ci95"][1]);
      p.at_bound = n["bound"].as<std::string>();
      p.identifiable = n["identifiable"].as<bool>();
      p.source_value = n["source_hand_tuned"] ? as_num(n["source_hand_tuned"]) : -1.0;
      if (n["ci95_profile"]) {
        p.profiled = true;
        p.profile_lo = as_num(n["ci95_profile"][0]);
        p.profile_hi = as_num(n["ci95_profile"][1]);
        if (n["profile_note"]) p.profile_note = n["profile_note"].as<std::string>();
      }
      r.parameters.push_back(p);
    }
    if (root["correlated_pairs"]) for (const auto& c : root["correlated_pairs"]) r.correlated_pairs.push_back(c.as<std::string>());
    if (root["unidentifiable"]) for (const auto& c : root["unidentifiable"]) r.unidentifiable.push_back(c.as<std::string>());
    r.singular_values = unvec(root["singular_values"]);
    if (root["jacobian_steps"]) r.jacobian_steps = unvec(root["jacobian_steps"]);
    if (root["profile_evaluations"]) r.profile_evaluations = root["profile_evaluations"].as<long>();
    if (root["jacobian_jumps"]) for (const auto& j : root["jacobian_jumps"]) r.jacobian_jumps.push_back(j.as<int>());
    for (const auto& n : root["trials"]) {
      identify::TrialFit t;
      t.name = n["name"].as<std::string>();
      t.provenance = n["provenance"].as<std::string>();
      t.synthetic = n["synthetic"].as<bool>();
      t.orthosis = n["orthosis"].as<bool>();
      t.stance_start = as_num(n["stance"][0]);
      t.stance_end = as_num(n["stance"][1]);
      t.rmse_deg = as_num(n["rmse_deg"]);
      t.simulation_ok = n["simulation_ok"].as<bool>();
      t.simulation_message = n["simulation_message"].as<std::string>();
      t.toe_off_measured = as_num(n["toe_off_measured_s"]);
      t.toe_off_simulated = as_num(n["toe_off_simulated_s"]);
      for (const auto& p : n["phases"])
        t.phases.push_back({p["name"].as<std::string>(), as_num(p["from"]), as_num(p["to"]), as_num(p["rmse_deg"]),
                            as_num(p["bias_deg"]), p["samples"].as<int>()});
      const YAML::Node E = n["energy"];
      t.muscle_work_pos = as_num(E["muscle_work_positive_J"]);
      t.muscle_work_neg = as_num(E["muscle_work_negative_J"]);
      t.muscle_work_unscaled_pos = as_num(E["muscle_work_alpha1_positive_J"]);
      t.muscle_work_unscaled_neg = as_num(E["muscle_work_alpha1_negative_J"]);
      t.afo_stored = as_num(E["afo_stored_J"]);
      t.afo_returned = as_num(E["afo_returned_J"]);
      t.t = unvec(n["curves"]["t"]);
      t.measured_deg = unvec(n["curves"]["measured_deg"]);
      t.simulated_deg = unvec(n["curves"]["simulated_deg"]);
      t.moment = unvec(n["curves"]["moment_Nm"]);
      r.trials.push_back(t);
    }
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": line " + std::to_string(e.mark.line + 1) + ": unexpected content: " + e.msg);
  }
  return r;
}

}  // namespace gaitid::cli
