#include "gaitid/core/simulate.hpp"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "gaitid/core/dynamics.hpp"
#include "gaitid/core/kinematics.hpp"
#include "gaitid/core/structured_newton.hpp"
#include "fast_nvector.hpp"

namespace gaitid::core {

const char* to_string(SimStatus s) {
  switch (s) {
    case SimStatus::Success: return "success";
    case SimStatus::StepFailure: return "step failure";
    case SimStatus::NonFinite: return "non-finite state";
    case SimStatus::SingularMassMatrix: return "singular mass matrix";
    case SimStatus::TooManySteps: return "too many steps";
    case SimStatus::TooManyEvents: return "too many contact events";
    case SimStatus::BadInput: return "bad input";
  }
  return "?";
}

namespace {
int count_free(const SimulationInputs& in) {
  int nf = 0;
  for (const auto& d : in.driven) nf += d ? 0 : 1;
  return nf;
}
}  // namespace

struct OdeSystem::Impl {
  const Model& model;
  SimulationInputs inputs;
  Workspace ws;
  int nq, nf, nc, n;
  std::vector<bool> driven;
  std::vector<int> free_idx;
  Eigen::VectorXd q, qd, qdd_drv, tau;
  std::vector<ContactState> cstate;
  std::vector<ContactEval> ceval;
  std::vector<double> damping;  ///< D of each contact's normal law
  bool singular = false;
  long nrhs = 0;
  long njac_rhs = 0;  ///< right-hand sides spent on finite-difference Jacobians
  // Stage cache (MuJoCo's position / velocity split): the position stage (driven functions,
  // kinematics, the factored free mass matrix) is reused while t and q_f are unchanged, the
  // velocity stage while qd_f is unchanged too. Forces and accelerations are always recomputed.
  bool time_valid = false, pos_valid = false, vel_valid = false, factor_valid = false;
  // What the right-hand side computes: the bodies its free rows read (a free coordinate's subtree and
  // the ancestors of those) and the contacts' bodies and their ancestors, and the driven functions of
  // those bodies' coordinates. With the pelvis and the other leg driven that leaves out the trunk and
  // the other leg, whose motion no free acceleration and no contact reads. `full` (the output rows and
  // the public OdeSystem calls) computes every body and coordinate; each stage remembers whether its
  // cache is full.
  std::vector<char> kin_body;
  bool full = false, time_full = false, pos_full = false, vel_full = false;
  /// Every body and coordinate while it lives (the output rows, the public OdeSystem calls).
  struct AllBodies {
    explicit AllBodies(Impl& s) : s_(s) { s_.full = true; }
    ~AllBodies() { s_.full = false; }
    AllBodies(const AllBodies&) = delete;
    AllBodies& operator=(const AllBodies&) = delete;
   private:
    Impl& s_;
  };
  double t_time = 0.0, t_pos = 0.0;
  std::vector<double> moment_value;  ///< scale * f(t) of each applied moment at t_time
  double belt = 0.0;                 ///< belt speed at t_time
  Eigen::VectorXd y_pos, y_vel;  ///< q_f and qd_f of the cached stages (nf)
  Eigen::VectorXd f_tmp;         ///< scratch right-hand side (n)
  Eigen::VectorXd g_tmp;         ///< scratch generalized force (nq)
  StructuredNewtonMatrix newton; ///< the corrector's I - gamma J, with the Jacobian rows
  double newton_gamma = 0.0;     ///< gamma of the last linear-system setup
  void* sensitivity = nullptr;   ///< simulate_sensitivities' perturbed systems (SimulationRun)

  Impl(const Model& m, const SimulationInputs& in)
      : model(m), inputs(in), ws(m), nq(m.nq()), nc(static_cast<int>(m.contacts.size())),
        newton(count_free(in), static_cast<int>(m.contacts.size())) {
    if (static_cast<int>(inputs.driven.size()) != nq)
      throw std::invalid_argument("SimulationInputs.driven: expected " + std::to_string(nq) + " entries, got " +
                                  std::to_string(inputs.driven.size()));
    if (inputs.q0.size() != nq || inputs.qd0.size() != nq)
      throw std::invalid_argument("SimulationInputs.q0/qd0: expected " + std::to_string(nq) + " entries, got " +
                                  std::to_string(inputs.q0.size()) + "/" + std::to_string(inputs.qd0.size()));
    for (const auto& mo : inputs.moments)
      if (mo.coordinate < 0 || mo.coordinate >= nq || !mo.f)
        throw std::invalid_argument("SimulationInputs.moments: coordinate out of range or no function");
    driven.resize(static_cast<std::size_t>(nq));
    for (int i = 0; i < nq; ++i) {
      driven[static_cast<std::size_t>(i)] = static_cast<bool>(inputs.driven[static_cast<std::size_t>(i)]);
      if (!driven[static_cast<std::size_t>(i)]) free_idx.push_back(i);
    }
    nf = static_cast<int>(free_idx.size());
    n = 2 * nf + nc;
    q = inputs.q0;
    qd = inputs.qd0;
    qdd_drv = Eigen::VectorXd::Zero(nq);
    tau = Eigen::VectorXd::Zero(nq);
    y_pos = Eigen::VectorXd::Zero(nf);
    y_vel = Eigen::VectorXd::Zero(nf);
    f_tmp = Eigen::VectorXd::Zero(n);
    g_tmp = Eigen::VectorXd::Zero(nq);
    moment_value.assign(inputs.moments.size(), 0.0);
    cstate.assign(static_cast<std::size_t>(nc), ContactState{});
    ceval.assign(static_cast<std::size_t>(nc), ContactEval{});
    for (const auto& c : m.contacts) damping.push_back(contact_damping_factor(c.params.law, c.params.e, c.params.n));
    // The bodies the right-hand side reads (bodies are ordered parent before child): those a free
    // coordinate moves (force_moves_free_coordinate: a free body and everything below it), a contact's
    // body, and every ancestor of those.
    std::vector<bool> is_free(driven.size());
    for (std::size_t i = 0; i < driven.size(); ++i) is_free[i] = !driven[i];
    kin_body.assign(static_cast<std::size_t>(nq), 0);
    for (int i = 0; i < nq; ++i) kin_body[static_cast<std::size_t>(i)] = force_moves_free_coordinate(m, i, is_free) ? 1 : 0;
    for (const auto& c : m.contacts) kin_body[static_cast<std::size_t>(c.body)] = 1;
    for (int i = nq - 1; i >= 0; --i) {
      const int p = m.bodies[static_cast<std::size_t>(i)].parent;
      if (p >= 0 && kin_body[static_cast<std::size_t>(i)]) kin_body[static_cast<std::size_t>(p)] = 1;
    }
  }

