#include "cmd_diagnose.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>

#include "fit_yaml.hpp"
#include "result_set.hpp"
#include "gaitid/identify/diagnose.hpp"
#include "gaitid/identify/fit.hpp"
#include "gaitid/lab/trial_formats.hpp"
#include "gaitid/lab/trial_spec.hpp"
#include "html_report.hpp"
#include "svg.hpp"

namespace gaitid::cli {

namespace fs = std::filesystem;

namespace {
double finite_or(double v, double alt) { return std::isfinite(v) ? v : alt; }

void emit_stats(YAML::Emitter& y, const identify::ResidualStats& s) {
  y << YAML::BeginMap;
  y << YAML::Key << "rmse_deg" << YAML::Value << s.rmse_deg;
  y << YAML::Key << "bias_deg" << YAML::Value << s.bias_deg;
  y << YAML::Key << "lag1_autocorrelation" << YAML::Value << s.lag1_autocorrelation;
  y << YAML::Key << "durbin_watson" << YAML::Value << s.durbin_watson;
  y << YAML::Key << "runs" << YAML::Value << s.runs;
  y << YAML::Key << "runs_expected" << YAML::Value << s.runs_expected;
  y << YAML::Key << "runs_p" << YAML::Value << s.runs_p;
  y << YAML::Key << "noise_deg" << YAML::Value << s.noise_deg;
  y << YAML::Key << "noise_estimated" << YAML::Value << s.noise_estimated;
  y << YAML::Key << "systematic" << YAML::Value << s.systematic;
  y << YAML::EndMap;
}

/// The config with parameters `specs` (their initial values as given) and, where `free` is not empty,
/// model.free = `free`; trial paths made absolute so that it runs from any folder (`gaitid fit FILE`).
std::string config_yaml(const std::vector<identify::ParameterSpec>& specs, const std::vector<std::string>& free, const config::Config& c,
                        const std::string& comment) {
  YAML::Node root = YAML::Clone(c.root);
  YAML::Node T = root["trial"];
  auto absolute = [&](const YAML::Node& n) {
    return fs::absolute(fs::path(lab::expand_path(n.as<std::string>(), c.dir))).lexically_normal().string();
  };
  if (T && T.IsMap()) {
    if (T["file"]) T["file"] = absolute(T["file"]);
    if (T["files"] && T["files"].IsSequence())
      for (std::size_t i = 0; i < T["files"].size(); ++i) T["files"][i] = absolute(T["files"][i]);
    if (T["files"] && T["files"].IsMap())
      for (auto kv : T["files"]) kv.second = absolute(kv.second);
  }
  YAML::Node P(YAML::NodeType::Map);
  for (const auto& s : specs) {
    YAML::Node q(YAML::NodeType::Map);
    q["initial"] = s.initial;
    if (s.fixed) {
      q["fixed"] = true;
    } else {
      q["lower"] = s.lower;
      q["upper"] = s.upper;
      q["log"] = s.log_scale;
    }
    P[s.name] = q;
  }
  root["parameters"] = P;
  if (!free.empty()) root["model"]["free"] = free;
  YAML::Emitter y;
  y.SetDoublePrecision(10);
  y << YAML::Comment("written by gaitid diagnose from " + c.path + ": " + comment + "; run it with gaitid fit");
  y << root;
  return std::string(y.c_str()) + "\n";
}

/// The config with the chain's extended parameters (fitted values as initial) and, where the chain drove
/// the stance metatarsal joint, its free coordinates: `gaitid fit DIR/extended.yaml`.
std::string extended_yaml(const identify::DiagnosisChain& ch, const config::Config& c) {
  std::string by;
  for (const auto& n : ch.included)
    by += (by.empty() ? "" : ", ") + (n == identify::kMetatarsalDriven ? std::string("the stance metatarsal joint driven by its measured angle") : n);
  return config_yaml(ch.extended, ch.extended_free, c, "the parameters extended by " + (by.empty() ? std::string("nothing (no extension named)") : by));
}

/// The config with the stance metatarsal joint driven by its measured angle and the metatarsal check's
/// driven refit as initial values (identify::MetatarsalCheck): `gaitid fit DIR/metatarsal_driven.yaml`
/// fits that model from there. Empty where the check did not refit.
std::string metatarsal_driven_yaml(const identify::Diagnosis& d, const config::Config& c) {
  const identify::MetatarsalCheck& m = d.metatarsal;
  const std::vector<identify::ParameterSpec> specs = identify::metatarsal_driven_specs(d);
  if (specs.empty()) return "";
  return config_yaml(specs, m.driven_free, c,
                     "the stance metatarsal joint driven by its measured angle (the metatarsal check's refit: ankle RMSE " +
                         std::to_string(m.driven_ankle_rmse_deg) + " deg, dBIC " + std::to_string(m.driven_delta_bic) + " against the baseline)");
}

void emit_chain(YAML::Emitter& y, const identify::DiagnosisChain& ch) {
  y << YAML::Key << "chain" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "included" << YAML::Value << YAML::Flow << ch.included;
  y << YAML::Key << "stop" << YAML::Value << ch.stop;
  y << YAML::Key << "rounds" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < ch.rounds.size(); ++i) {
    const identify::Diagnosis& d = ch.rounds[i];
    y << YAML::BeginMap;
    y << YAML::Key << "baseline_rmse_deg" << YAML::Value << d.residual.rmse_deg;
    if (d.heldout_rmse_deg >= 0) y << YAML::Key << "baseline_heldout_rmse_deg" << YAML::Value << d.heldout_rmse_deg;
    y << YAML::Key << "verdict" << YAML::Value << d.verdict.cause;
    y << YAML::Key << "statement" << YAML::Value << d.verdict.statement;
    if (i < ch.included.size() && i < ch.gains.size()) {
      const identify::DiagnosisChain::Gain& g = ch.gains[i];
      y << YAML::Key << "included" << YAML::Value << ch.included[i];
      y << YAML::Key << "rmse_after_deg" << YAML::Value << g.rmse_after_deg;
      if (g.heldout_after_deg >= 0) y << YAML::Key << "heldout_rmse_after_deg" << YAML::Value << g.heldout_after_deg;
      y << YAML::Key << "delta_bic" << YAML::Value << g.delta_bic;
    }
    y << YAML::Key << "wall_s" << YAML::Value << d.wall_s;
    y << YAML::EndMap;
  }
  y << YAML::EndSeq;
  y << YAML::Key << "extended" << YAML::Value << YAML::BeginMap;
  for (const auto& s : ch.extended) y << YAML::Key << s.name << YAML::Value << s.initial;
  y << YAML::EndMap;
  if (!ch.extended_free.empty()) y << YAML::Key << "extended_free" << YAML::Value << YAML::Flow << ch.extended_free;
  y << YAML::EndMap;
}

std::string to_yaml(const identify::Diagnosis& d, const config::Config& c, const identify::DiagnosisChain* ch = nullptr) {
  YAML::Emitter y;
  y.SetDoublePrecision(8);
  y << YAML::BeginMap;
  y << YAML::Key << "config" << YAML::Value << c.path;
  y << YAML::Key << "verdict" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "cause" << YAML::Value << d.verdict.cause;
  y << YAML::Key << "statement" << YAML::Value << d.verdict.statement;
  if (!d.verdict.flagged.empty()) y << YAML::Key << "flagged" << YAML::Value << d.verdict.flagged;
  if (!d.verdict.alternatives.empty()) y << YAML::Key << "alternatives" << YAML::Value << YAML::Flow << d.verdict.alternatives;
  if (!d.verdict.stride_rejected.empty()) y << YAML::Key << "stride_rejected" << YAML::Value << YAML::Flow << d.verdict.stride_rejected;
  y << YAML::Key << "parameters" << YAML::Value << YAML::BeginMap;
  if (d.verdict.cause != "none" && d.verdict.cause != "interrupted") {
    y << YAML::Key << d.verdict.key << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "value" << YAML::Value << d.verdict.value;
    y << YAML::Key << "ci95" << YAML::Value << YAML::Flow << YAML::BeginSeq << d.verdict.ci_lo << d.verdict.ci_hi << YAML::EndSeq;
    y << YAML::Key << "ci95_at_bound" << YAML::Value << d.verdict.ci_open;
    y << YAML::Key << "unit" << YAML::Value << d.verdict.unit;
    y << YAML::EndMap;
  }
  y << YAML::EndMap;
  y << YAML::Key << "rmse_before_deg" << YAML::Value << d.verdict.rmse_before_deg;
  y << YAML::Key << "rmse_after_deg" << YAML::Value << d.verdict.rmse_after_deg;
  y << YAML::Key << "delta_bic" << YAML::Value << d.verdict.delta_bic;
  y << YAML::Key << "lrt_p" << YAML::Value << d.verdict.lrt_p;
  if (d.verdict.heldout_before_deg >= 0) {
    y << YAML::Key << "heldout_rmse_before_deg" << YAML::Value << d.verdict.heldout_before_deg;
    y << YAML::Key << "heldout_rmse_after_deg" << YAML::Value << d.verdict.heldout_after_deg;
  }
  y << YAML::Key << "systematic_residual_left" << YAML::Value << d.verdict.systematic_left;
  if (d.calibration.trials > 0) {
    y << YAML::Key << "rule" << YAML::Value << d.verdict.rule;
    y << YAML::Key << "lr" << YAML::Value << d.verdict.lrt;
    y << YAML::Key << "threshold" << YAML::Value << d.verdict.threshold;
  }
  y << YAML::EndMap;
  // The headline parameters' range over every candidate model the data cannot rule out (model units).
  if (!d.robust.empty()) {
    y << YAML::Key << "robust_ranges" << YAML::Value << YAML::BeginMap;
    for (const auto& r : d.robust) {
      y << YAML::Key << r.name << YAML::Value << YAML::BeginMap;
      y << YAML::Key << "value" << YAML::Value << r.value;
      y << YAML::Key << "ci95_baseline" << YAML::Value << YAML::Flow << YAML::BeginSeq << r.lo << r.hi << YAML::EndSeq;
      y << YAML::Key << "range_not_ruled_out" << YAML::Value << YAML::Flow << YAML::BeginSeq << r.robust_lo << r.robust_hi << YAML::EndSeq;
      y << YAML::Key << "lower_end_by" << YAML::Value << (r.lo_by.empty() ? std::string("baseline") : r.lo_by);
      y << YAML::Key << "upper_end_by" << YAML::Value << (r.hi_by.empty() ? std::string("baseline") : r.hi_by);
      y << YAML::EndMap;
    }
    y << YAML::EndMap;
  }
  if (d.calibration.trials > 0) {
    const identify::Calibration& k = d.calibration;
    y << YAML::Key << "calibration" << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "method" << YAML::Value << "parametric bootstrap";
    y << YAML::Key << "trials" << YAML::Value << k.trials;
    y << YAML::Key << "seed" << YAML::Value << k.seed;
    y << YAML::Key << "false_alarm" << YAML::Value << k.false_alarm;
    y << YAML::Key << "threshold" << YAML::Value << k.threshold;
    y << YAML::Key << "flag_threshold" << YAML::Value << finite_or(k.flag_threshold, -1);
    y << YAML::Key << "threshold_named_only" << YAML::Value << k.threshold_named_only;
    y << YAML::Key << "level" << YAML::Value << k.level;
    y << YAML::Key << "null_alarm_rate" << YAML::Value << k.null_alarm_rate;
    y << YAML::Key << "null_shift_rate" << YAML::Value << k.null_shift_rate;
    y << YAML::Key << "quantiles_50_90_95_99" << YAML::Value << YAML::Flow << k.quantiles;
    y << YAML::Key << "noise" << YAML::Value << YAML::BeginMap;
    for (std::size_t i = 0; i < k.channels.size(); ++i)
      y << YAML::Key << k.channels[i] << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "sigma" << YAML::Value
        << k.noise_sigma[i] << YAML::Key << "lag1" << YAML::Value << k.noise_lag1[i] << YAML::EndMap;
    y << YAML::EndMap;
    y << YAML::Key << "largest_count" << YAML::Value << YAML::BeginMap;
    for (std::size_t i = 0; i < k.candidates.size(); ++i) y << YAML::Key << k.candidates[i] << YAML::Value << k.largest_count[i];
    y << YAML::EndMap;
    y << YAML::Key << "evaluations" << YAML::Value << k.evaluations;
    y << YAML::Key << "wall_s" << YAML::Value << k.wall_s;
    y << YAML::EndMap;
  }

  y << YAML::Key << "baseline" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "rmse_initial_deg" << YAML::Value  // the ankle angle at the initial point; .nan where the initial point failed
    << (d.baseline.ankle_rmse_initial_deg >= 0 ? d.baseline.ankle_rmse_initial_deg : std::numeric_limits<double>::quiet_NaN());
  y << YAML::Key << "cost_initial" << YAML::Value << d.baseline.cost_initial;
  y << YAML::Key << "rmse_deg" << YAML::Value << d.baseline.ankle_rmse_deg;  // the ankle angle's (the cost's with the ankle alone)
  y << YAML::Key << "cost" << YAML::Value << d.baseline.cost_final;
  y << YAML::Key << "weighting" << YAML::Value << d.baseline.weighting;
  y << YAML::Key << "channels" << YAML::Value << YAML::BeginMap;
  for (const auto& ch : d.baseline.channels)
    y << YAML::Key << ch.name << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "rmse" << YAML::Value << ch.rmse << YAML::Key
      << "unit" << YAML::Value << ch.unit << YAML::Key << "sigma" << YAML::Value << ch.sigma << YAML::Key << "samples" << YAML::Value
      << ch.samples << YAML::EndMap;
  y << YAML::EndMap;
  y << YAML::Key << "parameters" << YAML::Value << YAML::BeginMap;
  for (const auto& p : d.baseline.parameters) {
    y << YAML::Key << p.name << YAML::Value << YAML::BeginMap << YAML::Key << "value" << YAML::Value << p.value;
    y << YAML::Key << "fixed" << YAML::Value << p.fixed;
    if (!p.fixed)
      y << YAML::Key << "ci95" << YAML::Value << YAML::Flow << YAML::BeginSeq << finite_or(p.ci_lo, p.lower)
        << finite_or(p.ci_hi, p.upper) << YAML::EndSeq;
    y << YAML::EndMap;
  }
  y << YAML::EndMap;
  if (d.heldout_rmse_deg >= 0) y << YAML::Key << "heldout_rmse_deg" << YAML::Value << d.heldout_rmse_deg;
  y << YAML::EndMap;

  y << YAML::Key << "residual" << YAML::Value;
  emit_stats(y, d.residual);
  y << YAML::Key << "phases" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < d.phases.size(); ++i)
    for (const auto& ph : d.phases[i])
      y << YAML::Flow << YAML::BeginMap << YAML::Key << "trial" << YAML::Value << i << YAML::Key << "phase" << YAML::Value
        << ph.name << YAML::Key << "rmse_deg" << YAML::Value << ph.rmse_deg << YAML::Key << "bias_deg" << YAML::Value
        << ph.bias_deg << YAML::Key << "samples" << YAML::Value << ph.samples << YAML::EndMap;
  y << YAML::EndSeq;
  y << YAML::Key << "regressors" << YAML::Value << YAML::BeginSeq;
  for (const auto& r : d.regressors)
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << r.name << YAML::Key << "unit" << YAML::Value
      << r.unit << YAML::Key << "r" << YAML::Value << r.r << YAML::Key << "slope_deg_per_unit" << YAML::Value << r.slope
      << YAML::EndMap;
  y << YAML::EndSeq;

