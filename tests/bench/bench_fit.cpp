// Google Benchmark of whole fits (not part of ctest): the orthosis (k, alpha) fit and barefoot fits
// with 8 free parameters, each with 1 and 2 search threads. Trials are synthesized in-process with
// the recipes of configs/orthosis.yaml, configs/barefoot.yaml and configs/barefoot_free_pelvis.yaml.
// And whole diagnoses (BM_Diagnose*) of the hidden-effect protocol's trials, as test_diagnose runs them:
// a null trial (seed 101, Seeds/NullTrial.VerdictIsNone/101), hidden AFO damping (c 3, seed 21), and
// three strides with the leave-one-stride-out check (AFO damping 6 in each, seed 5000; that candidate
// alone, as DiagnoseStrides.AnEffectInOneOfThreeStrides... refits it).
//   build/tests/bench/bench_fit --benchmark_repetitions=3
//   build/tests/bench/bench_fit --benchmark_filter=Diagnose
// Reported time is wall time per fit (UseRealTime); counters: evaluations per fit, evaluations per
// second of wall time (measured around run_search), final RMSE and the fitted values of interest.
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>

#include "gaitid/identify/diagnose.hpp"
#include "gaitid/identify/search.hpp"
#include "gaitid/identify/synthetic.hpp"