  // Time stage: driven q, qd, qdd, the applied moments and the belt speed at t. The corrector's
  // iterations, the Jacobian's columns and the root function after a step share one t.
  void stage_time(double t) {
    if (time_valid && t == t_time && (time_full || !full)) return;
    for (int i = 0; i < nq; ++i) {
      if (!driven[static_cast<std::size_t>(i)] || !(full || kin_body[static_cast<std::size_t>(i)])) continue;
      const TimeSample s = inputs.driven[static_cast<std::size_t>(i)]->eval(t);
      q(i) = s.x;
      qd(i) = s.xd;
      qdd_drv(i) = s.xdd;
    }
    for (std::size_t k = 0; k < inputs.moments.size(); ++k)
      moment_value[k] = inputs.moments[k].scale * inputs.moments[k].f->value(t);
    belt = inputs.belt_speed ? inputs.belt_speed->value(t) : 0.0;
    t_time = t;
    time_valid = true;
    time_full = full;
  }

  // Position stage at (t, q_f): the time stage, forward kinematics.
  bool stage_positions(double t, const double* y) {
    if (pos_valid && t == t_pos && (pos_full || !full) && std::equal(y, y + nf, y_pos.data())) return true;
    pos_valid = vel_valid = factor_valid = false;
    for (int a = 0; a < nf; ++a) {
      if (!std::isfinite(y[a])) return false;
      q(free_idx[static_cast<std::size_t>(a)]) = y[a];
    }
    stage_time(t);
    if (full) forward_kinematics(model, ws, q);
    else forward_kinematics(model, ws, q, kin_body);
    std::copy(y, y + nf, y_pos.data());
    t_pos = t;
    pos_valid = true;
    pos_full = full;
    return true;
  }

  // Velocity stage at (t, q_f, qd_f): body twists.
  bool stage_velocities(double t, const double* y) {
    if (!stage_positions(t, y)) return false;
    if (vel_valid && (vel_full || !full) && std::equal(y + nf, y + 2 * nf, y_vel.data())) return true;
    vel_valid = false;
    for (int a = 0; a < nf; ++a) {
      if (!std::isfinite(y[nf + a])) return false;
      qd(free_idx[static_cast<std::size_t>(a)]) = y[nf + a];
    }
    if (full) body_velocities(model, ws, qd);
    else body_velocities(model, ws, qd, kin_body);
    std::copy(y + nf, y + 2 * nf, y_vel.data());
    vel_valid = true;
    vel_full = full;
    return true;
  }

  // Fill q, qd from the state and the driven functions; kinematics; contact forces. No dynamics.
  bool kinematics_and_contacts(double t, const double* y) {
    if (!stage_velocities(t, y)) return false;
    clear_external_forces(ws);
    const double vb = belt;
    for (int c = 0; c < nc; ++c) {
      const auto sc = static_cast<std::size_t>(c);
      const ContactSphere& sp = model.contacts[sc];
      evaluate_contact(sp, damping[sc], ws, model.floor_height, vb, cstate[sc], y[2 * nf + c], ceval[sc]);
      if (ceval[sc].FN != 0.0 || ceval[sc].FT != 0.0)
        add_point_force(ws, sp.body, ceval[sc].point, Vec2(ceval[sc].FT, ceval[sc].FN));
    }
    return true;
  }

  int rhs(double t, const double* y, double* ydot) {
    ++nrhs;
    if (!kinematics_and_contacts(t, y)) return 1;
    tau.setZero();
    add_spring_forces(model, q, qd, tau);
    for (std::size_t k = 0; k < inputs.moments.size(); ++k) tau(inputs.moments[k].coordinate) += moment_value[k];
    if (!factor_valid) {
      if (!factor_free_mass_matrix(model, ws, driven)) {
        singular = true;
        return 1;
      }
      factor_valid = true;
    }
    solve_free_accelerations(model, ws, tau, qdd_drv);
    for (int a = 0; a < nf; ++a) {
      ydot[a] = y[nf + a];
      const double acc = ws.qdd(free_idx[static_cast<std::size_t>(a)]);
      if (!std::isfinite(acc)) return 1;
      ydot[nf + a] = acc;
    }
    for (int c = 0; c < nc; ++c) ydot[2 * nf + c] = ceval[static_cast<std::size_t>(c)].zdot;
    return 0;
  }

