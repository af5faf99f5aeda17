// MuJoCo (Debian's libmujoco-dev) on the same all-free double-support state as
// BM_GaitForwardDynamicsAllFree: forward dynamics from a new q, qd and the six contact forces
// (mj_forward), with only qd and the forces new (mj_forwardSkip(mjSTAGE_POS)), and the mass matrix
// from a new q (mj_kinematics, mj_comPos, mj_crb). The MJCF is written from gaitid's Model in the
// model's own plane (x forward, y up, hinges about z, gravity along -y): one pelvis body with the
// two slides and the rotation, then HAT, thighs, shanks, feet, toes. Accelerations and mass matrix
// are checked against gaitid (counters rel_err_*).
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <unistd.h>

#include "gait_scenarios.hpp"

namespace {

using namespace gaitid::bench;

std::string mjcf(const core::Model& m) {
  std::ostringstream x;
  x.precision(17);
  x << "<mujoco model=\"gaitid_planar\">\n<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "<option gravity=\"" << m.gravity.x() << " " << m.gravity.y() << " 0\" timestep=\"0.001\">\n"
    << "<flag contact=\"disable\"/>\n</option>\n<worldbody>\n";
  // Bodies 0, 1 (massless sliders) and 2 (pelvis rotation) become one MuJoCo body with three joints.
  const auto inertial = [&](const core::Body& b) {
    // Only I_zz acts in the plane; I_xx = I_yy = I_zz keeps MuJoCo's inertia inequalities. MuJoCo
    // refuses a moving body without mass: the massless pelvis gets 1e-12 kg and kg m^2.
    const double Izz = b.inertia > 0 ? b.inertia : 1e-12;
    x << "<inertial pos=\"" << b.com.x() << " " << b.com.y() << " 0\" mass=\"" << (b.mass > 0 ? b.mass : 1e-12)
      << "\" diaginertia=\"" << Izz << " " << Izz << " " << Izz << "\"/>\n";
  };
  x << "<body name=\"pelvis\" pos=\"0 0 0\">\n";
  inertial(m.bodies[2]);
  x << "<joint name=\"pelvis_tx\" type=\"slide\" axis=\"1 0 0\"/>\n<joint name=\"pelvis_ty\" type=\"slide\" axis=\"0 1 0\"/>\n"
    << "<joint name=\"pelvis_rot\" type=\"hinge\" axis=\"0 0 1\"/>\n";
  // Remaining bodies: children of body p written inside p (the gait model is ordered depth first).
  std::vector<int> open{2};
  for (int i = 3; i < m.nq(); ++i) {
    const core::Body& b = m.bodies[static_cast<std::size_t>(i)];
    while (open.back() != b.parent) {
      x << "</body>\n";
      open.pop_back();
    }
    x << "<body name=\"" << b.name << "\" pos=\"" << b.p_PJ.x() << " " << b.p_PJ.y() << " 0\">\n";
    inertial(b);
    x << "<joint name=\"" << b.coordinate << "\" type=\"hinge\" axis=\"0 0 1\"/>\n";
    open.push_back(i);
  }
  for (std::size_t k = 0; k < open.size(); ++k) x << "</body>\n";
  x << "</worldbody>\n</mujoco>\n";
  return x.str();
}

// The gait model with a nonzero toe inertia (radius of gyration 0.3 of the toe length; gaitid's
// default 0 has no MuJoCo equivalent) so that the two engines simulate exactly the same bodies.
core::Anthropometry peer_anthropometry() {
  core::Anthropometry a;
  a.toes.gyration = 0.3;
  return a;
}

struct MuJoCoCase {
  core::Model model = core::build_gait_model(peer_anthropometry(), core::ContactParams{}, core::ContactParams{});
  ForwardDynamicsCase c{model};
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::string error;
  Eigen::VectorXd qdd_ours;
  Eigen::MatrixXd M_ours;