namespace {

using namespace gaitid;
using namespace gaitid::identify;

ModelOptions contact_truth(std::vector<std::string> free) {
  ModelOptions o = synthetic_reference_model();  // heel mu_st 0.5 / mu_sl 0.4: the ContactParams defaults
  o.free_coordinates = std::move(free);
  return o;
}

struct Problem {
  std::shared_ptr<const StanceModel> model;
  std::vector<ParameterSpec> specs;
  SearchOptions search;
};

Trial make_trial(const ModelOptions& truth, bool consistent, double load_fraction, unsigned seed) {
  GaitPatternSpec sp;
  sp.consistent = consistent;
  sp.load_fraction = load_fraction;
  sp.heel = truth.heel;
  sp.forefoot = truth.forefoot;
  return synthesize_trial(make_gait_pattern(sp), truth, 0.3, seed, "bench_fit");
}

// configs/orthosis.yaml's recipe: driven pelvis, AFO k 50, alpha 0.85; fit afo.k and alpha (the
// issue's (k, alpha) speed target).
const Problem& orthosis() {
  static const Problem p = [] {
    ModelOptions truth = contact_truth({"ankle_*", "mtp_r"});
    truth.afo = true;
    truth.afo_k = 50;
    truth.alpha = 0.85;
    ModelOptions start = truth;
    start.afo_k = 20;
    start.alpha = 1.0;
    Problem q{std::make_shared<StanceModel>(make_trial(truth, false, 0.6, 12), start),
              {{"afo.k", 20, 1, 300, false, true}, {"alpha", 1.0, 0.4, 1.2, false, false}},
              {}};
    q.search.starts = 8;
    q.search.max_evals = 240;
    q.search.local_max_evals = 60;
    q.search.local = "lm";  // as configs/orthosis.yaml
    return q;
  }();
  return p;
}

// configs/orthosis.yaml as it is now: (k, alpha) plus the heel-strike state's nuisance offsets
// (initial.ankle, initial.ankle_velocity); the search only (the report's profiles are not timed).
const Problem& orthosis_nuisance() {
  static const Problem p = [] {
    Problem q = orthosis();
    q.specs.push_back({"initial.ankle", 0.0, -0.05, 0.05, false, false});
    q.specs.push_back({"initial.ankle_velocity", 0.0, -1.0, 1.0, false, false});
    return q;
  }();
  return p;
}

// configs/barefoot.yaml plus heel and forefoot mu_st and alpha: 8 free parameters, driven pelvis.
const Problem& barefoot8() {
  static const Problem p = [] {
    const ModelOptions truth = contact_truth({"ankle_*", "mtp_r"});
    Problem q{std::make_shared<StanceModel>(make_trial(truth, false, 0.6, 11), truth),
              {{"contact.heel.cN", 3e5, 1e5, 1e8, false, true},
               {"contact.forefoot.cN", 1e7, 3e5, 1e9, false, true},
               {"contact.heel.e", 0.4, 0.1, 0.9, false, false},
               {"contact.forefoot.e", 0.4, 0.1, 0.9, false, false},
               {"metatarsal.k", 50, 10, 2000, false, true},
               {"contact.heel.mu_st", 0.6, 0.2, 1.2, false, false},
               {"contact.forefoot.mu_st", 0.6, 0.2, 1.2, false, false},
               {"alpha", 1.1, 0.7, 1.3, false, false}},
              {}};
    q.search.starts = 8;
    q.search.max_evals = 500;
    q.search.local_max_evals = 120;
    return q;
  }();
  return p;
}

// configs/barefoot_free_pelvis.yaml (the source's split on the consistent pattern) plus heel and
// forefoot mu_st: 8 free parameters.
const Problem& barefoot8_free_pelvis() {
  static const Problem p = [] {
    ModelOptions truth = contact_truth({"pelvis_tx", "pelvis_ty", "pelvis_rot", "ankle_*", "mtp_r"});
    Problem q{std::make_shared<StanceModel>(make_trial(truth, true, 1.0, 13), truth),
              {{"contact.heel.cN", 4e5, 1e5, 1e8, false, true},
               {"contact.forefoot.cN", 1e7, 3e5, 1e9, false, true},
               {"contact.heel.e", 0.6, 0.1, 0.9, false, false},
               {"contact.forefoot.e", 0.5, 0.1, 0.9, false, false},
               {"metatarsal.k", 100, 20, 2000, false, true},
               {"alpha", 1.1, 0.7, 1.3, false, false},
               {"contact.heel.mu_st", 0.6, 0.2, 1.2, false, false},
               {"contact.forefoot.mu_st", 0.6, 0.2, 1.2, false, false}},
              {}};
    q.search.starts = 8;
    q.search.max_evals = 600;
    q.search.local_max_evals = 150;
    return q;
  }();
  return p;
}

void run_fit(benchmark::State& state, const Problem& p) {
  SearchOptions so = p.search;
  so.seed = 1;
  so.threads = static_cast<int>(state.range(0));
  long evals = 0;
  double wall = 0.0;
  SearchResult r;
  for (auto _ : state) {
    Objective obj({p.model}, ParameterTransform(p.specs));  // fresh evaluation counters per fit
    const auto t0 = std::chrono::steady_clock::now();
    r = run_search(obj, so);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    evals += r.evaluations;
  }
  const double fits = static_cast<double>(state.iterations());
  state.counters["evals_per_fit"] = static_cast<double>(evals) / fits;
  state.counters["evals_per_s"] = static_cast<double>(evals) / wall;
  state.counters["free_params"] = static_cast<double>(p.specs.size());
  state.counters["rmse_deg"] = r.cost_final;
  state.counters["failures"] = static_cast<double>(r.failures);
}

void BM_FitOrthosis(benchmark::State& state) { run_fit(state, orthosis()); }
BENCHMARK(BM_FitOrthosis)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
void BM_FitOrthosisNuisance(benchmark::State& state) { run_fit(state, orthosis_nuisance()); }
BENCHMARK(BM_FitOrthosisNuisance)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
void BM_FitBarefoot8(benchmark::State& state) { run_fit(state, barefoot8()); }
BENCHMARK(BM_FitBarefoot8)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
void BM_FitBarefoot8FreePelvis(benchmark::State& state) { run_fit(state, barefoot8_free_pelvis()); }
BENCHMARK(BM_FitBarefoot8FreePelvis)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// One residual Jacobian at the problem's start, one thread: Levenberg-Marquardt's forward differences
// (p evaluations; the residuals at the point are known) against one simulation with p forward
// sensitivities (Objective::evaluate_unit_jacobian).
void run_jacobian(benchmark::State& state, const Problem& p, bool sensitivities) {
  Objective obj({p.model}, ParameterTransform(p.specs));
  const std::vector<double> u = obj.transform().initial_unit();
  const int d = obj.transform().n_free();
  for (auto _ : state) {
    if (sensitivities) {
      Eigen::MatrixXd J;
      benchmark::DoNotOptimize(obj.evaluate_unit_jacobian(u, J));
    } else {
      for (int k = 0; k < d; ++k) {
        std::vector<double> uk = u;
        uk[static_cast<std::size_t>(k)] += 1e-3;
        benchmark::DoNotOptimize(obj.evaluate_unit(uk));
      }
    }
  }
  state.counters["free_params"] = d;
}
void BM_JacobianDifferencesOrthosis(benchmark::State& state) { run_jacobian(state, orthosis_nuisance(), false); }
BENCHMARK(BM_JacobianDifferencesOrthosis)->Unit(benchmark::kMillisecond);
void BM_JacobianSensitivitiesOrthosis(benchmark::State& state) { run_jacobian(state, orthosis_nuisance(), true); }
BENCHMARK(BM_JacobianSensitivitiesOrthosis)->Unit(benchmark::kMillisecond);
void BM_JacobianDifferencesBarefoot8(benchmark::State& state) { run_jacobian(state, barefoot8(), false); }
BENCHMARK(BM_JacobianDifferencesBarefoot8)->Unit(benchmark::kMillisecond);
void BM_JacobianSensitivitiesBarefoot8(benchmark::State& state) { run_jacobian(state, barefoot8(), true); }
BENCHMARK(BM_JacobianSensitivitiesBarefoot8)->Unit(benchmark::kMillisecond);
void BM_JacobianDifferencesBarefoot8FreePelvis(benchmark::State& state) { run_jacobian(state, barefoot8_free_pelvis(), false); }
BENCHMARK(BM_JacobianDifferencesBarefoot8FreePelvis)->Unit(benchmark::kMillisecond);
void BM_JacobianSensitivitiesBarefoot8FreePelvis(benchmark::State& state) { run_jacobian(state, barefoot8_free_pelvis(), true); }
BENCHMARK(BM_JacobianSensitivitiesBarefoot8FreePelvis)->Unit(benchmark::kMillisecond);

}  // namespace