  // The Jacobian rows of `newton` at (t, y), f0 = f(t, y): the deflection columns exact (F_T is
  // the only term that depends on z), the velocity columns by forward differences at the cached
  // position stage (no trigonometry, no mass matrix), the position columns by forward differences
  // of full right-hand sides. y is restored on return. Returns 0, or 1 when a right-hand side fails.
  int jacobian_rows(double t, double* y, const double* f0) {
    Eigen::MatrixXd& D = newton.rows();
    D.setZero();
    ++njac_rhs;  // the base point: positions and velocities come from the cache
    if (rhs(t, y, f_tmp.data()) != 0) return 1;
    for (int c = 0; c < nc; ++c) {
      const auto sc = static_cast<std::size_t>(c);
      const ContactSphere& sp = model.contacts[sc];
      const double dF = stick_force_dz(sp, cstate[sc], y[2 * nf + c], ceval[sc].zdot);
      if (dF == 0.0 || ceval[sc].depth <= 0.0) continue;
      // d qdd_f / d z_c = M_ff^-1 J_c^T (dF, 0): the generalized force of a unit change of z.
      const Vec3 w(-ceval[sc].point.y() * dF, dF, 0.0);
      for (int a = 0; a < nf; ++a) g_tmp(a) = 0.0;
      for (int k = sp.body; k >= 0; k = model.bodies[static_cast<std::size_t>(k)].parent) {
        const int a = ws.free_pos[static_cast<std::size_t>(k)];
        if (a >= 0) g_tmp(a) = ws.S[static_cast<std::size_t>(k)].dot(w);
      }
      solve_free_block(ws, g_tmp.data());
      for (int a = 0; a < nf; ++a) D(a, 2 * nf + c) = g_tmp(a);
    }
    auto column = [&](int j) {
      const double yj = y[j];
      const double h = 1e-7 * std::max(std::abs(yj), 1e-1);
      y[j] = yj + h;
      ++njac_rhs;
      const int r = rhs(t, y, f_tmp.data());
      y[j] = yj;
      if (r != 0) return 1;
      for (int i = 0; i < nf + nc; ++i) D(i, j) = (f_tmp(nf + i) - f0[nf + i]) / h;
      return 0;
    };
    for (int j = nf; j < 2 * nf; ++j)
      if (column(j) != 0) return 1;
    for (int j = 0; j < nf; ++j)
      if (column(j) != 0) return 1;
    return 0;
  }

  /// Contact sc touching down at the last contact evaluation: active, with its impact and tangential
  /// reference velocities.
  void touch_down(std::size_t sc) {
    const auto& p = model.contacts[sc].params;
    ContactState& cs = cstate[sc];
    cs = ContactState{};
    cs.active = true;
    cs.v_impact = std::max(std::abs(ceval[sc].depth_rate), p.v_impact_min);
    cs.vT_ref = std::max(std::abs(ceval[sc].v_slip), p.vT_ref_min);
  }

  /// The discrete contact state at the start (t, y): active where penetrating or, for a perturbed
  /// system, where the nominal's (`like`) is, with the velocities of its own geometry.
  void init_contacts(double t, const double* y, const std::vector<ContactState>* like = nullptr) {
    for (auto& s : cstate) s = ContactState{};
    kinematics_and_contacts(t, y);
    for (int c = 0; c < nc; ++c) {
      const auto sc = static_cast<std::size_t>(c);
      if (like ? (*like)[sc].active : ceval[sc].depth > 0.0) touch_down(sc);
    }
  }

  /// Contact c's event at (t, y), after kinematics_and_contacts(t, y) with the old discrete state:
  /// the new discrete state and the deflection's reset. `slide_sign` is the sliding direction a
  /// StickToSlide event takes (the nominal system decides it; a perturbed system takes the same).
  void apply_event(int c, ContactEventKind kind, double slide_sign, double* y) {
    const auto sc = static_cast<std::size_t>(c);
    ContactState& cs = cstate[sc];
    const ContactEval& e = ceval[sc];
    const ContactParams& p = model.contacts[sc].params;
    switch (kind) {
      case ContactEventKind::Onset:
        touch_down(sc);
        y[2 * nf + c] = 0.0;
        break;
      case ContactEventKind::Release:
        cs = ContactState{};
        y[2 * nf + c] = 0.0;
        break;
      case ContactEventKind::StickToSlide:
        cs.sliding = true;
        cs.slide_sign = slide_sign;
        break;
      case ContactEventKind::SlideToStick: {
        cs.sliding = false;
        // Keep the friction force continuous: the deflection that gives mu_sl F_N. A fit may
        // try mu_st below mu_sl; the stick then starts just inside the static cone (0.98 mu_st
        // F_N), not outside or on it, which would break it at once and chatter to the event budget.
        const double mu_restick = p.mu_sl < p.mu_st ? p.mu_sl : 0.98 * p.mu_st;
        y[2 * nf + c] = cs.slide_sign * std::pow(mu_restick * e.FN / p.cT, 1.0 / p.nT);
        cs.vT_ref = p.vT_ref_min;
        break;
      }
    }
  }

  /// Kinetic friction's direction at breakaway of contact c (after kinematics_and_contacts): the slip
  /// velocity's where there is one (above 1 mm/s), else opposite to the sticking force. The
  /// deflection's sign alone is wrong when the damping term broke the stick: just after a re-stick the
  /// slip reverses with z still pointing the old way, and friction taken from z then pushes the
  /// sliding sphere along, which the slide-to-stick root never stops.
  double breakaway_sign(int c, const double* y) const {
    const ContactEval& e = ceval[static_cast<std::size_t>(c)];
    const double z = y[2 * nf + c];
    if (std::abs(e.v_slip) > 1e-3) return e.v_slip > 0.0 ? 1.0 : -1.0;
    if (e.FT_stick != 0.0) return e.FT_stick < 0.0 ? 1.0 : -1.0;
    return z != 0.0 ? (z > 0.0 ? 1.0 : -1.0) : (e.v_slip >= 0.0 ? 1.0 : -1.0);
  }