  MuJoCoCase() {
    char path[] = "/tmp/gaitid_mjcf_XXXXXX";
    const int fd = mkstemp(path);
    if (fd < 0) { error = "mkstemp failed"; return; }
    const std::string xml = mjcf(model);
    if (write(fd, xml.data(), xml.size()) != static_cast<ssize_t>(xml.size())) error = "write failed";
    close(fd);
    char err[1000] = "";
    m = mj_loadXML(path, nullptr, err, sizeof(err));
    std::remove(path);
    if (!m) { error = std::string("mj_loadXML: ") + err; return; }
    if (m->nv != model.nq()) { error = "MuJoCo model has " + std::to_string(m->nv) + " dofs"; return; }
    d = mj_makeData(m);
    // gaitid's reference at state a.
    core::Workspace ws(model);
    core::forward_kinematics(model, ws, c.q, c.qd);
    c.apply(ws);
    const std::vector<bool> none(static_cast<std::size_t>(model.nq()), false);
    core::forward_dynamics(model, ws, c.tau, none, c.tau);
    qdd_ours = ws.qdd;
    M_ours = core::mass_matrix(model, ws);
  }
  ~MuJoCoCase() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
  void set_q(const Eigen::VectorXd& q) { for (int i = 0; i < m->nq; ++i) d->qpos[i] = q(i); }
  void set_qd(const Eigen::VectorXd& qd) { for (int i = 0; i < m->nv; ++i) d->qvel[i] = qd(i); }
  // The six point forces as xfrc_applied (force, torque about the body's centre of mass); needs
  // the position stage of the current q (xipos).
  void set_forces() {
    mju_zero(d->xfrc_applied, 6 * m->nbody);
    for (const auto& f : c.forces) {
      const int b = f.body <= 2 ? 1 : f.body - 1;  // gaitid body -> MuJoCo body id (world = 0, pelvis = 1)
      const double* com = d->xipos + 3 * b;
      double* xf = d->xfrc_applied + 6 * b;
      xf[0] += f.F_W.x();
      xf[1] += f.F_W.y();
      xf[5] += (f.p_W.x() - com[0]) * f.F_W.y() - (f.p_W.y() - com[1]) * f.F_W.x();
    }
  }
  double qacc_error() {
    set_q(c.q);
    set_qd(c.qd);
    mj_forward(m, d);
    set_forces();
    mj_forward(m, d);
    Eigen::VectorXd a(m->nv);
    for (int i = 0; i < m->nv; ++i) a(i) = d->qacc[i];
    return (a - qdd_ours).norm() / a.norm();
  }
  double mass_matrix_error() {
    set_q(c.q);
    mj_forward(m, d);
    Eigen::MatrixXd M(m->nv, m->nv);
    std::vector<mjtNum> full(static_cast<std::size_t>(m->nv * m->nv));
    mj_fullM(m, full.data(), d->qM);
    for (int i = 0; i < m->nv; ++i)
      for (int j = 0; j < m->nv; ++j) M(i, j) = full[static_cast<std::size_t>(i * m->nv + j)];
    return (M - M_ours).norm() / M.norm();
  }
};

/// mj_forward from a new q, qd and the six forces (MuJoCo's whole pipeline; no contacts, no
/// constraints in this model).
void BM_MuJoCoForwardDynamics(benchmark::State& state) {
  MuJoCoCase k;
  if (!k.m) { state.SkipWithError(k.error.c_str()); return; }
  const double err = k.qacc_error();
  bool second = false;
  for (auto _ : state) {
    k.set_q(second ? k.c.q_b : k.c.q);
    k.set_qd(second ? k.c.qd_b : k.c.qd);
    second = !second;
    mj_forward(k.m, k.d);  // the forces below act from the next call on: same cost every call
    k.set_forces();
    benchmark::DoNotOptimize(k.d->qacc);
    benchmark::ClobberMemory();
  }
  state.counters["rel_err_qacc_vs_gaitid"] = err;
}
BENCHMARK(BM_MuJoCoForwardDynamics);

/// mj_forwardSkip(mjSTAGE_POS): only qd and the forces new.
void BM_MuJoCoNewVelocity(benchmark::State& state) {
  MuJoCoCase k;
  if (!k.m) { state.SkipWithError(k.error.c_str()); return; }
  k.set_q(k.c.q);
  k.set_qd(k.c.qd);
  mj_forward(k.m, k.d);
  k.set_forces();
  bool second = false;
  for (auto _ : state) {
    k.set_qd(second ? k.c.qd_b : k.c.qd);
    second = !second;
    mj_forwardSkip(k.m, k.d, mjSTAGE_POS, 0);
    benchmark::DoNotOptimize(k.d->qacc);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_MuJoCoNewVelocity);

/// The mass matrix from a new q: mj_kinematics, mj_comPos, mj_crb.
void BM_MuJoCoMassMatrix(benchmark::State& state) {
  MuJoCoCase k;
  if (!k.m) { state.SkipWithError(k.error.c_str()); return; }
  const double err = k.mass_matrix_error();
  bool second = false;
  for (auto _ : state) {
    k.set_q(second ? k.c.q_b : k.c.q);
    second = !second;
    mj_kinematics(k.m, k.d);
    mj_comPos(k.m, k.d);
    mj_crb(k.m, k.d);
    benchmark::DoNotOptimize(k.d->qM);
    benchmark::ClobberMemory();
  }
  state.counters["rel_err_M_vs_gaitid"] = err;
}
BENCHMARK(BM_MuJoCoMassMatrix);

}  // namespace