  if (d.loop.computed) {
    const identify::MomentLoop& L = d.loop;
    const double kDeg2 = (180.0 / M_PI) * (180.0 / M_PI);
    y << YAML::Key << "moment_loop" << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "work_measured_J" << YAML::Value << L.work_measured_J;
    y << YAML::Key << "work_simulated_J" << YAML::Value << L.work_simulated_J;
    y << YAML::Key << "difference_J" << YAML::Value << L.difference_J;
    y << YAML::Key << "null95_J" << YAML::Value << YAML::Flow << YAML::BeginSeq << L.null_lo_J << L.null_hi_J << YAML::EndSeq;
    y << YAML::Key << "null_mean_J" << YAML::Value << L.null_mean_J;
    y << YAML::Key << "null_sd_J" << YAML::Value << L.null_sd_J;
    y << YAML::Key << "p_two_sided" << YAML::Value << L.p_two_sided;
    y << YAML::Key << "outside" << YAML::Value << L.outside;
    y << YAML::Key << "equivalent_damping" << YAML::Value << L.equivalent_damping;
    y << YAML::Key << "rate_squared_integral" << YAML::Value << L.rate_squared_integral;
    y << YAML::Key << "trial_difference_J" << YAML::Value << YAML::Flow << L.trial_difference_J;
    y << YAML::Key << "angle_loop_deg2" << YAML::Value << L.angle_loop_rad2 * kDeg2;
    y << YAML::Key << "angle_loop_null95_deg2" << YAML::Value << YAML::Flow << YAML::BeginSeq << L.angle_loop_null_lo * kDeg2
      << L.angle_loop_null_hi * kDeg2 << YAML::EndSeq;
    y << YAML::Key << "draws" << YAML::Value << L.draws;
    y << YAML::Key << "noise" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "sigma_deg" << YAML::Value << L.noise_sigma_deg
      << YAML::Key << "lag1" << YAML::Value << L.noise_lag1 << YAML::EndMap;
    y << YAML::EndMap;
  }
  {
    const identify::MetatarsalCheck& M = d.metatarsal;
    y << YAML::Key << "metatarsal_check" << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "computed" << YAML::Value << M.computed;
    if (!M.computed) {
      y << YAML::Key << "note" << YAML::Value << M.note;
    } else {
      y << YAML::Key << "measured_peak_deg" << YAML::Value << M.measured_peak_deg;
      y << YAML::Key << "baseline" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "rmse_deg" << YAML::Value << M.baseline_rmse_deg
        << YAML::Key << "peak_deg" << YAML::Value << M.baseline_peak_deg << YAML::EndMap;
      y << YAML::Key << "candidates" << YAML::Value << YAML::BeginSeq;
      for (const auto& k : M.candidates)
        y << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << k.name << YAML::Key << "rmse_deg" << YAML::Value << k.rmse_deg
          << YAML::Key << "peak_deg" << YAML::Value << k.peak_deg << YAML::EndMap;
      y << YAML::EndSeq;
      y << YAML::Key << "driven" << YAML::Value << YAML::BeginMap;
      y << YAML::Key << "ok" << YAML::Value << M.driven_ok;
      if (!M.driven_ok) y << YAML::Key << "note" << YAML::Value << M.driven_note;
      else {
        y << YAML::Key << "ankle_rmse_deg" << YAML::Value << YAML::Flow << YAML::BeginSeq << M.baseline_ankle_rmse_deg << M.driven_ankle_rmse_deg << YAML::EndSeq;
        y << YAML::Key << "channel_rmse_baseline" << YAML::Value << YAML::Flow << M.baseline_channel_rmse;
        y << YAML::Key << "channel_rmse_driven" << YAML::Value << YAML::Flow << M.driven_channel_rmse;
        y << YAML::Key << "lrt" << YAML::Value << M.driven_lrt;
        y << YAML::Key << "inflation" << YAML::Value << M.driven_inflation;
        y << YAML::Key << "delta_bic" << YAML::Value << M.driven_delta_bic;
        if (M.driven_heldout_rmse_deg >= 0)
          y << YAML::Key << "heldout_rmse_deg" << YAML::Value << YAML::Flow << YAML::BeginSeq << d.heldout_rmse_deg << M.driven_heldout_rmse_deg << YAML::EndSeq;
        y << YAML::Key << "fixed" << YAML::Value << YAML::Flow << M.driven_fixed;
        y << YAML::Key << "parameters" << YAML::Value << YAML::BeginMap;
        for (std::size_t i = 0; i < M.driven_names.size() && i < M.driven_values.size(); ++i)
          y << YAML::Key << M.driven_names[i] << YAML::Value << M.driven_values[i];
        y << YAML::EndMap;
      }
      y << YAML::EndMap;
      y << YAML::Key << "contradicts_verdict" << YAML::Value << M.contradicts_verdict;
      y << YAML::Key << "unexplained" << YAML::Value << M.unexplained;
    }
    y << YAML::Key << "evaluations" << YAML::Value << M.evaluations;
    y << YAML::EndMap;
  }
  y << YAML::Key << "candidates" << YAML::Value << YAML::BeginSeq;
  for (const auto& k : d.candidates) {
    y << YAML::BeginMap;
    y << YAML::Key << "name" << YAML::Value << k.name;
    if (!k.note.empty()) {
      y << YAML::Key << "note" << YAML::Value << k.note;
    } else {
      y << YAML::Key << "score" << YAML::Value << k.score;
      y << YAML::Key << "score_chi2" << YAML::Value << k.score_chi2;
      y << YAML::Key << "rmse_deg" << YAML::Value << k.rmse_deg;
      y << YAML::Key << "delta_bic" << YAML::Value << k.delta_bic;
      y << YAML::Key << "delta_aic" << YAML::Value << k.delta_aic;
      y << YAML::Key << "lrt_p" << YAML::Value << k.lrt_p;
      y << YAML::Key << "lr" << YAML::Value << k.lrt;
      // delta_bic, delta_aic and lrt_p come from lr / this (1: white residuals; measured trials: the AR(1) sandwich's)
      y << YAML::Key << "lr_variance_inflation" << YAML::Value << k.interval_inflation;
      if (k.bootstrap_p >= 0) y << YAML::Key << "bootstrap_p" << YAML::Value << k.bootstrap_p;
      if (k.heldout_rmse_deg >= 0) y << YAML::Key << "heldout_rmse_deg" << YAML::Value << k.heldout_rmse_deg;
      if (k.strides.done) {
        // The leave-one-stride-out check (diagnose.stride_check): per left-out stride the refit on the others.
        const auto& s = k.strides;
        y << YAML::Key << "stride_check" << YAML::Value << YAML::BeginMap;
        // value_left_out holds the first strides only where the check stopped once they rejected (stopped_early:
        // the rest could only widen the spread; jackknife_ci95 and heterogeneity_q are then lower bounds).
        y << YAML::Key << "strides" << YAML::Value << s.strides;
        y << YAML::Key << "stopped_early" << YAML::Value << s.stopped_early();
        y << YAML::Key << "value_left_out" << YAML::Value << YAML::Flow << s.value;
        y << YAML::Key << "ci95_left_out" << YAML::Value << YAML::BeginSeq;
        for (std::size_t j = 0; j < s.value.size(); ++j) y << YAML::Flow << YAML::BeginSeq << s.ci_lo[j] << s.ci_hi[j] << YAML::EndSeq;
        y << YAML::EndSeq;
        y << YAML::Key << "lr_left_out" << YAML::Value << YAML::Flow << s.lrt;
        y << YAML::Key << "delta_bic_left_out" << YAML::Value << YAML::Flow << s.delta_bic;
        y << YAML::Key << "jackknife_ci95" << YAML::Value << YAML::Flow << YAML::BeginSeq << s.lo << s.hi << YAML::EndSeq;
        y << YAML::Key << "off_value" << YAML::Value << s.off;
        y << YAML::Key << "holds_off" << YAML::Value << s.holds_off;
        y << YAML::Key << "heterogeneity_q" << YAML::Value << s.q;
        y << YAML::Key << "q_threshold" << YAML::Value << s.q_threshold;
        y << YAML::Key << "disagree" << YAML::Value << s.disagree;
        y << YAML::Key << "rejects" << YAML::Value << s.rejects();
        y << YAML::Key << "evaluations" << YAML::Value << s.evaluations;
        y << YAML::EndMap;
      }
      y << YAML::Key << "parameters" << YAML::Value << YAML::BeginMap;
      y << YAML::Key << k.key << YAML::Value << YAML::BeginMap << YAML::Key << "value" << YAML::Value << k.value
        << YAML::Key << "ci95" << YAML::Value << YAML::Flow << YAML::BeginSeq << k.ci_lo << k.ci_hi << YAML::EndSeq
        << YAML::Key << "ci95_at_bound" << YAML::Value << k.ci_open << YAML::Key << "unit" << YAML::Value << k.unit << YAML::Key << "at_bound" << YAML::Value << k.at_bound;
      {
        // The profile's coarse grid and the outer limits it may go on to (identify::ExtensionParameter).
        const identify::ExtensionParameter& ep = identify::find_extension(k.name).parameter;
        y << YAML::Key << "grid" << YAML::Value << YAML::Flow << YAML::BeginSeq << ep.lower << ep.upper << YAML::EndSeq << YAML::Key << "outer"
          << YAML::Value << YAML::Flow << YAML::BeginSeq << std::min(ep.outer_lower, ep.lower) << std::max(ep.outer_upper, ep.upper) << YAML::EndSeq;
      }
      y << YAML::EndMap;
      for (const auto& p : k.parameters)
        if (!p.fixed && p.name != k.parameters.back().name) y << YAML::Key << p.name << YAML::Value << p.value;
      y << YAML::EndMap;
      if (!k.shifts.empty()) {
        y << YAML::Key << "shifts" << YAML::Value << YAML::BeginMap;
        for (const auto& sh : k.shifts)
          y << YAML::Key << sh.name << YAML::Value << YAML::BeginMap << YAML::Key << "baseline" << YAML::Value << sh.baseline << YAML::Key
            << "with_candidate" << YAML::Value << sh.with_candidate << YAML::Key << "interval_half_width" << YAML::Value << sh.half_width
            << YAML::Key << "ratio" << YAML::Value << sh.ratio << YAML::EndMap;
        y << YAML::EndMap;
      }
      y << YAML::Key << "evaluations" << YAML::Value << k.evaluations;
    }
    y << YAML::EndMap;
  }
  y << YAML::EndSeq;
  y << YAML::Key << "evaluations" << YAML::Value << d.evaluations;
  y << YAML::Key << "wall_s" << YAML::Value << d.wall_s;
  if (ch) emit_chain(y, *ch);
  y << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}
}  // namespace