  void roots(double t, const double* y, double* g) {
    if (!kinematics_and_contacts(t, y)) {
      for (int i = 0; i < 2 * nc; ++i) g[i] = 1.0;
      return;
    }
    for (int c = 0; c < nc; ++c) {
      const auto sc = static_cast<std::size_t>(c);
      const ContactEval& e = ceval[sc];
      const ContactState& s = cstate[sc];
      g[2 * c] = -e.depth;
      if (!s.active || model.contacts[sc].params.friction == FrictionLaw::Regularized) g[2 * c + 1] = 1.0;
      else if (!s.sliding) g[2 * c + 1] = model.contacts[sc].params.mu_st * e.FN - std::abs(e.FT_stick);
      else g[2 * c + 1] = s.slide_sign * e.v_slip;
    }
  }
};

OdeSystem::OdeSystem(const Model& model, const SimulationInputs& inputs)
    : impl_(std::make_unique<Impl>(model, inputs)) {}
OdeSystem::~OdeSystem() = default;
int OdeSystem::size() const { return impl_->n; }
int OdeSystem::n_free() const { return impl_->nf; }
const std::vector<int>& OdeSystem::free_coordinates() const { return impl_->free_idx; }
Eigen::VectorXd OdeSystem::initial_state() const {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(impl_->n);
  for (int a = 0; a < impl_->nf; ++a) {
    y(a) = impl_->inputs.q0(impl_->free_idx[static_cast<std::size_t>(a)]);
    y(impl_->nf + a) = impl_->inputs.qd0(impl_->free_idx[static_cast<std::size_t>(a)]);
  }
  return y;
}
void OdeSystem::init_contacts(double t, const Eigen::Ref<const Eigen::VectorXd>& y) {
  Eigen::VectorXd yy = y;
  const Impl::AllBodies all(*impl_);
  impl_->init_contacts(t, yy.data());
}
int OdeSystem::rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& y, Eigen::Ref<Eigen::VectorXd> ydot) {
  const Impl::AllBodies all(*impl_);  // q(), qd() and qdd() read every coordinate afterwards
  return impl_->rhs(t, y.data(), ydot.data());
}
int OdeSystem::jacobian(double t, const Eigen::Ref<const Eigen::VectorXd>& y, Eigen::Ref<Eigen::MatrixXd> J) {
  Impl& s = *impl_;
  Eigen::VectorXd yy = y, f0(s.n);
  const Impl::AllBodies all(s);
  if (s.rhs(t, yy.data(), f0.data()) != 0) return 1;
  if (s.jacobian_rows(t, yy.data(), f0.data()) != 0) return 1;
  J = Eigen::MatrixXd::Identity(s.n, s.n) - s.newton.dense(1.0);  // dense(gamma) = I - gamma J
  return 0;
}
std::vector<ContactState>& OdeSystem::contact_states() { return impl_->cstate; }
const Eigen::VectorXd& OdeSystem::q() const { return impl_->q; }
const Eigen::VectorXd& OdeSystem::qd() const { return impl_->qd; }
const Eigen::VectorXd& OdeSystem::qdd() const { return impl_->ws.qdd; }
const std::vector<ContactEval>& OdeSystem::contacts() const { return impl_->ceval; }

namespace {

struct CvodeCallbacks {
  static int rhs(realtype t, N_Vector y, N_Vector ydot, void* ud) {
    auto* s = static_cast<OdeSystem::Impl*>(ud);
    return s->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  }
  static int roots(realtype t, N_Vector y, realtype* g, void* ud) {
    static_cast<OdeSystem::Impl*>(ud)->roots(t, N_VGetArrayPointer(y), g);
    return 0;
  }
  // Exact kinematic rows (d q/dt = qd); forward differences for the dynamics and deflection rows.
  // The dense fallback (IntegratorOptions::analytic_structure_jacobian = false uses CVODES' own).
  static int jac(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* ud, N_Vector tmp1, N_Vector tmp2,
                 N_Vector) {
    auto* s = static_cast<OdeSystem::Impl*>(ud);
    const int n = s->n, nf = s->nf;
    double* yv = N_VGetArrayPointer(y);
    const double* f0 = N_VGetArrayPointer(fy);
    double* f1 = N_VGetArrayPointer(tmp1);
    (void)tmp2;
    SUNMatZero(J);
    for (int a = 0; a < nf; ++a) SM_ELEMENT_D(J, a, nf + a) = 1.0;
    for (int j = 0; j < n; ++j) {
      const double yj = yv[j];
      const double h = j < 2 * nf ? 1e-7 * std::max(std::abs(yj), 1e-1) : std::max(1e-7 * std::abs(yj), 1e-11);
      yv[j] = yj + h;
      ++s->njac_rhs;
      const int r = s->rhs(t, yv, f1);
      yv[j] = yj;
      if (r != 0) return 1;
      for (int i = nf; i < n; ++i) SM_ELEMENT_D(J, i, j) = (f1[i] - f0[i]) / h;
    }
    return 0;
  }
  // The structured linear system (structured_newton.hpp): CVODES decides when the Jacobian is
  // stale (jok); this only refreshes the Jacobian rows and records gamma. The SUNMatrix is a
  // placeholder: the matrix lives in OdeSystem::Impl::newton.
  static int linsys(realtype t, N_Vector y, N_Vector fy, SUNMatrix, booleantype jok, booleantype* jcur,
                    realtype gamma, void* ud, N_Vector, N_Vector, N_Vector) {
    auto* s = static_cast<OdeSystem::Impl*>(ud);
    s->newton_gamma = gamma;
    if (jok) {
      *jcur = SUNFALSE;
      return 0;
    }
    *jcur = SUNTRUE;
    return s->jacobian_rows(t, N_VGetArrayPointer(y), N_VGetArrayPointer(fy)) == 0 ? 0 : 1;
  }
  static SUNLinearSolver_Type ls_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
  static SUNLinearSolver_ID ls_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
  static int ls_initialize(SUNLinearSolver) { return SUNLS_SUCCESS; }
  static int ls_setup(SUNLinearSolver LS, SUNMatrix) {
    auto* s = static_cast<OdeSystem::Impl*>(LS->content);
    return s->newton.factor(s->newton_gamma) ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
  }
  static int ls_solve(SUNLinearSolver LS, SUNMatrix, N_Vector x, N_Vector b, realtype) {
    static_cast<OdeSystem::Impl*>(LS->content)->newton.solve(N_VGetArrayPointer(b), N_VGetArrayPointer(x));
    return SUNLS_SUCCESS;
  }
  static int ls_free(SUNLinearSolver LS) {
    LS->content = nullptr;
    SUNLinSolFreeEmpty(LS);
    return SUNLS_SUCCESS;
  }
  static SUNMatrix_ID mat_id(SUNMatrix) { return SUNMATRIX_CUSTOM; }
  static void mat_destroy(SUNMatrix A) { SUNMatFreeEmpty(A); }
  static void silent(int, const char*, const char*, char* msg, void* ud) {
    *static_cast<std::string*>(ud) = msg;
  }
};

struct CvodeHandles {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, atol = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* mem = nullptr;
  ~CvodeHandles() {
    if (mem) CVodeFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (atol) N_VDestroy(atol);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

}  // namespace

namespace {
/// The sensitivities' perturbed systems, reached from the nominal system's user data.
struct SensitivityContext {
  std::vector<OdeSystem::Impl*> systems;
  std::vector<double> eps;
  long rhs_evals = 0;
};
}  // namespace

struct SimulationRun {
  static int sens_rhs(int, realtype t, N_Vector y, N_Vector ydot, int iS, N_Vector yS, N_Vector ySdot, void* ud,
                      N_Vector tmp1, N_Vector) {
    auto* s = static_cast<OdeSystem::Impl*>(ud);
    auto* ctx = static_cast<SensitivityContext*>(s->sensitivity);
    const auto i = static_cast<std::size_t>(iS);
    const double eps = ctx->eps[i];
    const double* yv = N_VGetArrayPointer(y);
    const double* sv = N_VGetArrayPointer(yS);
    const double* f0 = N_VGetArrayPointer(ydot);
    double* yp = N_VGetArrayPointer(tmp1);
    double* out = N_VGetArrayPointer(ySdot);
    for (int k = 0; k < s->n; ++k) yp[k] = yv[k] + eps * sv[k];
    ++ctx->rhs_evals;
    if (ctx->systems[i]->rhs(t, yp, out) != 0) return 1;
    for (int k = 0; k < s->n; ++k) out[k] = (out[k] - f0[k]) / eps;
    return 0;
  }