// A diagnosis of `strides` strides of the hidden-effect protocol (`entry` at `magnitude`; "" a null
// trial), seeded as test_diagnose's cases, with the tests' options (8 Levenberg-Marquardt iterations a
// profile point; every catalogue entry on one stride; on 3 strides `entry` alone and its stride check). Counters: evaluations per diagnosis
// and per second, the verdict (1 where it names or flags `entry`, or is none on a null trial).
void run_diagnosis(benchmark::State& state, const std::string& entry, double magnitude, unsigned seed, int strides) {
  std::vector<std::shared_ptr<const StanceModel>> fit;
  for (int j = 0; j < strides; ++j) {
    const ModelOptions truth = entry.empty() ? hidden_effect_truth() : hidden_effect_truth(find_extension(entry), magnitude);
    const Trial trial = synthesize_trial(gait_pattern_for(truth), truth, 0.3, stride_seed(seed, static_cast<std::size_t>(j)), "bench_fit");
    fit.push_back(std::make_shared<StanceModel>(trial, hidden_effect_fit_model()));
  }
  const int threads = static_cast<int>(state.range(0));
  const SearchOptions so = hidden_effect_search(seed, threads);
  DiagnoseOptions dopt;
  dopt.refit = so;
  dopt.refit.local_max_evals = 8;
  if (strides >= 3) {  // as DiagnoseStrides: the one candidate and its check (every candidate on 3 strides: minutes)
    dopt.candidates = {entry};
    dopt.stride_check = "on";
  }
  const std::vector<ParameterSpec> specs = strides > 1 ? hidden_effect_baseline_per_stride(strides) : hidden_effect_baseline();
  long evals = 0;
  double wall = 0.0;
  bool right = true;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const Diagnosis d = diagnose(fit, {}, specs, so, ObjectiveOptions{}, dopt);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    evals += d.evaluations;
    right = right && (entry.empty() ? d.verdict.cause == "none" : d.verdict.names_or_flags(entry));
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["evals_per_diagnosis"] = static_cast<double>(evals) / n;
  state.counters["evals_per_s"] = static_cast<double>(evals) / wall;
  state.counters["verdict_right"] = right ? 1.0 : 0.0;
}

void BM_DiagnoseNull(benchmark::State& state) { run_diagnosis(state, "", 0.0, 101, 1); }
BENCHMARK(BM_DiagnoseNull)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
void BM_DiagnoseHiddenAfoDamping(benchmark::State& state) { run_diagnosis(state, "afo_damping", 3.0, 21, 1); }
BENCHMARK(BM_DiagnoseHiddenAfoDamping)->Arg(2)->ArgName("threads")->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
void BM_DiagnoseThreeStridesChecked(benchmark::State& state) { run_diagnosis(state, "afo_damping", 6.0, 5000, 3); }
BENCHMARK(BM_DiagnoseThreeStridesChecked)->Arg(2)->ArgName("threads")->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

BENCHMARK_MAIN();
