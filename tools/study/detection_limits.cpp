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
// --fixed-initial: the baseline fits (afo.k, alpha) only, with the initial ankle state as the swing window gives it;
//   by default it also fits the initial angle and rate offsets (initial.ankle, initial.ankle_velocity), as
//   configs/diagnose_orthosis.yaml and the hidden-effect tests do.
// --profile: after each line, every candidate's statistic, largest headline shift and profile (value:cost).
// --null: trials without any effect (false alarms); magnitudes are ignored.
// --noise-lag1 R: AR(1) noise of lag-1 autocorrelation R (the same 0.3 deg level) instead of white noise: the
//   correlated model error of a real trial's residual (0.87-0.94 on Moore 2015 and subject01).
// --uncertainty auto|white|ar1: the candidates' interval line and the fixed rule's statistic (DiagnoseOptions::uncertainty;
//   auto: white on these synthetic trials).
// --only-own: refit the hidden entry alone (its interval's coverage over seeds, a tenth of the time).
// --strides N: N strides per trial (the same gait pattern and truth, stride j's noise seeded stride_seed(seed, j)),
//   diagnosed together; --stride-check auto|on|off: DiagnoseOptions::stride_check (auto: off on these synthetic
//   trials). Where the check ran, the line also says what the verdict would have been without it.
// --per-stride-offsets: the baseline's heel-strike offsets per stride (initial.ankle@j, initial.ankle_velocity@j)
//   instead of shared; --stride-rate-offsets a,b,... / --stride-angle-offsets a,b,...: stride j's truth starts
//   its stance at an ankle rate (rad/s) / angle (rad) that far from what its swing window gives (element j,
//   cycled): a per-stride heel-strike error with known truth.
// --multiples a,b: magnitudes a, b, ... times each entry's detection limit (the `limit` table below:
//   the lower ends of the hidden-effect tests' ranges) instead of the ladders (issue 13's table: 1,2,4).
// Each line also gives the baseline's afo.k and alpha with their 95 % intervals (truth 50, 0.85), whether
// the truth lies outside them (the effect, not modelled, moved the answer), and the verdict of both rules
// with the inconclusive flag; a summary line per entry and magnitude counts them.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "gaitid/identify/diagnose.hpp"
#include "gaitid/identify/synthetic.hpp"

using namespace gaitid::identify;