int cmd_diagnose(const config::Config& c, const RunOptions& o, const std::atomic<bool>* cancel) {
  const std::string& out_dir = o.out;
  const bool quiet = o.quiet;
  if (c.parameters.empty()) throw std::runtime_error(c.path + ": parameters: nothing to fit for the baseline");
  // Before minutes of refits: the folder can be written and is no input.
  const std::vector<std::string> outputs{"diagnosis.yaml", "diagnosis.txt", "diagnosis.html", "extended.yaml", "metatarsal_driven.yaml"};
  check_not_input(out_dir, c.trial_files, outputs);
  check_not_input(out_dir, {c.path});
  ensure_writable_dir(out_dir);
  for (const std::string& f : outputs) check_output_target((fs::path(out_dir) / f).string());
  const std::vector<identify::Trial> trials = lab::load_trials(c.trial_spec);
  std::vector<std::shared_ptr<const identify::StanceModel>> fit, held;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const bool h = std::find(c.diagnose_heldout.begin(), c.diagnose_heldout.end(), static_cast<int>(i)) != c.diagnose_heldout.end();
    (h ? held : fit).push_back(std::make_shared<identify::StanceModel>(trials[i], c.model));
  }
  for (int i : c.diagnose_heldout)
    if (i < 0 || i >= static_cast<int>(trials.size()))
      throw std::runtime_error(c.path + ": diagnose.heldout: trial index " + std::to_string(i) + " outside 0.." +
                               std::to_string(trials.size() - 1));
  if (fit.empty()) throw std::runtime_error(c.path + ": diagnose.heldout: every trial is held out, none left to fit");
  // A per-trial parameter (name@j) is a fit trial's own: j numbers the config's trials, and the
  // diagnosis numbers its fit trials, so the two must agree (held-out trials after the fit ones).
  for (const auto& p : c.parameters) {
    int j = -1;
    identify::split_trial_suffix(p.name, &j);
    if (j < 0) continue;
    if (j >= static_cast<int>(trials.size()))
      throw std::runtime_error(c.path + ": parameters." + p.name + ": trial index " + std::to_string(j) + ", but the config has " +
                               std::to_string(trials.size()) + " trial(s), numbered from 0");
    if (std::find(c.diagnose_heldout.begin(), c.diagnose_heldout.end(), j) != c.diagnose_heldout.end())
      throw std::runtime_error(c.path + ": parameters." + p.name + ": trial " + std::to_string(j) +
                               " is held out (diagnose.heldout), so nothing fits its own parameter; held-out trials take the model's value");
    const long before = std::count_if(c.diagnose_heldout.begin(), c.diagnose_heldout.end(), [j](int h) { return h < j; });
    if (before > 0)
      throw std::runtime_error(c.path + ": parameters." + p.name + ": trial " + std::to_string(*std::min_element(c.diagnose_heldout.begin(), c.diagnose_heldout.end())) +
                               " is held out before trial " + std::to_string(j) + ", so the diagnosis would number trial " + std::to_string(j) + " as " +
                               std::to_string(j - before) + "; list the held-out trials last in the trials (trial.strides or trial.files)");
  }
  const identify::SearchOptions so = o.search(c.search);
  identify::DiagnoseOptions dopt = c.diagnose;
  dopt.refit.threads = so.threads;
  dopt.refit.jacobian = so.jacobian;  // search.jacobian: the refits' Levenberg-Marquardt too
  auto log = [&](const std::string& s) { if (!quiet) std::cerr << "  " << s << "\n"; };
  // The first round is the diagnosis of the config's model (diagnosis.yaml, diagnosis.txt); later
  // rounds (diagnose.rounds) include what it named and diagnose again.
  identify::DiagnosisChain ch;
  try {
    ch = identify::diagnose_chain(fit, held, c.parameters, so, c.objective, dopt, cancel, log);
  } catch (const std::runtime_error& e) {
    const std::string what = c.path + ": " + e.what() + "; nothing was written to " + out_dir;
    if (!(cancel && cancel->load())) throw std::runtime_error(what);
    std::cerr << "gaitid: interrupted: " << what << "\n";
    return interrupted_exit_code();
  }
  const identify::Diagnosis& d = ch.rounds.front();
  ResultSet set(out_dir);  // one set, diagnosis.yaml renamed into place last (result_set.hpp)
  const std::string text = identify::diagnosis_text(d) + identify::chain_text(ch);
  set.add("diagnosis.txt", text);
  // Plots: the residual before and after the verdict, and every refitted candidate's profile.
  std::vector<Series> res{{"baseline", "#1f77b4", d.t, d.residual_deg}};
  for (const auto& k : d.candidates)
    if (k.name == (d.verdict.flagged.empty() ? d.verdict.cause : d.verdict.flagged) && !k.residual_deg.empty())
      res.push_back({"with " + k.name, "#d62728", d.t, k.residual_deg});
  set.add("residual.svg",
               svg_plot("Residual over stance (simulated - measured)", "time (s)", "ankle angle residual (deg)", res));
  for (const auto& k : d.candidates) {
    if (k.profile_values.empty()) continue;
    const auto stopped = std::count(k.profile_stopped.begin(), k.profile_stopped.end(), true);
    const std::string how = stopped == 0 ? "" : "; " + std::to_string(stopped) + " polished only until above the line";
    const identify::ExtensionParameter& ep = identify::find_extension(k.name).parameter;
    const double olo = std::min(ep.outer_lower, ep.lower), ohi = std::max(ep.outer_upper, ep.upper);
    auto num = [](double v) {
      char b[32];
      std::snprintf(b, sizeof b, "%g", v);
      return std::string(b);
    };
    const std::string range = ": grid " + num(ep.lower) + " to " + num(ep.upper) +
                              (olo != ep.lower || ohi != ep.upper ? ", continued up to " + num(olo) + " to " + num(ohi) : std::string());
    set.add("profile_" + k.name + ".svg",
                 svg_plot("Profile of " + k.name + " (baseline refitted at each value" + how + ")", k.key + " (" + k.unit + ")" + range,
                          "RMSE (deg)", {{k.name, "#2ca02c", k.profile_values, k.profile_rmse_deg}}));
  }
  // The page draws the held-out trials too: the baseline's parameters, all fixed, evaluated on them
  // (one evaluation, as `gaitid fit --fixed-from`).
  std::optional<identify::FitReport> held_report;
  if (!c.diagnose_heldout.empty() && !(cancel && cancel->load())) {
    config::Config hc = c;
    hc.parameters.clear();
    for (const auto& p : d.baseline.parameters) {
      int j = -1;
      identify::split_trial_suffix(p.name, &j);
      if (j < 0) hc.parameters.push_back({p.name, p.value, p.value, p.value, true, false});  // a fit trial's own: not here
    }
    std::vector<identify::Trial> ht;
    for (int i : c.diagnose_heldout) ht.push_back(trials[static_cast<std::size_t>(i)]);
    identify::FitSetup hs = config::fit_setup(hc, std::move(ht));
    hs.search = so;
    held_report = identify::Fit(std::move(hs)).run(nullptr, {}).report;
  }
  set.add("diagnosis.html", diagnosis_html(d, held_report ? &*held_report : nullptr, dopt, {o.time_axis, o.config}));
  set.add("extended.yaml", extended_yaml(ch, c));
  if (const std::string md = metatarsal_driven_yaml(ch.rounds.front(), c); !md.empty()) set.add("metatarsal_driven.yaml", md);
  else set.retire("metatarsal_driven.yaml");  // not this run's model: an earlier run's must not stand beside it
  set.add("diagnosis.yaml", to_yaml(d, c, &ch));
  set.commit("diagnosis.yaml");
  std::cout << text;
  return cancel && cancel->load() ? interrupted_exit_code() : 0;
}

}  // namespace gaitid::cli
