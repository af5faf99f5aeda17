#include "fit_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <unistd.h>

#include "result_set.hpp"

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
  ResultSet set(p.parent_path().empty() ? "." : p.parent_path().string());
  set.add(p.filename().string(), text);
  set.commit(p.filename().string());
}

std::string fit_to_yaml(const identify::FitReport& r, const std::string& config_path) {
  YAML::Node root;
  root["gaitid_fit"] = 1;
  root["config"] = config_path;
  // rmse_deg: the stance ankle angle over all trials; cost: what the search minimised (the same with the
  // ankle alone, in units of each channel's sigma with force channels).
  root["rmse_deg"] = number(r.ankle_rmse_deg);
  root["cost"] = number(r.cost_final);
  // rmse_initial_deg: the ankle angle at the initial point (as rmse_deg); cost_initial: the cost there.
  root["rmse_initial_deg"] = number(r.ankle_rmse_initial_deg >= 0 ? r.ankle_rmse_initial_deg : std::numeric_limits<double>::quiet_NaN());
  root["cost_initial"] = number(r.cost_initial);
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
  root["weighting"] = r.weighting;
  for (const auto& c : r.channels) {
    YAML::Node n;
    n["unit"] = c.unit;
    n["sigma"] = number(c.sigma);
    n["rmse"] = number(c.rmse);
    n["lag1"] = number(c.lag1);
    n["bandwidth"] = c.bandwidth;
    n["samples"] = c.samples;
    root["channels"][c.name] = n;
  }
  root["uncertainty"]["method"] = r.uncertainty_method;
  root["uncertainty"]["note"] = r.uncertainty_note;
  for (const auto& w : r.warnings) root["warnings"].push_back(w);
  for (const auto& m : r.minima) {
    YAML::Node n;
    n["cost"] = number(m.cost);
    n["delta_rss_s2"] = number(m.delta_rss);
    n["values"] = vec(m.values);
    root["other_minima"].push_back(n);
  }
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
    } else if (!p.profile_note.empty()) {
      n["profile_note"] = p.profile_note;
    }
    root["parameters"][p.name] = n;
  }
  root["parameter_order"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& p : r.parameters) root["parameter_order"].push_back(p.name);
  for (const auto& c : r.correlated_pairs) root["correlated_pairs"].push_back(c);
  for (const auto& u : r.unidentifiable) root["unidentifiable"].push_back(u);
  if (!r.correlation_names.empty()) {
    for (const auto& nm : r.correlation_names) root["correlation"]["names"].push_back(nm);
    for (const auto& row : r.correlation) root["correlation"]["matrix"].push_back(vec(row));
  }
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
    n["body_weight_N"] = number(t.body_weight_N);
    auto grf = [&](const identify::GrfComparison& g, bool vertical) {
      YAML::Node c;
      c["measured"] = g.measured;
      c["rmse_N"] = number(g.rmse_N);
      c["rmse_bw"] = number(g.rmse_bw);
      c["r"] = number(g.r);
      c["bias_N"] = number(g.bias_N);
      if (vertical) {
        c["impulse_ratio"] = number(g.impulse_ratio);
        auto pk = [&](const identify::GrfPeak& a) { return vec({a.value_N, a.time_pct}); };
        c["peak1_N_pct"]["measured"] = pk(g.peak1_measured);
        c["peak1_N_pct"]["simulated"] = pk(g.peak1_simulated);
        c["valley_N_pct"]["measured"] = pk(g.valley_measured);
        c["valley_N_pct"]["simulated"] = pk(g.valley_simulated);
        c["peak2_N_pct"]["measured"] = pk(g.peak2_measured);
        c["peak2_N_pct"]["simulated"] = pk(g.peak2_simulated);
      }
      return c;
    };
    n["grf"]["vertical"] = grf(t.vertical, true);
    n["grf"]["fore_aft"] = grf(t.fore_aft, false);
    n["max_penetration_ratio"] = number(t.max_penetration_ratio);
    for (const auto& sp : t.spheres) {
      YAML::Node c;
      c["radius_m"] = number(sp.radius);
      c["max_depth_m"] = number(sp.max_depth);
      n["spheres"][sp.name] = c;
    }
    for (const auto& w : t.warnings) n["warnings"].push_back(w);
    if (!t.grf_y_measured.empty()) n["curves"]["grf_y_measured_N"] = vec(t.grf_y_measured);
    n["curves"]["grf_y_simulated_N"] = vec(t.grf_y_simulated);
    if (!t.grf_x_measured.empty()) n["curves"]["grf_x_measured_N"] = vec(t.grf_x_measured);
    n["curves"]["grf_x_simulated_N"] = vec(t.grf_x_simulated);
    // What the HTML page draws besides (gaitid report --html rebuilds it from this file alone).
    n["alpha"] = number(t.alpha);
    n["curves"]["afo_moment_Nm"] = vec(t.afo_moment);
    n["curves"]["ankle_velocity_rad_s"] = vec(t.ankle_velocity);
    for (std::size_t c = 0; c < t.sphere_names.size(); ++c) {
      if (c < t.sphere_fn.size()) n["curves"]["sphere_fn_N"][t.sphere_names[c]] = vec(t.sphere_fn[c]);
      if (c < t.sphere_contact.size()) {
        YAML::Node st(YAML::NodeType::Sequence);
        for (identify::SphereContact m : t.sphere_contact[c]) st.push_back(identify::to_string(m));
        st.SetStyle(YAML::EmitterStyle::Flow);
        n["curves"]["contact"][t.sphere_names[c]] = st;
      }
    }
    root["trials"].push_back(n);
  }
  YAML::Emitter e;
  e << root;
  return std::string(e.c_str()) + "\n";
}

