// Simbody 3.7 (Debian package, built without NDEBUG) on the same double-support state as
// BM_GaitRhs*: forward dynamics from a new q, u and the six contact forces (as DiscreteForces body
// forces), every coordinate free, Simbody's O(n) articulated-body solver (realize(Acceleration)).
// Compiled with -UNDEBUG (see PEERS.md).
#include <benchmark/benchmark.h>

#include "gait_scenarios.hpp"
#include "simbody_gait.hpp"

namespace {

using namespace gaitid::bench;
using gaitid::simbody_ref::SimbodyGait;

struct SimbodyCase {
  core::Model model = core::build_gait_model(core::Anthropometry{}, core::ContactParams{}, core::ContactParams{});
  SimbodyGait sb;
  SimTK::Vector Q, U;
  SimTK::Vector_<SimTK::SpatialVec> body_forces;
  Eigen::VectorXd qdd_ours;

  SimbodyCase() {
    const RhsScenario s = double_support(model, false, true);
    core::OdeSystem sys(model, s.inputs);
    const Eigen::VectorXd y = prepare(sys, s);
    Eigen::VectorXd ydot(sys.size());
    sys.rhs(s.t, y, ydot);
    qdd_ours = sys.qdd();
    sb.set_state(sys.q(), sys.qd());
    // Applied moments of the scenario as mobility forces (none of the springs: mtp at 0 rest).
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.nq());
    core::add_spring_forces(model, sys.q(), sys.qd(), tau);
    for (const auto& m : s.inputs.moments) tau(m.coordinate) += m.scale * m.f->value(s.t);
    sb.set_mobility_forces(tau);
    sb.clear_body_forces();
    for (std::size_t c = 0; c < sys.contacts().size(); ++c) {
      const auto& e = sys.contacts()[c];
      sb.add_point_force(model.contacts[c].body, e.point, core::Vec2(e.FT, e.FN));  // body index == coordinate
    }
    body_forces = sb.discrete.getAllBodyForces(sb.state);
    Q = sb.state.getQ();
    U = sb.state.getU();
  }
  double check() {  // relative difference of Simbody's accelerations from ours
    const Eigen::VectorXd a = sb.free_accelerations();
    return (a - qdd_ours).norm() / a.norm();
  }
};

void BM_GaitRhsSimbody(benchmark::State& state) {
  SimbodyCase c;
  const double err = c.check();
  for (auto _ : state) {
    c.sb.state.updQ() = c.Q;
    c.sb.state.updU() = c.U;
    c.sb.discrete.setAllBodyForces(c.sb.state, c.body_forces);
    c.sb.system.realize(c.sb.state, SimTK::Stage::Acceleration);
    benchmark::DoNotOptimize(&c.sb.state.getUDot()[0]);
    benchmark::ClobberMemory();
  }
  state.counters["rel_err_vs_gaitid"] = err;
}
BENCHMARK(BM_GaitRhsSimbody);

/// Simbody with only u and the forces new (position-stage results reused).
void BM_GaitRhsSimbodyNewVelocity(benchmark::State& state) {
  SimbodyCase c;
  for (auto _ : state) {
    c.sb.state.updU() = c.U;
    c.sb.discrete.setAllBodyForces(c.sb.state, c.body_forces);
    c.sb.system.realize(c.sb.state, SimTK::Stage::Acceleration);
    benchmark::DoNotOptimize(&c.sb.state.getUDot()[0]);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_GaitRhsSimbodyNewVelocity);

}  // namespace
