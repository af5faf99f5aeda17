#include "gaitid/core/dynamics.hpp"

#include <cmath>

#include "gaitid/core/kinematics.hpp"

namespace gaitid::core {

namespace {
// Motion cross product m1 x m2.
inline Vec3 crm(const Vec3& a, const Vec3& b) {
  return {0.0, -a(0) * b(2) + a(2) * b(0), a(0) * b(1) - a(1) * b(0)};
}
// Force cross product v x* f.
inline Vec3 crf(const Vec3& v, const Vec3& f) {
  return {v(1) * f(2) - v(2) * f(1), -v(0) * f(2), v(0) * f(1)};
}
// Composite inertias: each body's plus its subtree's (bodies are ordered parent before child).
void composite_inertias(const Model& model, Workspace& ws) {
  body_inertias(model, ws);
  const int n = model.nq();
  for (int i = 0; i < n; ++i) ws.Ic[static_cast<std::size_t>(i)] = ws.I_WB[static_cast<std::size_t>(i)];
  for (int i = n - 1; i >= 0; --i) {
    const int p = model.bodies[static_cast<std::size_t>(i)].parent;
    if (p >= 0) ws.Ic[static_cast<std::size_t>(p)] += ws.Ic[static_cast<std::size_t>(i)];
  }
}
// The same for the force bodies alone (the split's free subtrees, closed under children): M_ff reads
// the composite inertias of free coordinates only. The same sums in the same order as above.
void force_composite_inertias(const Model& model, Workspace& ws) {
  force_body_inertias(model, ws);
  const int n = model.nq();
  for (int i = 0; i < n; ++i)
    if (ws.force_body[static_cast<std::size_t>(i)]) ws.Ic[static_cast<std::size_t>(i)] = ws.I_WB[static_cast<std::size_t>(i)];
  for (int i = n - 1; i >= 0; --i) {
    if (!ws.force_body[static_cast<std::size_t>(i)]) continue;
    const int p = model.bodies[static_cast<std::size_t>(i)].parent;
    if (p >= 0 && ws.force_body[static_cast<std::size_t>(p)]) ws.Ic[static_cast<std::size_t>(p)] += ws.Ic[static_cast<std::size_t>(i)];
  }
}
// The free coordinates of `driven`, each one's nearest free ancestor: the tree of M_ff.
void build_split(const Model& model, Workspace& ws, const std::vector<bool>& driven) {
  const int n = model.nq();
  bool same = static_cast<int>(ws.split_driven.size()) == n;
  for (int i = 0; same && i < n; ++i) same = (ws.split_driven[static_cast<std::size_t>(i)] != 0) == driven[static_cast<std::size_t>(i)];
  if (same) return;
  ws.split_driven.assign(static_cast<std::size_t>(n), 0);
  int nf = 0;
  for (int i = 0; i < n; ++i) {
    const auto si = static_cast<std::size_t>(i);
    ws.split_driven[si] = driven[si] ? 1 : 0;
    ws.free_pos[si] = driven[si] ? -1 : nf;
    if (!driven[si]) ws.free_idx[static_cast<std::size_t>(nf++)] = i;
  }
  ws.nf = nf;
  for (int a = 0; a < nf; ++a) {
    int p = model.bodies[static_cast<std::size_t>(ws.free_idx[static_cast<std::size_t>(a)])].parent;
    while (p >= 0 && driven[static_cast<std::size_t>(p)]) p = model.bodies[static_cast<std::size_t>(p)].parent;
    ws.free_parent[static_cast<std::size_t>(a)] = p < 0 ? -1 : ws.free_pos[static_cast<std::size_t>(p)];
  }
  // Force bodies: a free coordinate's body and everything below it; motion bodies: those and their
  // ancestors (bodies are ordered parent before child).
  for (int i = 0; i < n; ++i) {
    const auto si = static_cast<std::size_t>(i);
    const int p = model.bodies[si].parent;
    ws.force_body[si] = (!driven[si] || (p >= 0 && ws.force_body[static_cast<std::size_t>(p)])) ? 1 : 0;
    ws.motion_body[si] = ws.force_body[si];
  }
  for (int i = n - 1; i >= 0; --i) {
    const int p = model.bodies[static_cast<std::size_t>(i)].parent;
    if (p >= 0 && ws.motion_body[static_cast<std::size_t>(i)]) ws.motion_body[static_cast<std::size_t>(p)] = 1;
  }
  ws.force_inertias_current = false;
  ws.mff_factored = false;
}
// RNEA (Featherstone's recursive Newton-Euler): every body (All), or for the free rows alone the
// motion bodies' accelerations and the force bodies' forces (ws.tau written at the force bodies'
// coordinates only). The kept bodies see the same operations in the same order either way.
template <bool All>
void rnea(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& qdd) {
  const int n = model.nq();
  const Vec3 a0(0.0, -model.gravity.x(), -model.gravity.y());
  auto force = [&](std::size_t b) { return All || ws.force_body[b]; };
  for (int i = 0; i < n; ++i) {
    const auto si = static_cast<std::size_t>(i);
    if (!All && !ws.motion_body[si]) continue;
    const int p = model.bodies[si].parent;
    // Sdot qd = V_parent x (S qd) = V_parent x V_i, since S x S = 0.
    if (p < 0) {
      ws.A[si] = a0 + ws.S[si] * qdd(i);
    } else {
      const auto sp = static_cast<std::size_t>(p);
      ws.A[si] = ws.A[sp] + crm(ws.V[sp], ws.V[si]) + ws.S[si] * qdd(i);
    }
    if (!force(si)) continue;
    const SpatialInertia& I = ws.I_WB[si];
    if (I.is_zero()) ws.F[si] = -ws.f_ext[si];  // massless frame (pelvis sliders)
    else ws.F[si] = I * ws.A[si] + crf(ws.V[si], I * ws.V[si]) - ws.f_ext[si];
  }
  for (int i = n - 1; i >= 0; --i) {
    const auto si = static_cast<std::size_t>(i);
    if (!force(si)) continue;
    ws.tau(i) = ws.S[si].dot(ws.F[si]);
    const int p = model.bodies[si].parent;
    if (p >= 0 && force(static_cast<std::size_t>(p))) ws.F[static_cast<std::size_t>(p)] += ws.F[si];
  }
}
}  // namespace

const Eigen::MatrixXd& mass_matrix(const Model& model, Workspace& ws) {
  const int n = model.nq();
  composite_inertias(model, ws);
  for (int i = 0; i < n; ++i) {
    const Vec3 F = ws.Ic[static_cast<std::size_t>(i)] * ws.S[static_cast<std::size_t>(i)];
    ws.M(i, i) = ws.S[static_cast<std::size_t>(i)].dot(F);
    for (int j = model.bodies[static_cast<std::size_t>(i)].parent; j >= 0;
         j = model.bodies[static_cast<std::size_t>(j)].parent) {
      const double v = ws.S[static_cast<std::size_t>(j)].dot(F);
      ws.M(i, j) = v;
      ws.M(j, i) = v;
    }
    // Entries between i and non-ancestors are never written: zero since the Workspace was built.
  }
  return ws.M;
}

void clear_external_forces(Workspace& ws) {
  for (auto& f : ws.f_ext) f.setZero();
}

const Eigen::VectorXd& inverse_dynamics(const Model& model, Workspace& ws,
                                        const Eigen::Ref<const Eigen::VectorXd>& qdd) {
  body_inertias(model, ws);
  rnea<true>(model, ws, qdd);
  return ws.tau;
}

bool factor_free_mass_matrix(const Model& model, Workspace& ws, const std::vector<bool>& driven) {
  build_split(model, ws, driven);
  force_composite_inertias(model, ws);
  ws.mff_factored = false;
  const int nf = ws.nf;
  Eigen::MatrixXd& H = ws.Mff;  // lower triangle: H(a, b) with b = a or b a free ancestor of a
  for (int a = 0; a < nf; ++a) {
    const auto i = static_cast<std::size_t>(ws.free_idx[static_cast<std::size_t>(a)]);
    const Vec3 F = ws.Ic[i] * ws.S[i];
    H(a, a) = ws.S[i].dot(F);
    for (int b = ws.free_parent[static_cast<std::size_t>(a)]; b >= 0; b = ws.free_parent[static_cast<std::size_t>(b)])
      H(a, b) = ws.S[static_cast<std::size_t>(ws.free_idx[static_cast<std::size_t>(b)])].dot(F);
  }
  // LTDL (Featherstone, Rigid Body Dynamics Algorithms, Table 6.3): leaves D on the diagonal and
  // the unit lower-triangular L below it, touching only ancestor pairs.
  for (int k = nf - 1; k >= 0; --k) {
    const double d = H(k, k);
    if (!(d > 0.0)) return false;
    for (int i = ws.free_parent[static_cast<std::size_t>(k)]; i >= 0; i = ws.free_parent[static_cast<std::size_t>(i)]) {
      const double a = H(k, i) / d;
      for (int j = i; j >= 0; j = ws.free_parent[static_cast<std::size_t>(j)]) H(i, j) -= a * H(k, j);
      H(k, i) = a;
    }
  }
  ws.mff_factored = true;
  return true;
}

void solve_free_block(const Workspace& ws, double* x) {
  const int nf = ws.nf;
  const Eigen::MatrixXd& H = ws.Mff;
  for (int i = nf - 1; i >= 0; --i)  // L^T y = b
    for (int j = ws.free_parent[static_cast<std::size_t>(i)]; j >= 0; j = ws.free_parent[static_cast<std::size_t>(j)])
      x[j] -= H(i, j) * x[i];
  for (int i = 0; i < nf; ++i) x[i] /= H(i, i);  // D
  for (int i = 0; i < nf; ++i)  // L x = z
    for (int j = ws.free_parent[static_cast<std::size_t>(i)]; j >= 0; j = ws.free_parent[static_cast<std::size_t>(j)])
      x[i] -= H(i, j) * x[j];
}

void solve_free_accelerations(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& tau,
                              const Eigen::Ref<const Eigen::VectorXd>& qdd_driven) {
  const int n = model.nq(), nf = ws.nf;
  for (int i = 0; i < n; ++i) ws.qdd_tmp(i) = ws.free_pos[static_cast<std::size_t>(i)] < 0 ? qdd_driven(i) : 0.0;
  force_body_inertias(model, ws);
  rnea<false>(model, ws, ws.qdd_tmp);  // bias + driven inertia - external, at the free rows
  for (int a = 0; a < nf; ++a) {
    const int i = ws.free_idx[static_cast<std::size_t>(a)];
    ws.rhs_f(a) = tau(i) - ws.tau(i);
  }
  solve_free_block(ws, ws.rhs_f.data());
  ws.qdd = ws.qdd_tmp;
  for (int a = 0; a < nf; ++a) ws.qdd(ws.free_idx[static_cast<std::size_t>(a)]) = ws.rhs_f(a);
}

bool forward_dynamics(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& tau,
                      const std::vector<bool>& driven, const Eigen::Ref<const Eigen::VectorXd>& qdd_driven) {
  if (!factor_free_mass_matrix(model, ws, driven)) return false;
  solve_free_accelerations(model, ws, tau, qdd_driven);
  return true;
}

void add_spring_forces(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> tau) {
  for (const auto& s : model.springs) tau(s.coordinate) += spring_torque(s, q(s.coordinate), qd(s.coordinate));
}

double spring_energy(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q) {
  double U = 0.0;
  for (const auto& s : model.springs) {
    const double dq = q(s.coordinate) - s.theta0;
    const double k = (dq < 0.0 && s.k_neg >= 0.0) ? s.k_neg : s.k;
    U += 0.5 * k * dq * dq;
  }
  return U;
}

}  // namespace gaitid::core