int main(int argc, char** argv) {
  std::vector<std::string> entries;
  std::vector<double> magnitudes, multiples;
  int seeds = 1, threads = 2, top = 0, bootstrap = 0;
  bool null_trials = false, show_profile = false, free_initial = true;
  unsigned seed0 = 500;
  std::string local = "lm", uncertainty = "auto";
  double noise_lag1 = 0.0;
  bool only_own = false;
  int strides = 1;
  bool per_stride_offsets = false;
  std::vector<double> stride_rate_offsets, stride_angle_offsets;
  std::string stride_check = "auto";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--entries") && i + 1 < argc) {
      std::stringstream ss(argv[++i]);
      std::string e;
      while (std::getline(ss, e, ',')) entries.push_back(e);
    } else if (!std::strcmp(argv[i], "--magnitudes") && i + 1 < argc) {
      std::stringstream ss(argv[++i]);
      std::string m;
      while (std::getline(ss, m, ',')) magnitudes.push_back(std::atof(m.c_str()));
    } else if (!std::strcmp(argv[i], "--multiples") && i + 1 < argc) {
      std::stringstream ss(argv[++i]);
      std::string m;
      while (std::getline(ss, m, ',')) multiples.push_back(std::atof(m.c_str()));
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
    } else if (!std::strcmp(argv[i], "--fixed-initial")) {
      free_initial = false;
    } else if (!std::strcmp(argv[i], "--free-initial")) {  // the default; kept so that earlier command lines still run
      free_initial = true;
    } else if (!std::strcmp(argv[i], "--profile")) {
      show_profile = true;
    } else if (!std::strcmp(argv[i], "--noise-lag1") && i + 1 < argc) {
      noise_lag1 = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--uncertainty") && i + 1 < argc) {
      uncertainty = argv[++i];
    } else if (!std::strcmp(argv[i], "--strides") && i + 1 < argc) {
      strides = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--per-stride-offsets")) {
      per_stride_offsets = true;
    } else if ((!std::strcmp(argv[i], "--stride-rate-offsets") || !std::strcmp(argv[i], "--stride-angle-offsets")) && i + 1 < argc) {
      std::vector<double>& v = !std::strcmp(argv[i], "--stride-rate-offsets") ? stride_rate_offsets : stride_angle_offsets;
      std::stringstream ss(argv[++i]);
      for (std::string x; std::getline(ss, x, ',');) v.push_back(std::atof(x.c_str()));
    } else if (!std::strcmp(argv[i], "--stride-check") && i + 1 < argc) {
      stride_check = argv[++i];
    } else if (!std::strcmp(argv[i], "--only-own")) {
      only_own = true;
    } else if (!std::strcmp(argv[i], "--null")) {
      null_trials = true;
    } else if (!std::strcmp(argv[i], "--top") && i + 1 < argc) {
      top = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: gaitid_detection_limits [--entries a,b] [--seeds N] [--seed0 S] [--threads N] [--top N] [--magnitudes x,y] [--local lm|bobyqa] [--bootstrap B] [--multiples a,b] [--null] [--fixed-initial] [--profile] [--noise-lag1 R] [--uncertainty auto|white|ar1] [--only-own] [--strides N] [--stride-check auto|on|off] [--per-stride-offsets] [--stride-rate-offsets a,b] [--stride-angle-offsets a,b]\n");
      return 2;
    }
  }
  if (per_stride_offsets && !free_initial) {
    std::fprintf(stderr, "gaitid_detection_limits: --per-stride-offsets fits the heel-strike offsets per stride; --fixed-initial fits none\n");
    return 2;
  }
  // Magnitude ladders (user units), from below to above the hidden-effect tests' ranges.
  const std::map<std::string, std::vector<double>> ladder = {
      {"afo_damping", {0.5, 1.0, 2.0, 4.0}},        {"afo_neutral_angle", {1.0, 2.0, 3.0, 5.0}},
      {"afo_bilinear", {75.0, 100.0, 150.0, 250.0}}, {"metatarsal_damping", {5.0, 10.0, 20.0, 40.0}},
      {"midfoot_contact", {1e6, 3e6, 1e7, 3e7}},    {"moment_delay", {5.0, 10.0, 15.0, 25.0}},
      {"ground_offset", {0.5, 1.0, 2.0, 3.0}},      {"activation_lag", {10.0, 20.0, 40.0}},
      {"heel_pad_exponent", {2.0, 2.5, 3.0}},        {"heel_drop", {1.0, 2.0, 4.0}},
  };
  // Detection limits at 0.3 deg noise (user units): the lower ends of the ranges the hidden-effect test
  // draws from (tests/identify/test_diagnose.cpp), measured with this tool; afo_damping's from the
  // bootstrap rule (5 of 5 at c = 3, seeds 700-704).
  const std::map<std::string, double> limit_of = {
      {"afo_damping", 3.0},        {"afo_neutral_angle", 3.0}, {"afo_bilinear", 400.0}, {"metatarsal_damping", 20.0},
      {"midfoot_contact", 1e7},    {"moment_delay", 15.0},     {"ground_offset", 2.0},
      {"activation_lag", 40.0},    {"heel_drop", 1.0},  // seeds 500-502, 3 of 3 (issue 13); heel_pad_exponent: none in [1, 3]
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
    if (mags.empty() && !multiples.empty()) {
      if (!limit_of.count(name)) {
        std::fprintf(stderr, "gaitid_detection_limits: no detection limit recorded for '%s' (--multiples needs one)\n", name.c_str());
        return 2;
      }
      for (double f : multiples) mags.push_back(f * limit_of.at(name));
    }
    if (mags.empty() && ladder.count(name)) mags = ladder.at(name);
    if (mags.empty()) {
      const ExtensionParameter& p = ext.parameter;
      for (double f : {1.0, 2.0, 4.0, 8.0}) mags.push_back(p.log_scale ? p.lower * std::pow(p.upper / p.lower, 0.25 + 0.15 * std::log2(2 * f)) : f * p.probe);
    }
    if (top > 0 && top < static_cast<int>(mags.size())) mags.erase(mags.begin(), mags.end() - top);
    int runs = 0, covered = 0;
    for (double mag : mags) {
      int named = 0, flagged = 0, fixed_named = 0, fixed_flagged = 0, k_out = 0, a_out = 0, moved = 0, moved_caught = 0, moved_caught_fixed = 0, done = 0;
      int listed = 0, robust_k_in = 0, robust_a_in = 0, moved_robust_in = 0, moved_caught_or_robust = 0;
      std::vector<double> k_shift, a_shift;
      for (int s = 0; s < seeds; ++s) {
        const unsigned seed = seed0 + static_cast<unsigned>(s);
        const ModelOptions truth = null_trials ? hidden_effect_truth() : hidden_effect_truth(ext, mag);
        std::vector<std::shared_ptr<const StanceModel>> fit;
        try {
          for (int j = 0; j < strides; ++j) {
            ModelOptions tj = truth;
            const auto sj = static_cast<std::size_t>(j);
            if (!stride_rate_offsets.empty()) tj.initial_ankle_velocity_offset = stride_rate_offsets[sj % stride_rate_offsets.size()];
            if (!stride_angle_offsets.empty()) tj.initial_ankle_offset = stride_angle_offsets[sj % stride_angle_offsets.size()];
            fit.push_back(std::make_shared<StanceModel>(
                synthesize_trial(gait_pattern_for(tj), tj, 0.3, stride_seed(seed, sj), "detection limit " + name, noise_lag1),
                hidden_effect_fit_model()));
          }
        } catch (const std::exception& e) {
          std::printf("%-20s %10.4g %5u  truth simulation failed: %s\n", name.c_str(), mag, seed, e.what());
          continue;
        }
        const SearchOptions so = hidden_effect_search(seed, threads, local);
        DiagnoseOptions d;
        d.refit.threads = threads;
        d.bootstrap_trials = bootstrap;
        d.bootstrap_seed = seed;
        d.uncertainty = uncertainty;
        d.stride_check = stride_check;
        if (only_own && !null_trials) d.candidates = {name};
        // The initial ankle state's offsets from the swing window: nuisance parameters of the baseline (--fixed-initial: none).
        const Diagnosis r = diagnose(fit, {}, per_stride_offsets ? hidden_effect_baseline_per_stride(strides) : hidden_effect_baseline(free_initial), so,
                                     ObjectiveOptions{}, d);
        const bool ok = !null_trials && r.verdict.cause == name;
        // The fixed rule's verdict from the same refits (Delta BIC below -min_delta_bic, LRT p < lrt_alpha,
        // flagged at lrt_alpha / candidates): decide_verdict on a copy without the calibration. With the
        // stride check on, it reads the checks the calibrated rule's verdict ran (a candidate only the
        // fixed rule would take may be unchecked there).
        Diagnosis fixed_d = r;
        fixed_d.calibration = Calibration{};
        decide_verdict(fixed_d, d, false);
        const Verdict& fv = fixed_d.verdict;
        const std::string fixed = fv.cause + (fv.flagged.empty() ? "" : "(" + fv.flagged + ")");
        auto alarm = [&](const Verdict& v) { return v.cause != "none"; };
        // On null trials "named" counts false alarms that name an entry, "named-or-flagged" any verdict but none.
        named += null_trials ? alarm(r.verdict) && r.verdict.cause != "inconclusive" : ok;
        flagged += null_trials ? alarm(r.verdict) : r.verdict.names_or_flags(name);
        fixed_named += null_trials ? fv.cause != "none" && fv.cause != "inconclusive" : fv.cause == name;
        fixed_flagged += null_trials ? alarm(fv) : fv.names_or_flags(name);
        ++done;
        // The baseline's headline parameters (the effect hidden, not modelled) against the truth.
        double kb = 0, klo = 0, khi = 0, ab = 0, alo = 0, ahi = 0;
        for (const auto& p : r.baseline.parameters) {
          const double lo = p.profiled ? p.profile_lo : p.ci_lo, hi = p.profiled ? p.profile_hi : p.ci_hi;
          if (p.name == "afo.k") kb = p.value, klo = lo, khi = hi;
          if (p.name == "alpha") ab = p.value, alo = lo, ahi = hi;
        }
        const bool kx = !(klo <= 50.0 && 50.0 <= khi), ax = !(alo <= 0.85 && 0.85 <= ahi);
        k_out += kx;
        a_out += ax;
        k_shift.push_back(kb - 50.0);
        a_shift.push_back(ab - 0.85);
        // The range over the candidates the data cannot rule out (RobustRange), against the truth.
        double krl = klo, krh = khi, arl = alo, arh = ahi;
        for (const auto& rr : r.robust) {
          if (rr.name == "afo.k") krl = rr.robust_lo, krh = rr.robust_hi;
          if (rr.name == "alpha") arl = rr.robust_lo, arh = rr.robust_hi;
        }
        const bool krin = krl <= 50.0 && 50.0 <= krh, arin = arl <= 0.85 && 0.85 <= arh;
        robust_k_in += krin;
        robust_a_in += arin;
        listed += null_trials ? alarm(r.verdict) : r.verdict.names_flags_or_lists(name);
        if (kx || ax) {
          ++moved;
          moved_caught += null_trials ? alarm(r.verdict) : r.verdict.names_or_flags(name);
          moved_caught_fixed += null_trials ? alarm(fv) : fv.names_or_flags(name);
          moved_robust_in += krin && arin;
          moved_caught_or_robust += (null_trials ? alarm(r.verdict) : r.verdict.names_flags_or_lists(name)) || (krin && arin);
        }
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
        std::printf("  baseline k %.2f [%.2f, %.2f]%s alpha %.3f [%.3f, %.3f]%s", kb, klo, khi, kx ? " (truth out)" : "", ab, alo,
                    ahi, ax ? " (truth out)" : "");
        std::printf("  not ruled out: k [%.2f, %.2f]%s alpha [%.3f, %.3f]%s", krl, krh, krin ? "" : " (truth out)", arl, arh, arin ? "" : " (truth out)");
        if (std::any_of(r.candidates.begin(), r.candidates.end(), [](const CandidateResult& c) { return c.strides.done; })) {
          // The verdict from the same refits without the stride check's results.
          Diagnosis unchecked = r;
          for (auto& c : unchecked.candidates) c.strides = StrideCheck{};
          decide_verdict(unchecked, d, false);
          std::printf("  without the stride check: %s%s", unchecked.verdict.cause.c_str(),
                      unchecked.verdict.flagged.empty() ? "" : ("(" + unchecked.verdict.flagged + ")").c_str());
          for (const auto& c : r.candidates)
            if (c.strides.done)
              std::printf("  %s across strides [%.4g, %.4g]%s Q %.3g%s", c.name.c_str(), c.strides.lo, c.strides.hi, c.strides.holds_off ? " holds off" : "",
                          c.strides.q, c.strides.rejects() ? " rejected" : "");
        }
        if (!r.verdict.alternatives.empty()) {
          std::printf("  alternatives");
          for (const auto& a : r.verdict.alternatives) std::printf(" %s", a.c_str());
        }
        {
          // The flag statistic: the largest likelihood ratio among the candidates that would move a
          // headline parameter by more than its interval (the fixed rule flags when its LRT p < lrt_alpha /
          // refitted candidates, the bootstrap rule when it exceeds the calibrated flag threshold), to read
          // the flag's power against its false alarms at other thresholds.
          const CandidateResult* fs = nullptr;
          int refitted = 0;
          for (const auto& c : r.candidates) {
            if (!c.note.empty() || !c.refit_ok) continue;
            ++refitted;
            if (c.max_shift_ratio > 1.0 && (!fs || c.lrt > fs->lrt)) fs = &c;
          }
          if (fs) std::printf("  flag LR %.2f (%s, shift %.2f, of %d)", fs->lrt, fs->name.c_str(), fs->max_shift_ratio, refitted);
          else std::printf("  flag LR - (of %d)", refitted);
        }
        std::printf("  %.1f s\n", r.wall_s);
        if (show_profile) {
          // The cost at the truth (the hidden entry at its magnitude, k 50, alpha 0.85), in the profile's units:
          // a profile that stays above it stopped in another basin.
          std::vector<ParameterSpec> ts{{"afo.k", 50, 50, 50, true, false}, {"alpha", 0.85, 0.85, 0.85, true, false}};
          if (!null_trials) {
            const double v = mag * ext.parameter.to_model;
            ts.push_back({ext.parameter.parameter, v, v, v, true, false});
          }
          std::vector<double> tv;
          for (const auto& t : ts) tv.push_back(t.initial);
          const Evaluation te = Objective(fit, ParameterTransform(ts), ObjectiveOptions{}).evaluate_values(tv);
          std::printf("    cost at the truth %.4f (baseline %.4f)\n", te.cost, r.baseline_search.cost_final);
        }
        if (show_profile)
          for (const auto& c : r.candidates) {
            if (!c.note.empty()) continue;
            std::printf("    %-20s LR %7.2f dBIC %7.1f shift %.2f (%s)  profile", c.name.c_str(), c.lrt, c.delta_bic, c.max_shift_ratio,
                        c.max_shift_parameter.c_str());
            for (std::size_t g = 0; g < c.profile_values.size(); ++g)
              std::printf(" %.4g:%.4f", c.profile_values[g], g < c.profile_rmse_deg.size() ? c.profile_rmse_deg[g] : 0.0);
            std::printf("\n");
          }
        std::fflush(stdout);
      }
      auto median = [](std::vector<double> v) {
        if (v.empty()) return 0.0;
        std::sort(v.begin(), v.end());
        return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
      };
      auto range = [](const std::vector<double>& v) {
        if (v.empty()) return std::pair<double, double>{0, 0};
        return std::pair<double, double>{*std::min_element(v.begin(), v.end()), *std::max_element(v.begin(), v.end())};
      };
      const auto kr = range(k_shift), ar = range(a_shift);
      std::printf("SUMMARY %-20s %10.4g  trials %d  %s %d/%d  named-or-flagged %d/%d  fixed rule: named %d/%d, named-or-flagged %d/%d  "
                  "k shift median %+.2f (%+.2f..%+.2f), truth outside k's interval %d/%d  alpha shift median %+.3f (%+.3f..%+.3f), outside %d/%d  "
                  "moved (k or alpha past its interval) %d: named-or-flagged %d (bootstrap), %d (fixed)",
                  null_trials ? "null" : name.c_str(), mag, done, bootstrap > 0 ? "named (bootstrap)" : "named", named, done, flagged, done,
                  fixed_named, done, fixed_flagged, done, median(k_shift), kr.first, kr.second, k_out, done, median(a_shift), ar.first,
                  ar.second, a_out, done, moved, moved_caught, moved_caught_fixed);
      std::printf("  named, flagged or listed %d/%d  truth inside the range not ruled out: k %d/%d, alpha %d/%d  moved: both inside %d/%d, "
                  "named, flagged, listed or both inside %d/%d\n",
                  listed, done, robust_k_in, done, robust_a_in, done, moved_robust_in, moved, moved_caught_or_robust, moved);
      std::fflush(stdout);
      if (named == seeds && limit < 0) limit = mag;
      if (named < seeds) limit = -1;  // a larger magnitude missed: the limit lies above
    }
    std::printf("%-20s detection limit (all seeds named from here up): %s; its own interval covered the truth in %d of %d\n",
                name.c_str(), limit < 0 ? "above the ladder" : std::to_string(limit).c_str(), covered, runs);
  }
  return 0;
}
