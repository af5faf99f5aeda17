// gaitid_toe_check: the diagnosis' metatarsal check (MetatarsalCheck) over seeds. Synthetic orthosis
// trials (gaitid's gait pattern, AFO k = 50, alpha = 0.85, 0.3 deg noise, the hidden-effect protocol of
// the tests) whose truth drives the stance toes by gaitid's normative metatarsal pattern times `scale`
// (0 to 30 deg of dorsiflexion from heel rise to toe off at scale 1) instead of letting the fit model's
// spring move them, and null trials. The trial carries the truth's toe angle as markers would. Prints per
// trial the verdict, the baseline joint's RMSE from the measured angle, the driven refit's ankle RMSE and
// dBIC against the verdict's, and whether the statement says the toes explain more (contradicts_verdict)
// or move otherwise (unexplained); a summary line per scale. Minutes: a study, not a test.
//   gaitid_toe_check [--scales a,b] [--seeds N] [--seed0 S] [--null N] [--threads N]
// --scales: the pattern's multiples (0.25,0.5,1); --seeds N trials per scale (noise seeds seed0, seed0+1, ...);
// --null N: N null trials too (seeds seed0 + 1000, ...).
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "gaitid/identify/diagnose.hpp"
#include "gaitid/identify/synthetic.hpp"

using namespace gaitid::identify;

namespace {
struct Line {
  std::string cause, taken;
  double joint_rmse = 0, ankle = 0, driven_ankle = 0, driven_dbic = 0, verdict_dbic = 0;
  bool says = false;
};

Line run(double scale, bool null_trial, unsigned seed, int threads) {
  ModelOptions truth = hidden_effect_truth();
  Trial pattern = gait_pattern_for(truth);
  if (!null_trial) {
    auto& f = truth.free_coordinates;
    f.erase(std::remove(f.begin(), f.end(), std::string("mtp_r")), f.end());
    for (double& x : pattern.coordinates.at("mtp_r")) x *= scale;
  }
  const Trial trial = synthesize_trial(pattern, truth, 0.3, seed, null_trial ? "null" : "toes driven");
  auto model = std::make_shared<StanceModel>(trial, hidden_effect_fit_model());
  const SearchOptions so = hidden_effect_search(seed, threads);
  DiagnoseOptions dopt;
  dopt.refit = so;
  dopt.refit.local_max_evals = 8;
  const Diagnosis d = diagnose({model}, {}, hidden_effect_baseline(), so, ObjectiveOptions{}, dopt);
  const MetatarsalCheck& m = d.metatarsal;
  Line l;
  l.cause = d.verdict.cause;
  l.taken = d.verdict.cause == "inconclusive" ? d.verdict.flagged : d.verdict.cause;
  l.joint_rmse = m.baseline_rmse_deg;
  l.ankle = m.baseline_ankle_rmse_deg;
  l.driven_ankle = m.driven_ankle_rmse_deg;
  l.driven_dbic = m.driven_delta_bic;
  for (const auto& c : d.candidates)
    if (c.name == l.taken) l.verdict_dbic = c.delta_bic;
  l.says = m.contradicts_verdict || m.unexplained;
  std::printf("%s scale %.2f seed %u: verdict %s%s%s (dBIC %.1f); joint %.2f deg RMS from its measured angle; ankle %.3f, driven %.3f deg, dBIC %.1f; %s\n",
              null_trial ? "null" : "toes", null_trial ? 0.0 : scale, seed, l.cause.c_str(), l.cause == "inconclusive" ? " " : "",
              l.cause == "inconclusive" ? l.taken.c_str() : "", l.verdict_dbic, l.joint_rmse, l.ankle, l.driven_ankle, l.driven_dbic,
              m.contradicts_verdict ? "stand-in" : (m.unexplained ? "toes move otherwise" : "statement untouched"));
  std::fflush(stdout);
  return l;
}

std::vector<double> numbers(const char* s) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::stod(item));
  return v;
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<double> scales{0.25, 0.5, 1.0};
  int seeds = 5, nulls = 0, threads = 2;
  unsigned seed0 = 3000;
  for (int i = 1; i < argc; ++i) {
    auto next = [&](const char* what) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "gaitid_toe_check: %s needs a value\n", what);
        std::exit(2);
      }
      return argv[++i];
    };
    try {
      if (!std::strcmp(argv[i], "--scales")) scales = numbers(next("--scales"));
      else if (!std::strcmp(argv[i], "--seeds")) seeds = std::stoi(next("--seeds"));
      else if (!std::strcmp(argv[i], "--seed0")) seed0 = static_cast<unsigned>(std::stoul(next("--seed0")));
      else if (!std::strcmp(argv[i], "--null")) nulls = std::stoi(next("--null"));
      else if (!std::strcmp(argv[i], "--threads")) threads = std::stoi(next("--threads"));
      else {
        std::fprintf(stderr, "gaitid_toe_check: unknown option '%s' (expected --scales, --seeds, --seed0, --null, --threads)\n", argv[i]);
        return 2;
      }
    } catch (const std::exception&) {
      std::fprintf(stderr, "gaitid_toe_check: %s: expected a number, found '%s'\n", argv[i - 1], argv[i]);
      return 2;
    }
  }
  for (double s : scales) {
    int says = 0, named = 0;
    for (int k = 0; k < seeds; ++k) {
      const Line l = run(s, false, seed0 + static_cast<unsigned>(k), threads);
      says += l.says;
      named += l.cause != "none";
    }
    std::printf("summary toes scale %.2f: %d of %d statements say the toes (explain more or move otherwise); %d of %d verdicts name or flag an entry\n", s,
                says, seeds, named, seeds);
  }
  if (nulls > 0) {
    int says = 0, named = 0;
    for (int k = 0; k < nulls; ++k) {
      const Line l = run(0.0, true, seed0 + 1000 + static_cast<unsigned>(k), threads);
      says += l.says;
      named += l.cause != "none";
    }
    std::printf("summary null: %d of %d statements say the toes; %d of %d verdicts name or flag an entry\n", says, nulls, named, nulls);
  }
  return 0;
}
