// gaitid_detection_limits: for each catalogue extension, synthetic orthosis trials (gaitid's gait
// pattern, AFO k = 50, alpha = 0.85, 0.3 deg noise) with the effect hidden at a ladder of
// magnitudes, each handed to diagnose() as plain data. Prints, per entry and magnitude, the verdict
// and whether its interval covers the truth; the detection limit is the smallest magnitude from
// which every larger one was named. Minutes per entry: a study, not a test.
//   gaitid_detection_limits [--entries a,b] [--seeds N] [--seed0 S] [--threads N] [--top N] [--magnitudes x,y] [--local lm]
// --seed0 S: the first noise seed (500); --local: the baseline search's polish (lm, as the hidden-effect test).
// --top N: only the N largest magnitudes of each ladder (interval coverage over seeds).
// --magnitudes x,y: this ladder (user units) instead of each entry's own (with one --entries entry).
// --bootstrap B: the verdict by the threshold calibrated on B null trials (diagnose.threshold: bootstrap);
//   the line also says what the fixed Delta BIC rule would have named from the same refits.
// --null: trials without any effect (false alarms); magnitudes are ignored.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "gaitid/identify/diagnose.hpp"
#include "gaitid/identify/synthetic.hpp"
#include "hidden_trial.hpp"

using namespace gaitid::identify;
using namespace gaitid::study;