identify::FitReport fit_from_yaml(const std::string& path, std::string* config_path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open the fit file");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": line " + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  // A scalar or a list at the top (a truncated or foreign file): operator[] would throw yaml-cpp's own
  // error, which names no file (found by tests/config/fuzz_config).
  if (!root.IsMap()) throw std::runtime_error(path + ": not a gaitid fit.yaml (expected a mapping of keys at the top level)");
  if (config_path && root["config"] && root["config"].IsScalar()) *config_path = root["config"].as<std::string>();
  if (!root["gaitid_fit"]) throw std::runtime_error(path + ": not a gaitid fit.yaml (key 'gaitid_fit' missing)");
  for (const char* k : {"rmse_deg", "rmse_initial_deg", "evaluations", "failures", "wall_s", "termination", "seed", "n_residuals", "n_free",
                        "s2_deg2", "parameters"})
    if (!root[k]) throw std::runtime_error(path + ": " + k + ": expected this key of a gaitid fit.yaml, found it missing");
  identify::FitReport r;
  try {
    r.ankle_rmse_deg = as_num(root["rmse_deg"]);
    r.cost_final = root["cost"] ? as_num(root["cost"]) : r.ankle_rmse_deg;
    // Before cost_initial was written, rmse_initial_deg held the initial cost.
    r.cost_initial = root["cost_initial"] ? as_num(root["cost_initial"]) : as_num(root["rmse_initial_deg"]);
    r.ankle_rmse_initial_deg = root["cost_initial"] ? as_num(root["rmse_initial_deg"]) : -1.0;
    if (!std::isfinite(r.ankle_rmse_initial_deg)) r.ankle_rmse_initial_deg = -1.0;
    r.evaluations = root["evaluations"].as<long>();
    r.failures = root["failures"].as<long>();
    r.wall_s = as_num(root["wall_s"]);
    r.termination = root["termination"].as<std::string>();
    r.seed = root["seed"].as<unsigned>();
    r.n_residuals = root["n_residuals"].as<int>();
    r.n_free = root["n_free"].as<int>();
    r.s2 = as_num(root["s2_deg2"]);
    for (const auto& kv : root["settings"]) r.settings.emplace_back(kv.first.as<std::string>(), kv.second.as<std::string>());
    // Keys added with the force channels: absent from older fit files, which read as before.
    if (root["weighting"]) r.weighting = root["weighting"].as<std::string>();
    if (root["channels"])
      for (const auto& kv : root["channels"]) {
        identify::ChannelReport c;
        c.name = kv.first.as<std::string>();
        c.unit = kv.second["unit"].as<std::string>();
        c.sigma = as_num(kv.second["sigma"]);
        c.rmse = as_num(kv.second["rmse"]);
        c.lag1 = as_num(kv.second["lag1"]);
        c.bandwidth = kv.second["bandwidth"].as<int>();
        c.samples = kv.second["samples"].as<int>();
        r.channels.push_back(c);
      }
    if (root["uncertainty"]) {
      r.uncertainty_method = root["uncertainty"]["method"].as<std::string>();
      r.uncertainty_note = root["uncertainty"]["note"].as<std::string>();
    }
    if (root["warnings"]) for (const auto& w : root["warnings"]) r.warnings.push_back(w.as<std::string>());
    if (root["other_minima"])
      for (const auto& m : root["other_minima"]) r.minima.push_back({as_num(m["cost"]), as_num(m["delta_rss_s2"]), unvec(m["values"])});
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
      } else if (n["profile_note"]) {
        p.profile_note = n["profile_note"].as<std::string>();  // "not profiled: ..."
      }
      r.parameters.push_back(p);
    }
    if (root["correlated_pairs"]) for (const auto& c : root["correlated_pairs"]) r.correlated_pairs.push_back(c.as<std::string>());
    if (root["unidentifiable"]) for (const auto& c : root["unidentifiable"]) r.unidentifiable.push_back(c.as<std::string>());
    if (root["correlation"]) {
      for (const auto& nm : root["correlation"]["names"]) r.correlation_names.push_back(nm.as<std::string>());
      for (const auto& row : root["correlation"]["matrix"]) r.correlation.push_back(unvec(row));
    }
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
      if (n["body_weight_N"]) t.body_weight_N = as_num(n["body_weight_N"]);
      auto grf = [&](const YAML::Node& c, identify::GrfComparison& g, bool vertical) {
        if (!c) return;
        g.measured = c["measured"].as<bool>();
        g.rmse_N = as_num(c["rmse_N"]);
        g.rmse_bw = as_num(c["rmse_bw"]);
        g.r = as_num(c["r"]);
        g.bias_N = as_num(c["bias_N"]);
        if (!vertical) return;
        g.impulse_ratio = as_num(c["impulse_ratio"]);
        auto pk = [&](const YAML::Node& a) { return identify::GrfPeak{as_num(a[0]), as_num(a[1])}; };
        g.peak1_measured = pk(c["peak1_N_pct"]["measured"]);
        g.peak1_simulated = pk(c["peak1_N_pct"]["simulated"]);
        g.valley_measured = pk(c["valley_N_pct"]["measured"]);
        g.valley_simulated = pk(c["valley_N_pct"]["simulated"]);
        g.peak2_measured = pk(c["peak2_N_pct"]["measured"]);
        g.peak2_simulated = pk(c["peak2_N_pct"]["simulated"]);
      };
      if (n["grf"]) {
        grf(n["grf"]["vertical"], t.vertical, true);
        grf(n["grf"]["fore_aft"], t.fore_aft, false);
      }
      if (n["max_penetration_ratio"]) t.max_penetration_ratio = as_num(n["max_penetration_ratio"]);
      if (n["spheres"])
        for (const auto& kv : n["spheres"]) {
          identify::SphereFit sf;
          sf.name = kv.first.as<std::string>();
          sf.radius = as_num(kv.second["radius_m"]);
          sf.max_depth = as_num(kv.second["max_depth_m"]);
          t.spheres.push_back(sf);
        }
      if (n["warnings"]) for (const auto& w : n["warnings"]) t.warnings.push_back(w.as<std::string>());
      t.grf_y_measured = unvec(n["curves"]["grf_y_measured_N"]);
      t.grf_y_simulated = unvec(n["curves"]["grf_y_simulated_N"]);
      t.grf_x_measured = unvec(n["curves"]["grf_x_measured_N"]);
      t.grf_x_simulated = unvec(n["curves"]["grf_x_simulated_N"]);
      // Keys added for the HTML page: absent from older fit files.
      if (n["alpha"]) t.alpha = as_num(n["alpha"]);
      t.afo_moment = unvec(n["curves"]["afo_moment_Nm"]);
      t.ankle_velocity = unvec(n["curves"]["ankle_velocity_rad_s"]);
      for (const auto& kv : n["curves"]["sphere_fn_N"]) {
        t.sphere_names.push_back(kv.first.as<std::string>());
        t.sphere_fn.push_back(unvec(kv.second));
      }
      for (const auto& kv : n["curves"]["contact"]) {
        const std::string name = kv.first.as<std::string>();
        if (std::find(t.sphere_names.begin(), t.sphere_names.end(), name) == t.sphere_names.end()) t.sphere_names.push_back(name);
        std::vector<identify::SphereContact> st;
        for (const auto& m : kv.second) {
          const std::string v = m.as<std::string>();
          if (v == "free") st.push_back(identify::SphereContact::Free);
          else if (v == "stick") st.push_back(identify::SphereContact::Stick);
          else if (v == "slide") st.push_back(identify::SphereContact::Slide);
          else throw std::runtime_error(path + ": trials[].curves.contact." + name + ": expected free, stick or slide, found '" + v + "'");
        }
        t.sphere_contact.push_back(st);
      }
      r.trials.push_back(t);
    }
  } catch (const YAML::Exception& e) {
    if (e.mark.line >= 0) throw std::runtime_error(path + ": line " + std::to_string(e.mark.line + 1) + ": unexpected content: " + e.msg);
    throw std::runtime_error(path + ": a key of a gaitid fit.yaml is missing or of the wrong type (" + e.msg + ")");
  }
  return r;
}

}  // namespace gaitid::cli
