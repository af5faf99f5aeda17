#pragma once
/// \file dynamics.hpp
/// Rigid-body dynamics of a planar tree in world-frame planar spatial algebra:
/// mass matrix (composite rigid body), inverse dynamics (recursive Newton-Euler), and
/// forward dynamics with any subset of coordinates driven.
#include <Eigen/Core>

#include "gaitid/core/model.hpp"
#include "gaitid/core/workspace.hpp"

namespace gaitid::core {

/// Mass matrix M(q) into ws.M (composite rigid body). Requires forward_kinematics(q) first.
/// Writes ws.Ic and ws.M.
const Eigen::MatrixXd& mass_matrix(const Model& model, Workspace& ws);

/// tau = M qdd + C(q, qd) - J^T f_ext, with gravity, into ws.tau.
/// Requires forward_kinematics(q, qd) and ws.f_ext set (zero it when there is none).
const Eigen::VectorXd& inverse_dynamics(const Model& model, Workspace& ws,
                                        const Eigen::Ref<const Eigen::VectorXd>& qdd);

/// Add a point force F_W (world) applied at world point p_W to body b's external force.
inline void add_point_force(Workspace& ws, int body, const Vec2& p_W, const Vec2& F_W) {
  ws.f_ext[body] += Vec3(p_W.x() * F_W.y() - p_W.y() * F_W.x(), F_W.x(), F_W.y());
}
void clear_external_forces(Workspace& ws);

/// Position stage of forward dynamics: the split for `driven` (nq; rebuilt only when the flags
/// change), composite inertias, the free block M_ff of the mass matrix and its tree-sparse
/// factorisation M_ff = L^T D L (Featherstone's LTDL on the tree that the free coordinates form
/// among themselves, so no fill-in). Requires forward_kinematics(q). Writes ws.Ic of the force bodies
/// (ws.force_body: the free coordinates' subtrees; the others' entries are left as they were), ws.Mff and
/// the split fields (ws.nf, ws.free_idx, ws.free_parent, ws.free_pos, ws.force_body, ws.motion_body).
/// Returns false when M_ff is not positive definite.
bool factor_free_mass_matrix(const Model& model, Workspace& ws, const std::vector<bool>& driven);

/// Solve M_ff x = b in place (x: ws.nf entries, in free order) with the factors of
/// factor_free_mass_matrix.
void solve_free_block(const Workspace& ws, double* x);

/// Velocity stage of forward dynamics: after factor_free_mass_matrix (same positions and split),
/// body_velocities(qd) and ws.f_ext, the free accelerations from applied generalized forces `tau`
/// (nq) with the driven ones prescribed by `qdd_driven` (nq, entries of free coordinates ignored).
/// Writes ws.qdd (free entries solved, driven entries copied) and the free entries of ws.tau (the bias
/// of RNEA there); ws.A of the motion bodies and ws.F of the force bodies (the others' are not written).
void solve_free_accelerations(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& tau,
                              const Eigen::Ref<const Eigen::VectorXd>& qdd_driven);

/// Forward dynamics with the driven/free split: factor_free_mass_matrix, then
/// solve_free_accelerations. On entry ws holds forward_kinematics(q, qd) and ws.f_ext; `tau` are the
/// applied generalized forces (nq); `driven` (nq) marks prescribed coordinates whose accelerations
/// come from `qdd_driven` (nq, entries of free coordinates ignored). Writes ws.qdd (free entries
/// solved, driven entries copied). Returns false when the free block of the mass matrix is not
/// positive definite.
bool forward_dynamics(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& tau,
                      const std::vector<bool>& driven, const Eigen::Ref<const Eigen::VectorXd>& qdd_driven);

/// Torque of one joint spring-damper at coordinate value q and rate qd (bilinear when k_neg >= 0).
inline double spring_torque(const JointSpring& s, double q, double qd) {
  const double dq = q - s.theta0;
  const double k = (dq < 0.0 && s.k_neg >= 0.0) ? s.k_neg : s.k;
  return -k * dq - s.c * qd;
}

/// Generalized forces of the model's joint springs at (q, qd), added into tau.
void add_spring_forces(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> tau);
/// Potential energy stored in the joint springs (J).
double spring_energy(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q);

}  // namespace gaitid::core