  static void allocate(SimulationResult& res, std::size_t nt, int nq, int nc) {
    res.q.setZero(static_cast<Eigen::Index>(nt), nq);
    res.qd = res.q;
    res.qdd = res.q;
    res.contact_fn.setZero(static_cast<Eigen::Index>(nt), nc);
    res.contact_ft = res.contact_fn;
    res.contact_depth = res.contact_fn;
    res.contact_slip = res.contact_fn;
    res.contact_px = res.contact_fn;
    res.energy.setZero(static_cast<Eigen::Index>(nt));
  }

  static void truncate(SimulationResult& res, Eigen::Index rows, int nq, int nc) {
    res.q.conservativeResize(rows, nq);
    res.qd.conservativeResize(rows, nq);
    res.qdd.conservativeResize(rows, nq);
    res.contact_fn.conservativeResize(rows, nc);
    res.contact_ft.conservativeResize(rows, nc);
    res.contact_depth.conservativeResize(rows, nc);
    res.contact_slip.conservativeResize(rows, nc);
    res.contact_px.conservativeResize(rows, nc);
    res.energy.conservativeResize(rows);
  }

  /// Row `row` of `res` from system s at (t, y); returns the right-hand side's code.
  static int write_row(OdeSystem::Impl& s, double t, const double* y, double* ydot, SimulationResult& res, Eigen::Index row) {
    const Model& model = s.model;
    const OdeSystem::Impl::AllBodies all(s);  // every body and coordinate: the row records them all
    const int r = s.rhs(t, y, ydot);
    res.q.row(row) = s.q.transpose();
    res.qd.row(row) = s.qd.transpose();
    res.qdd.row(row) = s.ws.qdd.transpose();
    double E = kinetic_energy(model, s.ws) + potential_energy(model, s.ws) + spring_energy(model, s.q);
    for (int c = 0; c < s.nc; ++c) {
      const auto sc = static_cast<std::size_t>(c);
      res.contact_fn(row, c) = s.ceval[sc].FN;
      res.contact_ft(row, c) = s.ceval[sc].FT;
      res.contact_depth(row, c) = s.ceval[sc].depth;
      res.contact_slip(row, c) = s.ceval[sc].v_slip;
      res.contact_px(row, c) = s.ceval[sc].point.x();
      E += contact_elastic_energy(model.contacts[sc], s.ceval[sc].depth, y[2 * s.nf + c], s.cstate[sc]);
    }
    res.energy(row) = E;
    return r;
  }

