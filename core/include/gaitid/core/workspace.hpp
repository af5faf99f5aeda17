#pragma once
/// \file workspace.hpp
/// Everything computed from a Model at a state: built once, reused for every evaluation so
/// that no algorithm allocates.
#include <Eigen/Core>
#include <vector>

#include "gaitid/core/model.hpp"

namespace gaitid::core {

using Vec3 = Eigen::Vector3d;  ///< planar spatial vector (omega or moment, x, y) about the world origin
using Mat3 = Eigen::Matrix3d;

struct Workspace {
  explicit Workspace(const Model& model);

  int nq;
  // position dependent (one per body)
  std::vector<double> theta;   ///< body angle in the world (rad)
  std::vector<Vec2> p_WB;      ///< body frame origin in the world (m)
  std::vector<Vec3> S;         ///< joint motion subspace in world coordinates about the origin
  std::vector<Mat3> Ic;        ///< composite spatial inertia about the world origin
  Eigen::MatrixXd M;           ///< mass matrix (nq x nq)
  // velocity dependent
  std::vector<Vec3> V;         ///< body twist (omega, v of the point at the world origin)
  std::vector<Vec3> A;         ///< body spatial acceleration
  std::vector<Vec3> F;         ///< body spatial force (RNEA)
  std::vector<Vec3> f_ext;     ///< external spatial force on each body about the origin
  Eigen::VectorXd tau;         ///< generalized forces (nq)
  Eigen::VectorXd qdd;         ///< accelerations (nq)
  // scratch for the driven / free split
  Eigen::VectorXd qdd_tmp;     ///< nq
  Eigen::MatrixXd Mff;         ///< nq x nq (top-left nf x nf used)
  Eigen::VectorXd rhs_f;       ///< nq
  std::vector<int> free_idx;   ///< scratch (nq)
};

}  // namespace gaitid::core
