// Google Benchmark programs of gaitid's right-hand side and a stance simulation, beside the peers
// (bench_mujoco.cpp, bench_simbody.cpp) when they are installed. Run pinned to one core, the
// engines interleaved:
//   taskset -c 0 ./bench_gaitid --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true
#include <benchmark/benchmark.h>

#include "gait_scenarios.hpp"

namespace {

using namespace gaitid::bench;

const core::Model& gait_model() {
  static const core::Model m = core::build_gait_model(core::Anthropometry{}, core::ContactParams{}, core::ContactParams{});
  return m;
}

// Alternates between two states whose free coordinates (or only velocities) differ, so that
// neither OdeSystem's stage cache nor the per-coordinate sine cache can reuse the previous call.
void run_rhs(benchmark::State& state, bool fourier, bool all_free, bool velocity_only = false) {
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
  const int nf = sys.n_free();
  Eigen::VectorXd y2 = y;
  for (int a = velocity_only ? nf : 0; a < 2 * nf; ++a) y2(a) += 1e-9;
  bool second = false;
  for (auto _ : state) {
    const int r = sys.rhs(s.t, second ? y2 : y, ydot);
    second = !second;
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(ydot.data());
    benchmark::ClobberMemory();
  }
  state.counters["n_free"] = sys.n_free();
  state.counters["contacts"] = static_cast<double>(sys.contacts().size());
}

/// One ODE right-hand side from a new state, the source's split, 3-harmonic Fourier drivers, six
/// spheres in contact.
void BM_GaitRhs(benchmark::State& state) { run_rhs(state, true, false); }
BENCHMARK(BM_GaitRhs);
/// Same with only the velocities new (positions, drivers and the factored mass matrix reused).
void BM_GaitRhsNewVelocity(benchmark::State& state) { run_rhs(state, true, false, true); }
BENCHMARK(BM_GaitRhsNewVelocity);
/// Same with ConstantFunction drivers: the difference is the cost of 6 Fourier evaluations.
void BM_GaitRhsConstDrivers(benchmark::State& state) { run_rhs(state, false, false); }
BENCHMARK(BM_GaitRhsConstDrivers);
/// Every coordinate free (12 x 12 factorisation), six spheres in contact.
void BM_GaitRhsAllFree(benchmark::State& state) { run_rhs(state, false, true); }
BENCHMARK(BM_GaitRhsAllFree);

/// The work that the peers' benchmarks (BM_MuJoCo*, BM_GaitRhsSimbody) do: forward kinematics from
/// a new q, qd, six point forces (already computed), all-free forward dynamics. No contact law, no
/// drivers.
void BM_GaitForwardDynamicsAllFree(benchmark::State& state) {
  const core::Model& model = gait_model();
  const ForwardDynamicsCase c(model);
  core::Workspace ws(model);
  const std::vector<bool> none(static_cast<std::size_t>(model.nq()), false);
  bool second = false;
  for (auto _ : state) {
    core::forward_kinematics(model, ws, second ? c.q_b : c.q, second ? c.qd_b : c.qd);
    second = !second;
    c.apply(ws);
    const bool ok = core::forward_dynamics(model, ws, c.tau, none, c.tau);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(ws.qdd.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_GaitForwardDynamicsAllFree);

/// Only qd and the forces new: the position stage (kinematics, factored mass matrix) is kept, as
/// MuJoCo's mj_forwardSkip(mjSTAGE_POS) keeps its own.
void BM_GaitForwardDynamicsNewVelocity(benchmark::State& state) {
  const core::Model& model = gait_model();
  const ForwardDynamicsCase c(model);
  core::Workspace ws(model);
  const std::vector<bool> none(static_cast<std::size_t>(model.nq()), false);
  core::forward_kinematics(model, ws, c.q);
  core::factor_free_mass_matrix(model, ws, none);
  bool second = false;
  for (auto _ : state) {
    core::body_velocities(model, ws, second ? c.qd_b : c.qd);
    second = !second;
    c.apply(ws);
    core::solve_free_accelerations(model, ws, c.tau, c.tau);
    benchmark::DoNotOptimize(ws.qdd.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_GaitForwardDynamicsNewVelocity);

/// The dense 12 x 12 mass matrix from a new q (kinematics + composite rigid body).
void BM_GaitMassMatrix(benchmark::State& state) {
  const core::Model& model = gait_model();
  const ForwardDynamicsCase c(model);
  core::Workspace ws(model);
  bool second = false;
  for (auto _ : state) {
    core::forward_kinematics(model, ws, second ? c.q_b : c.q);
    second = !second;
    benchmark::DoNotOptimize(core::mass_matrix(model, ws).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_GaitMassMatrix);

/// The gait model with regularized Coulomb friction on every sphere (the real-data configs' law).
const core::Model& gait_model_regularized() {
  static const core::Model m = [] {
    core::ContactParams p;
    p.friction = core::FrictionLaw::Regularized;
    return core::build_gait_model(core::Anthropometry{}, p, p);
  }();
  return m;
}

void run_stance(benchmark::State& state, bool pelvis_driven, const core::Model& model = gait_model()) {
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
  state.counters["err_test_fails"] = static_cast<double>(res.stats.err_test_fails);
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
/// The free-pelvis stance with regularized friction (the real-data configs' law): 3 contact events
/// instead of 14, so the restarts at events are not where its time goes (issue 16: keeping CVODES'
/// history at its onsets and releases saved 29 of 1756 right-hand sides and no time).
void BM_StanceSimulationRegularizedFriction(benchmark::State& state) { run_stance(state, false, gait_model_regularized()); }
BENCHMARK(BM_StanceSimulationRegularizedFriction)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
