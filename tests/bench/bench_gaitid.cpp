// Google Benchmark programs of gaitid's right-hand side and a stance simulation.
// Run pinned to one core:  taskset -c 0 ./bench_gaitid --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include "gait_scenarios.hpp"

namespace {

using namespace gaitid::bench;

const core::Model& gait_model() {
  static const core::Model m = core::build_gait_model(core::Anthropometry{}, core::ContactParams{}, core::ContactParams{});
  return m;
}

void run_rhs(benchmark::State& state, bool fourier, bool all_free) {
  const core::Model& model = gait_model();
  const RhsScenario s = double_support(model, fourier, all_free);
  core::OdeSystem sys(model, s.inputs);
  Eigen::VectorXd y, ydot(sys.size());
  try {
    y = prepare(sys, s);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  for (auto _ : state) {
    const int r = sys.rhs(s.t, y, ydot);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(ydot.data());
    benchmark::ClobberMemory();
  }
  state.counters["n_free"] = sys.n_free();
  state.counters["contacts"] = static_cast<double>(sys.contacts().size());
}

/// One ODE right-hand side, the source's split, 3-harmonic Fourier drivers, six spheres in contact.
void BM_GaitRhs(benchmark::State& state) { run_rhs(state, true, false); }
BENCHMARK(BM_GaitRhs);
/// Same with ConstantFunction drivers: the difference is the cost of 6 Fourier evaluations.
void BM_GaitRhsConstDrivers(benchmark::State& state) { run_rhs(state, false, false); }
BENCHMARK(BM_GaitRhsConstDrivers);
/// Every coordinate free (12 x 12 Cholesky), six spheres in contact.
void BM_GaitRhsAllFree(benchmark::State& state) { run_rhs(state, false, true); }
BENCHMARK(BM_GaitRhsAllFree);

/// The same work that BM_GaitRhsSimbody asks of Simbody: forward kinematics from a new q, qd,
/// six point forces (already computed), all-free forward dynamics. No contact law, no drivers.
void BM_GaitForwardDynamicsAllFree(benchmark::State& state) {
  const core::Model& model = gait_model();
  const RhsScenario s = double_support(model, false, true);
  core::OdeSystem sys(model, s.inputs);
  prepare(sys, s);
  const Eigen::VectorXd q = sys.q(), qd = sys.qd();
  const std::vector<core::ContactEval> ce = sys.contacts();
  core::Workspace ws(model);
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.nq());
  const std::vector<bool> none(static_cast<std::size_t>(model.nq()), false);
  for (auto _ : state) {
    core::forward_kinematics(model, ws, q, qd);
    core::clear_external_forces(ws);
    for (std::size_t c = 0; c < ce.size(); ++c)
      core::add_point_force(ws, model.contacts[c].body, ce[c].point, core::Vec2(ce[c].FT, ce[c].FN));
    const bool ok = core::forward_dynamics(model, ws, tau, none, tau);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(ws.qdd.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_GaitForwardDynamicsAllFree);

void run_stance(benchmark::State& state, bool pelvis_driven) {
  const core::Model& model = gait_model();
  const StanceScenario s = stance(model, pelvis_driven);
  core::SimulationResult res;
  for (auto _ : state) {
    res = core::simulate(model, s.inputs, s.t_out, core::IntegratorOptions{});
    if (!res.ok()) {
      state.SkipWithError((std::string("simulation failed: ") + core::to_string(res.status) + " at t=" +
                           std::to_string(res.t_stop) + ": " + res.message).c_str());
      return;
    }
    benchmark::DoNotOptimize(res.q.data());
  }
  state.counters["steps"] = static_cast<double>(res.stats.steps);
  state.counters["rhs_evals"] = static_cast<double>(res.stats.rhs_evals);
  state.counters["jac_evals"] = static_cast<double>(res.stats.jac_evals);
  state.counters["events"] = static_cast<double>(res.events.size());
  state.counters["reinits"] = static_cast<double>(res.stats.reinits);
  // Plausibility of the motion: pelvis height range and final pelvis tilt.
  state.counters["ty_min"] = res.q.col(g::kPelvisTy).minCoeff();
  state.counters["ty_max"] = res.q.col(g::kPelvisTy).maxCoeff();
  state.counters["tx_end"] = res.q(res.q.rows() - 1, g::kPelvisTx);
  state.counters["rot_end"] = res.q(res.q.rows() - 1, g::kPelvisRot);
}

/// 0.7 s right stance, free pelvis and ankles, outputs every 0.01 s.
void BM_StanceSimulation(benchmark::State& state) { run_stance(state, false); }
BENCHMARK(BM_StanceSimulation)->Unit(benchmark::kMillisecond);
/// Same with the pelvis driven along the designed motion.
void BM_StanceSimulationPelvisDriven(benchmark::State& state) { run_stance(state, true); }
BENCHMARK(BM_StanceSimulationPelvisDriven)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