int main(int argc, char** argv) {
  std::vector<std::string> entries;
  std::vector<double> magnitudes;
  int seeds = 1, threads = 2, top = 0, bootstrap = 0;
  bool null_trials = false;
  unsigned seed0 = 500;
  std::string local = "lm";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--entries") && i + 1 < argc) {
      std::stringstream ss(argv[++i]);
      std::string e;
      while (std::getline(ss, e, ',')) entries.push_back(e);
    } else if (!std::strcmp(argv[i], "--magnitudes") && i + 1 < argc) {
      std::stringstream ss(argv[++i]);
      std::string m;
      while (std::getline(ss, m, ',')) magnitudes.push_back(std::atof(m.c_str()));
    } else if (!std::strcmp(argv[i], "--seeds") && i + 1 < argc) {
      seeds = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--local") && i + 1 < argc) {
      local = argv[++i];
    } else if (!std::strcmp(argv[i], "--seed0") && i + 1 < argc) {
      seed0 = static_cast<unsigned>(std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--bootstrap") && i + 1 < argc) {
      bootstrap = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--null")) {
      null_trials = true;
    } else if (!std::strcmp(argv[i], "--top") && i + 1 < argc) {
      top = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: gaitid_detection_limits [--entries a,b] [--seeds N] [--seed0 S] [--threads N] [--top N] [--magnitudes x,y] [--local lm|bobyqa]\n");
      return 2;
    }
  }
  // Magnitude ladders (user units), from below to above the hidden-effect tests' ranges.
  const std::map<std::string, std::vector<double>> ladder = {
      {"afo_damping", {0.5, 1.0, 2.0, 4.0}},        {"afo_neutral_angle", {1.0, 2.0, 3.0, 5.0}},
      {"afo_bilinear", {75.0, 100.0, 150.0, 250.0}}, {"metatarsal_damping", {5.0, 10.0, 20.0, 40.0}},
      {"midfoot_contact", {1e6, 3e6, 1e7, 3e7}},    {"moment_delay", {5.0, 10.0, 15.0, 25.0}},
      {"ground_offset", {0.5, 1.0, 2.0, 3.0}},      {"activation_lag", {10.0, 20.0, 40.0}},
      {"heel_pad_exponent", {2.0, 2.5, 3.0}},        {"heel_drop", {1.0, 2.0, 4.0}},
  };
  if (null_trials) entries = {extension_catalogue().front().name}, magnitudes = {0.0};
  if (entries.empty())
    for (const auto& e : extension_catalogue()) entries.push_back(e.name);
  std::printf("%-20s %10s %5s  %-20s %10s %22s %8s %s\n", "entry", "magnitude", "seed", "verdict", "fitted", "95% interval",
              "dBIC", "(the hidden entry's own refit)");
  for (const auto& name : entries) {
    const Extension& ext = find_extension(name);
    double limit = -1;
    // An entry without a tuned ladder gets one from its refit range: 1, 2, 4 and 8 probes (linear), or
    // 40 to 85 % of the way from its lower to its upper bound in log (log-scaled).
    std::vector<double> mags = magnitudes;
    if (mags.empty() && ladder.count(name)) mags = ladder.at(name);
    if (mags.empty()) {
      const ExtensionParameter& p = ext.parameter;
      for (double f : {1.0, 2.0, 4.0, 8.0}) mags.push_back(p.log_scale ? p.lower * std::pow(p.upper / p.lower, 0.25 + 0.15 * std::log2(2 * f)) : f * p.probe);
    }
    if (top > 0 && top < static_cast<int>(mags.size())) mags.erase(mags.begin(), mags.end() - top);
    int runs = 0, covered = 0;
    for (double mag : mags) {
      int named = 0;
      for (int s = 0; s < seeds; ++s) {
        const unsigned seed = seed0 + static_cast<unsigned>(s);
        const ModelOptions truth = null_trials ? [] {
          ModelOptions t = hidden_base_options();
          t.afo_k = 50;
          t.alpha = 0.85;
          return t;
        }()
                                               : hidden_truth(ext, mag);
        Trial trial;
        try {
          trial = synthesize_trial(hidden_pattern(truth), truth, 0.3, seed, "detection limit " + name);
        } catch (const std::exception& e) {
          std::printf("%-20s %10.4g %5u  truth simulation failed: %s\n", name.c_str(), mag, seed, e.what());
          continue;
        }
        auto model = std::make_shared<StanceModel>(trial, hidden_fit_options());
        SearchOptions so;
        so.starts = 4;
        so.max_evals = 120;
        so.local_max_evals = 60;
        so.local = local;
        so.seed = seed;
        so.threads = threads;
        DiagnoseOptions d;
        d.refit.threads = threads;
        d.bootstrap_trials = bootstrap;
        d.bootstrap_seed = seed;
        const Diagnosis r = diagnose({model}, {}, {{"afo.k", 20, 1, 300, false, true}, {"alpha", 1.0, 0.4, 1.2, false, false}}, so,
                                     ObjectiveOptions{}, d);
        const bool ok = !null_trials && r.verdict.cause == name;
        // The fixed rule's verdict from the same refits (Delta BIC below -min_delta_bic, LRT p < lrt_alpha).
        std::string fixed = "none";
        double best_bic = 0;
        for (const auto& c : r.candidates)
          if (c.note.empty() && c.delta_bic < -d.min_delta_bic && c.lrt_p < d.lrt_alpha && c.delta_bic < best_bic)
            fixed = c.name, best_bic = c.delta_bic;
        named += ok;
        // The hidden entry's own refit, whatever the verdict: its estimate, interval and Delta BIC.
        const CandidateResult* own = nullptr;
        for (const auto& c : r.candidates)
          if (c.name == name) own = &c;
        char ci[64] = "-";
        if (own) std::snprintf(ci, sizeof ci, "[%.4g, %.4g]", own->ci_lo, own->ci_hi);
        const bool covers = own && own->ci_lo <= mag && mag <= own->ci_hi;
        ++runs;
        covered += covers;
        const std::string verdict = r.verdict.cause + (r.verdict.flagged.empty() ? "" : "(" + r.verdict.flagged + ")");
        std::printf("%-20s %10.4g %5u  %-20s %10.4g %22s %8.1f %s", null_trials ? "null" : name.c_str(), mag, seed, verdict.c_str(),
                    own ? own->value : 0.0, ci, own ? own->delta_bic : 0.0, covers ? "covers" : "misses");
        if (bootstrap > 0)
          std::printf("  LR %.2f threshold %.2f flag %.2f; fixed rule: %s", own ? own->lrt : 0.0, r.calibration.threshold,
                      r.calibration.flag_threshold, fixed.c_str());
        std::printf("\n");
        std::fflush(stdout);
      }
      if (named == seeds && limit < 0) limit = mag;
      if (named < seeds) limit = -1;  // a larger magnitude missed: the limit lies above
    }
    std::printf("%-20s detection limit (all seeds named from here up): %s; its own interval covered the truth in %d of %d\n",
                name.c_str(), limit < 0 ? "above the ladder" : std::to_string(limit).c_str(), covered, runs);
  }
  return 0;
}
