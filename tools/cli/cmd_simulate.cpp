// `gaitid simulate CONFIG --out TRIAL.csv`: a synthetic trial (gaitid's gait pattern, or the config's
// measured trial with the source's recipe) with the config's truth, in gaitid's CSV layout.
#include "cmd_simulate.hpp"

#include <cmath>
#include <unistd.h>

#include "result_set.hpp"

#include <filesystem>
#include <iostream>
#include <sstream>

#include "gaitid/identify/synthetic.hpp"
#include "gaitid/lab/gaitid_csv_trial.hpp"
#include "gaitid/lab/trial_formats.hpp"

namespace gaitid::cli {

namespace fs = std::filesystem;

namespace {
identify::ModelOptions truth_options(const config::Config& c) {
  identify::ModelOptions o = c.model;
  for (const auto& [k, v] : c.truth) identify::apply_parameter(o, k, v);
  return o;
}
}  // namespace

int cmd_simulate(const config::Config& c, const std::string& out, double noise, bool noise_set, unsigned seed,
                 bool seed_set, const std::string& cmdline) {
  const identify::ModelOptions truth = truth_options(c);
  const double nd = noise_set ? noise : c.noise_deg;
  if (!(nd >= 0.0) || !std::isfinite(nd))
    throw std::runtime_error(std::string(noise_set ? "--noise-deg" : c.path + ": synthetic.noise_deg") + ": expected a number >= 0, found " +
                             config::number_text(nd));
  check_output_target(out);
  check_not_input(out, {c.path});
  {
    // Before simulating: the folder must exist and take a file (as root, access() says yes to a
    // read-only folder; the write itself still fails cleanly).
    const fs::path dir = fs::path(out).parent_path().empty() ? fs::path(".") : fs::path(out).parent_path();
    if (!fs::is_directory(dir) || ::access(dir.c_str(), W_OK) != 0)
      throw std::runtime_error(out + ": expected a writable folder '" + dir.string() + "', found " +
                               (fs::is_directory(dir) ? "one that is not writable" : "none (it does not exist)"));
  }
  const unsigned sd = seed_set ? seed : c.synthetic_seed;
  std::vector<std::pair<std::string, identify::Trial>> outputs;  // path, trial
  if (c.synthetic_base == "trial") {
    // The source's recipe for orthosis trials: the measured (barefoot) trial's driven kinematics and
    // ankle moment; only the stance ankle (and toes) are replaced by the simulation with the truth.
    // Several stance windows (trial.strides) give one trial file per stride: OUT_0.csv, OUT_1.csv, ...
    // (stride j's noise seeded by identify::stride_seed), fitted together with trial.files.
    const std::vector<identify::Trial> base = lab::load_trials(c.trial_spec);
    if (base.empty()) throw std::runtime_error(c.path + ": synthetic.base: trial: the trial section yields no stance window");
    for (std::size_t j = 0; j < base.size(); ++j) {
      identify::Trial pattern = base[j];
      std::ostringstream prov;
      prov << "SYNTHETIC (gaitid simulate from the measured trial '" << pattern.name << "': its driven kinematics and measured ankle "
           << "moment, the stance ankle and toes simulated; not measured; base " << pattern.provenance << "). truth:";
      // Sample-aligned, fixed-point truth (identify::measured_truth_base); fit it at the trial's own samples.
      identify::MeasuredTruthBase b = identify::measured_truth_base(pattern, truth);
      std::cerr << pattern.name << ": stance start moved onto the sample at " << b.trial.stance_start
                << " s; the noise-free truth reproduces its own trial to " << b.self_rmse_deg << " deg RMSE; fit it with model.output_dt = "
                << b.trial.time[1] - b.trial.time[0] << " s\n";
      const std::string name = (base.size() > 1 ? pattern.name : c.trial_name) + "_synthetic" + (truth.afo ? "_orthosis" : "");
      for (const auto& [k, v] : c.truth) prov << " " << k << "=" << v;
      const unsigned sj = identify::stride_seed(sd, j);
      prov << "; noise " << nd << " deg; seed " << sj;
      identify::Trial trial = identify::synthesize_trial(b.trial, truth, nd, sj, prov.str());
      trial.name = name;
      std::string path = out;
      if (base.size() > 1) {
        const fs::path o(out);
        path = (o.parent_path() / (o.stem().string() + "_" + std::to_string(j) + o.extension().string())).string();
      }
      outputs.emplace_back(path, std::move(trial));
    }
  } else {
    identify::GaitPatternSpec sp = c.pattern;
    sp.heel = truth.heel;
    sp.forefoot = truth.forefoot;
    identify::Trial pattern = identify::make_gait_pattern(sp);
    std::ostringstream prov;
    prov << "SYNTHETIC (gaitid simulate; gait pattern of gaitid, not measured). truth:";
    for (const auto& [k, v] : c.truth) prov << " " << k << "=" << v;
    prov << "; noise " << nd << " deg; seed " << sd;
    identify::Trial trial = identify::synthesize_trial(pattern, truth, nd, sd, prov.str());
    trial.name = c.trial_name;
    outputs.emplace_back(out, std::move(trial));
  }
  for (const auto& [path, trial] : outputs) {  // every truth simulated before the first file is written
    check_output_target(path);
    lab::write_trial_csv(path, trial, cmdline);
    std::cerr << "wrote " << path << " (" << trial.time.size() << " samples, stance " << trial.stance_start << "-"
              << trial.stance_end << " s)\n";
  }
  return 0;
}

}  // namespace gaitid::cli