  static SensitivityResult run(const Model& model, const SimulationInputs& inputs, const std::vector<Perturbation>& perturbations,
                               const std::vector<double>& t_out, const IntegratorOptions& opt) {
    SensitivityResult out;
    SimulationResult& res = out.nominal;
    if (t_out.size() < 2) throw std::invalid_argument("simulate: need at least 2 output times");
    for (std::size_t i = 1; i < t_out.size(); ++i)
      if (!(t_out[i] > t_out[i - 1]))
        throw std::invalid_argument("simulate: output times must increase strictly (index " + std::to_string(i) + ")");
    OdeSystem sys(model, inputs);
    OdeSystem::Impl& s = *sys.impl_;
    const int n = s.n, nq = s.nq, nc = s.nc;
    const int Ns = static_cast<int>(perturbations.size());
    const auto nS = perturbations.size();
    // The perturbed systems: the same state layout.
    std::vector<std::unique_ptr<OdeSystem>> psys;
    SensitivityContext ctx;
    for (std::size_t i = 0; i < nS; ++i) {
      const Perturbation& pt = perturbations[i];
      if (!pt.model || !pt.inputs || !(pt.eps != 0.0) || !std::isfinite(pt.eps))
        throw std::invalid_argument("simulate_sensitivities: perturbation " + std::to_string(i) + " has no model, no inputs or a zero step");
      if (pt.model->nq() != nq || static_cast<int>(pt.model->contacts.size()) != nc)
        throw std::invalid_argument("simulate_sensitivities: perturbation " + std::to_string(i) + " has " + std::to_string(pt.model->nq()) +
                                    " coordinates and " + std::to_string(pt.model->contacts.size()) + " contacts, the nominal system " +
                                    std::to_string(nq) + " and " + std::to_string(nc));
      psys.push_back(std::make_unique<OdeSystem>(*pt.model, *pt.inputs));
      if (psys.back()->impl_->free_idx != s.free_idx)
        throw std::invalid_argument("simulate_sensitivities: perturbation " + std::to_string(i) + " frees other coordinates than the nominal system");
      ctx.systems.push_back(psys.back()->impl_.get());
      ctx.eps.push_back(pt.eps);
    }
    s.sensitivity = &ctx;
    const std::size_t nt = t_out.size();
    allocate(res, nt, nq, nc);
    res.t.reserve(nt);
    std::vector<SimulationResult> praw(nS);  // the perturbed systems' outputs along y + eps s
    for (auto& r : praw) allocate(r, nt, nq, nc);

    CvodeHandles h;
    N_Vector* yS = nullptr;
    struct SensFree {
      N_Vector** v; int n;
      ~SensFree() { if (*v) N_VDestroyVectorArray(*v, n); }
    } sens_free{&yS, Ns};
    std::string cv_msg;
    auto finish = [&]() {
      out.sensitivity_rhs_evals = ctx.rhs_evals;
      const auto rows = static_cast<Eigen::Index>(res.t.size());
      out.derivative.assign(nS, SimulationResult{});
      for (std::size_t i = 0; i < nS; ++i) {
        SimulationResult& d = out.derivative[i];
        SimulationResult& p = praw[i];
        truncate(p, rows, nq, nc);
        const double e = ctx.eps[i];
        d.status = res.status;
        d.t_stop = res.t_stop;
        d.message = res.message;
        d.t = res.t;
        d.q = (p.q - res.q) / e;
        d.qd = (p.qd - res.qd) / e;
        d.qdd = (p.qdd - res.qdd) / e;
        d.contact_fn = (p.contact_fn - res.contact_fn) / e;
        d.contact_ft = (p.contact_ft - res.contact_ft) / e;
        d.contact_depth = (p.contact_depth - res.contact_depth) / e;
        d.contact_slip = (p.contact_slip - res.contact_slip) / e;
        d.contact_px = (p.contact_px - res.contact_px) / e;
        d.energy = (p.energy - res.energy) / e;
        if (out.grazing_events > 0) {  // no derivative: say so in every output rather than give a wrong one
          const double nan = std::numeric_limits<double>::quiet_NaN();
          for (Eigen::MatrixXd* m : {&d.q, &d.qd, &d.qdd, &d.contact_fn, &d.contact_ft, &d.contact_depth, &d.contact_slip, &d.contact_px})
            m->setConstant(nan);
          d.energy.setConstant(nan);
        }
      }
      return out;
    };
    auto fail = [&](SimStatus st, double t, const std::string& why) {
      res.status = st;
      res.t_stop = t;
      res.message = why;
      truncate(res, static_cast<Eigen::Index>(res.t.size()), nq, nc);
      return finish();
    };
    if (SUNContext_Create(nullptr, &h.ctx) != 0) return fail(SimStatus::StepFailure, t_out[0], "SUNContext_Create failed");
    h.y = N_VNew_Serial(n, h.ctx);
    h.atol = N_VNew_Serial(n, h.ctx);
    if (!h.y || !h.atol) return fail(SimStatus::StepFailure, t_out[0], "N_VNew_Serial failed");
    detail::use_fast_serial_ops(h.y);  // CVODES clones its work vectors from y
    double* y = N_VGetArrayPointer(h.y);
    double* at = N_VGetArrayPointer(h.atol);
    {
      Eigen::VectorXd y0 = sys.initial_state();
      for (int i = 0; i < n; ++i) {
        y[i] = y0(i);
        at[i] = i < 2 * s.nf ? opt.atol : opt.atol_tangential;
      }
    }
    s.init_contacts(t_out[0], y);
    std::vector<Eigen::VectorXd> yp(nS, Eigen::VectorXd::Zero(n));  // perturbed states, scratch
    if (Ns > 0) {
      yS = N_VCloneVectorArray(Ns, h.y);
      if (!yS) return fail(SimStatus::StepFailure, t_out[0], "N_VCloneVectorArray failed");
      for (std::size_t i = 0; i < nS; ++i) {
        const Eigen::VectorXd y0 = psys[i]->initial_state();
        double* si = N_VGetArrayPointer(yS[i]);
        for (int k = 0; k < n; ++k) si[k] = (y0(k) - y[k]) / ctx.eps[i];
        ctx.systems[i]->init_contacts(t_out[0], y0.data(), &s.cstate);
      }
    }
    std::vector<double> ydot(static_cast<std::size_t>(n)), ydot_p(static_cast<std::size_t>(n));
    auto record = [&](double t) {
      const auto row = static_cast<Eigen::Index>(res.t.size());
      res.t.push_back(t);
      const int r = write_row(s, t, y, ydot.data(), res, row);
      for (std::size_t i = 0; i < nS; ++i) {
        const double* si = N_VGetArrayPointer(yS[i]);
        for (int k = 0; k < n; ++k) yp[i](k) = y[k] + ctx.eps[i] * si[k];
        write_row(*ctx.systems[i], t, yp[i].data(), ydot_p.data(), praw[i], row);
      }
      return r;
    };
    if (record(t_out[0]) != 0) return fail(s.singular ? SimStatus::SingularMassMatrix : SimStatus::NonFinite, t_out[0],
                                           "initial state gives a non-finite or singular right-hand side");
    if (n == 0) {  // everything driven: nothing to integrate
      for (std::size_t k = 1; k < nt; ++k) record(t_out[k]);
      res.status = SimStatus::Success;
      res.t_stop = t_out.back();
      return finish();
    }

    h.mem = CVodeCreate(CV_BDF, h.ctx);
    if (!h.mem) return fail(SimStatus::StepFailure, t_out[0], "CVodeCreate failed");
    CVodeSetErrHandlerFn(h.mem, &CvodeCallbacks::silent, &cv_msg);
    CVodeInit(h.mem, &CvodeCallbacks::rhs, t_out[0], h.y);
    CVodeSVtolerances(h.mem, opt.rtol, h.atol);
    CVodeSetUserData(h.mem, &s);
    if (opt.analytic_structure_jacobian) {
      // The nf x nf reduced Newton system instead of SUNDIALS' dense (2 nf + nc)^2 LU.
      h.A = SUNMatNewEmpty(h.ctx);
      h.LS = SUNLinSolNewEmpty(h.ctx);
      if (!h.A || !h.LS) return fail(SimStatus::StepFailure, t_out[0], "could not create the linear solver");
      h.A->ops->getid = &CvodeCallbacks::mat_id;
      h.A->ops->destroy = &CvodeCallbacks::mat_destroy;
      h.LS->content = &s;
      h.LS->ops->gettype = &CvodeCallbacks::ls_type;
      h.LS->ops->getid = &CvodeCallbacks::ls_id;
      h.LS->ops->initialize = &CvodeCallbacks::ls_initialize;
      h.LS->ops->setup = &CvodeCallbacks::ls_setup;
      h.LS->ops->solve = &CvodeCallbacks::ls_solve;
      h.LS->ops->free = &CvodeCallbacks::ls_free;
      CVodeSetLinearSolver(h.mem, h.LS, h.A);
      CVodeSetLinSysFn(h.mem, &CvodeCallbacks::linsys);
    } else {
      h.A = SUNDenseMatrix(n, n, h.ctx);
      h.LS = SUNLinSol_Dense(h.y, h.A, h.ctx);
      CVodeSetLinearSolver(h.mem, h.LS, h.A);
    }
    if (nc > 0) CVodeRootInit(h.mem, 2 * nc, &CvodeCallbacks::roots);
    if (opt.max_step > 0.0) CVodeSetMaxStep(h.mem, opt.max_step);
    CVodeSetMaxNumSteps(h.mem, opt.max_steps);
    if (Ns > 0) {
      // Steps and their error test stay the state's own: the sensitivities ride along (staggered
      // corrector, same Newton matrix). A sensitivity corrector that fails to converge still shrinks
      // the step, so the nominal trajectory is simulate()'s within the tolerance, not bit for bit.
      if (CVodeSensInit1(h.mem, Ns, CV_STAGGERED, &SimulationRun::sens_rhs, yS) != CV_SUCCESS ||
          CVodeSensEEtolerances(h.mem) != CV_SUCCESS || CVodeSetSensErrCon(h.mem, SUNFALSE) != CV_SUCCESS)
        return fail(SimStatus::StepFailure, t_out[0], "could not set up the sensitivities" + (cv_msg.empty() ? "" : ": " + cv_msg));
    }

    // CVodeReInit resets CVODES' counters: accumulate them before each re-initialisation.
    auto add_stats = [&]() {
      res.stats.rhs_evals_jacobian = s.njac_rhs;
      long v = 0;
      CVodeGetNumSteps(h.mem, &v); res.stats.steps += v;
      CVodeGetNumRhsEvals(h.mem, &v); res.stats.rhs_evals += v;
      CVodeGetNumJacEvals(h.mem, &v); res.stats.jac_evals += v;
      CVodeGetNumLinSolvSetups(h.mem, &v); res.stats.lin_setups += v;
      CVodeGetNumErrTestFails(h.mem, &v); res.stats.err_test_fails += v;
      CVodeGetNumNonlinSolvConvFails(h.mem, &v); res.stats.nonlin_conv_fails += v;
      CVodeGetNumGEvals(h.mem, &v); res.stats.root_evals += v;
    };
    struct Action {
      int c;
      ContactEventKind kind;
      double sign;
    };
    std::vector<Action> actions;
    std::vector<int> rootsfound(static_cast<std::size_t>(2 * nc), 0);
    std::vector<double> g0(static_cast<std::size_t>(2 * nc)), g1(g0), gp(g0), dtau(nS, 0.0);
    Eigen::VectorXd fm(n), fp(n), ytmp(n);
    int n_events = 0;
    double t = t_out[0];
    for (std::size_t k = 1; k < nt; ++k) {
      const double tout = t_out[k];
      while (true) {
        const int flag = CVode(h.mem, tout, h.y, &t, CV_NORMAL);
        if (flag == CV_ROOT_RETURN) {
          CVodeGetRootInfo(h.mem, rootsfound.data());
          if (Ns > 0) {  // at the root: CVodeSensReInit below restarts from these
            double tret = t;
            CVodeGetSens(h.mem, &tret, yS);
          }
          // Re-evaluate the contacts exactly at the root with the old discrete state.
          s.kinematics_and_contacts(t, y);
          actions.clear();
          for (int c = 0; c < nc; ++c) {
            const auto sc = static_cast<std::size_t>(c);
            const ContactState& cs = s.cstate[sc];
            if (rootsfound[static_cast<std::size_t>(2 * c)] < 0 && !cs.active) actions.push_back({c, ContactEventKind::Onset, 1.0});
            else if (rootsfound[static_cast<std::size_t>(2 * c)] > 0 && cs.active) actions.push_back({c, ContactEventKind::Release, 1.0});
            else if (rootsfound[static_cast<std::size_t>(2 * c + 1)] != 0 && cs.active) {
              if (!cs.sliding) actions.push_back({c, ContactEventKind::StickToSlide, s.breakaway_sign(c, y)});
              else actions.push_back({c, ContactEventKind::SlideToStick, 1.0});
            }
          }
          if (Ns > 0 && !actions.empty()) {
            // The event time's derivative along each perturbation, from the first event's root function
            // g: dtau = -(dg/dp) / (dg/dt), dg/dt along the nominal trajectory just before the event.
            const Action& a0 = actions.front();
            const std::size_t gi = static_cast<std::size_t>(a0.kind == ContactEventKind::Onset || a0.kind == ContactEventKind::Release ? 2 * a0.c
                                                                                                                                     : 2 * a0.c + 1);
            s.rhs(t, y, fm.data());
            s.roots(t, y, g0.data());
            const double dt = 1e-7;
            for (int i = 0; i < n; ++i) ytmp(i) = y[i] + dt * fm(i);
            s.roots(t + dt, ytmp.data(), g1.data());
            const double gdot = (g1[gi] - g0[gi]) / dt;
            for (std::size_t i = 0; i < nS; ++i) {
              OdeSystem::Impl& pi = *ctx.systems[i];
              const double e = ctx.eps[i];
              const double* si = N_VGetArrayPointer(yS[i]);
              for (int q = 0; q < n; ++q) yp[i](q) = y[q] + e * si[q];
              pi.roots(t, yp[i].data(), gp.data());
              dtau[i] = -((gp[gi] - g0[gi]) / e) / gdot;
              // A grazing event (its root function barely moving): the event time is no smooth function of
              // the parameter, so there is no derivative to give.
              if (!std::isfinite(dtau[i]) || std::abs(e * dtau[i]) > 1e-4 * (t_out.back() - t_out.front())) {
                ++out.grazing_events;
                dtau[i] = 0.0;
              }
              // The perturbed system at its own event time, and its own jump there.
              for (int q = 0; q < n; ++q) yp[i](q) = y[q] + e * (si[q] + dtau[i] * fm(q));
              const double tp = t + e * dtau[i];
              pi.kinematics_and_contacts(tp, yp[i].data());
              for (const Action& a : actions) pi.apply_event(a.c, a.kind, a.sign, yp[i].data());
            }
            s.kinematics_and_contacts(t, y);
          }
          for (const Action& a : actions) {
            s.apply_event(a.c, a.kind, a.sign, y);
            res.events.push_back({t, a.c, a.kind});
          }
          if (Ns > 0 && !actions.empty()) {
            // Back from each perturbed event time to the nominal one along the new right-hand side.
            s.rhs(t, y, fp.data());
            for (std::size_t i = 0; i < nS; ++i) {
              const double e = ctx.eps[i];
              double* si = N_VGetArrayPointer(yS[i]);
              for (int q = 0; q < n; ++q) si[q] = (yp[i](q) - e * dtau[i] * fp(q) - y[q]) / e;
            }
          }
          if (++n_events > opt.max_events) {
            add_stats();
            return fail(SimStatus::TooManyEvents, t, "more than " + std::to_string(opt.max_events) + " contact events");
          }
          add_stats();
          if (CVodeReInit(h.mem, t, h.y) != CV_SUCCESS || (Ns > 0 && CVodeSensReInit(h.mem, CV_STAGGERED, yS) != CV_SUCCESS)) {
            add_stats();
            return fail(SimStatus::StepFailure, t, "could not restart the integrator after a contact event" + (cv_msg.empty() ? "" : ": " + cv_msg));
          }
          ++res.stats.reinits;
          if (res.stats.steps >= opt.max_steps)
            return fail(SimStatus::TooManySteps, t, "step budget of " + std::to_string(opt.max_steps) + " exhausted");
          CVodeSetMaxNumSteps(h.mem, opt.max_steps - res.stats.steps);
          continue;
        }
        if (flag < 0) {
          add_stats();
          SimStatus st = SimStatus::StepFailure;
          if (flag == CV_TOO_MUCH_WORK) st = SimStatus::TooManySteps;
          else if (s.singular) st = SimStatus::SingularMassMatrix;
          else if (flag == CV_RHSFUNC_FAIL || flag == CV_REPTD_RHSFUNC_ERR || flag == CV_UNREC_RHSFUNC_ERR)
            st = SimStatus::NonFinite;
          // CVodeGetReturnFlagName returns a malloc'd string that the caller frees.
          char* name = CVodeGetReturnFlagName(flag);
          std::string why = name ? name : "CVODE failure";
          std::free(name);
          return fail(st, t, why + (cv_msg.empty() ? "" : ": " + cv_msg));
        }
        break;
      }
      if (Ns > 0) {
        double tret = t;
        CVodeGetSens(h.mem, &tret, yS);
      }
      if (record(tout) != 0) {
        add_stats();
        return fail(SimStatus::NonFinite, tout, "non-finite state at an output time");
      }
    }
    add_stats();
    res.status = SimStatus::Success;
    res.t_stop = t_out.back();
    return finish();
  }
};

SimulationResult simulate(const Model& model, const SimulationInputs& inputs, const std::vector<double>& t_out,
                          const IntegratorOptions& opt) {
  return SimulationRun::run(model, inputs, {}, t_out, opt).nominal;
}

SensitivityResult simulate_sensitivities(const Model& model, const SimulationInputs& inputs,
                                         const std::vector<Perturbation>& perturbations, const std::vector<double>& t_out,
                                         const IntegratorOptions& opt) {
  return SimulationRun::run(model, inputs, perturbations, t_out, opt);
}

}  // namespace gaitid::core
