// gaitid_lr_calibration: is the profile-likelihood threshold calibrated? For one catalogue entry
// hidden at one magnitude in synthetic orthosis trials (gaitid's gait pattern, AFO k = 50,
// alpha = 0.85, 0.3 deg noise, the hidden-effect test's model), each seed gets two multi-start fits:
// everything free (afo.k, alpha, the entry's parameter, optionally initial.ankle and
// initial.ankle_velocity), and the same with the entry's parameter held at the truth. The
// likelihood-ratio statistic (RSS_held - RSS_free) / s^2 should fall below chi2(1, 0.95) = 3.84 in
// about 95 % of seeds; a negative value means the free fit missed its minimum.
//   gaitid_lr_calibration --entry NAME --magnitude X [--seeds 10] [--seed0 300] [--nuisance]
//                         [--local lm] [--starts 8] [--max-evals 400] [--threads 2]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "gaitid/identify/diagnose.hpp"
#include "gaitid/identify/search.hpp"
#include "gaitid/identify/synthetic.hpp"

using namespace gaitid::identify;

int main(int argc, char** argv) {
  std::string entry, local = "lm";
  double magnitude = 0;
  int seeds = 10, starts = 8, max_evals = 400, threads = 2;
  unsigned seed0 = 300;
  bool nuisance = false, have_mag = false;
  for (int i = 1; i < argc; ++i) {
    auto next = [&](const char* what) -> const char* {
      if (i + 1 >= argc) { std::fprintf(stderr, "gaitid_lr_calibration: %s needs a value\n", what); std::exit(2); }
      return argv[++i];
    };
    if (!std::strcmp(argv[i], "--entry")) entry = next("--entry");
    else if (!std::strcmp(argv[i], "--magnitude")) { magnitude = std::atof(next("--magnitude")); have_mag = true; }
    else if (!std::strcmp(argv[i], "--seeds")) seeds = std::atoi(next("--seeds"));
    else if (!std::strcmp(argv[i], "--seed0")) seed0 = static_cast<unsigned>(std::atoi(next("--seed0")));
    else if (!std::strcmp(argv[i], "--local")) local = next("--local");
    else if (!std::strcmp(argv[i], "--starts")) starts = std::atoi(next("--starts"));
    else if (!std::strcmp(argv[i], "--max-evals")) max_evals = std::atoi(next("--max-evals"));
    else if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(next("--threads"));
    else if (!std::strcmp(argv[i], "--nuisance")) nuisance = true;
    else {
      std::fprintf(stderr, "usage: gaitid_lr_calibration --entry NAME --magnitude X [--seeds N] [--seed0 S] [--nuisance] [--local lm] "
                           "[--starts N] [--max-evals N] [--threads N]\n");
      return 2;
    }
  }
  if (entry.empty() || !have_mag) {
    std::fprintf(stderr, "gaitid_lr_calibration: --entry and --magnitude are required\n");
    return 2;
  }
  try {
    const Extension& e = find_extension(entry);
    const ExtensionParameter& P = e.parameter;
    const ModelOptions truth = hidden_effect_truth(e, magnitude);
    const Trial pattern = gait_pattern_for(truth);
    const ModelOptions fo = hidden_effect_fit_model();
    const double lo = std::min(P.lower, P.upper) * P.to_model, hi = std::max(P.lower, P.upper) * P.to_model;
    std::printf("gaitid_lr_calibration: %s = %g %s, %d seeds from %u, %s, %s polish, %d starts, %d evaluations\n", entry.c_str(),
                magnitude, P.unit.c_str(), seeds, seed0, nuisance ? "initial.ankle and initial.ankle_velocity free" : "no nuisance parameters",
                local.c_str(), starts, max_evals);
    int below = 0, missed = 0;
    for (int s = 0; s < seeds; ++s) {
      const unsigned seed = seed0 + static_cast<unsigned>(s);
      const Trial trial = synthesize_trial(pattern, truth, 0.3, seed, "gaitid_lr_calibration");
      auto model = std::make_shared<StanceModel>(trial, fo);
      auto specs_for = [&](bool held) {
        std::vector<ParameterSpec> v = hidden_effect_baseline(nuisance);
        const double mid = P.log_scale ? std::sqrt(lo * hi) : 0.5 * (lo + hi);
        v.push_back({P.parameter, held ? magnitude * P.to_model : mid, lo, hi, held, P.log_scale});
        return v;
      };
      SearchOptions so;
      so.local = local;
      so.starts = starts;
      so.max_evals = max_evals;
      so.local_max_evals = 80;
      so.seed = seed;
      so.threads = threads;
      const Objective free_obj({model}, ParameterTransform(specs_for(false)));
      const SearchResult rf = run_search(free_obj, so);
      const Objective held_obj({model}, ParameterTransform(specs_for(true)));
      const SearchResult rh = run_search(held_obj, so);
      const double n = static_cast<double>(free_obj.evaluate_values(rf.values_best).residuals.size());
      const int p = static_cast<int>(free_obj.transform().n_free());
      const double rss_f = n * rf.cost_final * rf.cost_final, rss_h = n * rh.cost_final * rh.cost_final;
      const double s2 = rss_f / (n - p);
      const double lr = (rss_h - rss_f) / s2;
      below += lr < 3.841;
      missed += lr < -0.5;
      std::printf("seed %u: %s %.4g (k %.1f, alpha %.3f), RSS free %.4f, held at the truth %.4f, LR %.2f%s\n", seed, P.key.c_str(),
                  rf.values_best.back() / P.to_model, rf.values_best[0], rf.values_best[1], rss_f, rss_h, lr,
                  lr < -0.5 ? "  (the free fit missed its minimum)" : "");
      std::fflush(stdout);
    }
    std::printf("LR below chi2(1, 0.95) = 3.84 in %d of %d seeds; free fit above the held one (LR < -0.5) in %d\n", below, seeds, missed);
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "gaitid_lr_calibration: %s\n", ex.what());
    return 1;
  }
  return 0;
}
