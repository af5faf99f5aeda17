#pragma once
/// \file dynamics.hpp
/// Rigid-body dynamics of a planar tree in world-frame planar spatial algebra:
/// mass matrix (composite rigid body), inverse dynamics (recursive Newton-Euler), and
/// forward dynamics with any subset of coordinates driven.
#include <Eigen/Core>

#include "gaitid/core/model.hpp"
#include "gaitid/core/workspace.hpp"

namespace gaitid::core {

/// Mass matrix M(q) into ws.M. Requires forward_kinematics(q) first.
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

/// Forward dynamics with the driven/free split. On entry ws holds forward_kinematics(q, qd) and
/// ws.f_ext; `tau` are the applied generalized forces (nq); `driven` (nq) marks prescribed
/// coordinates whose accelerations come from `qdd_driven` (nq, entries of free coordinates ignored).
/// Writes ws.qdd (free entries solved, driven entries copied). Returns false when the free block
/// of the mass matrix is not positive definite.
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
