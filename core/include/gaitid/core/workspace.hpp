#pragma once
/// \file workspace.hpp
/// Everything computed from a Model at a state: built once, reused for every evaluation so
/// that no algorithm allocates. Fields are grouped by the stage that writes them (MuJoCo's
/// mjData habit): a later stage reads the earlier ones and never writes them.
#include <Eigen/Core>
#include <vector>

#include "gaitid/core/model.hpp"

namespace gaitid::core {

using Vec3 = Eigen::Vector3d;  ///< planar spatial vector (omega or moment, x, y) about the world origin
using Mat3 = Eigen::Matrix3d;

/// Planar spatial inertia about the world origin of a body (or of a subtree) whose mass m has its
/// centre at c: m (kg), first moment h = m c (kg m), second moment Io = I_com + m |c|^2 (kg m^2).
/// The 3 x 3 matrix is [[Io, -hy, hx], [-hy, m, 0], [hx, 0, m]]; a sum of such inertias is one.
struct SpatialInertia {
  double m = 0.0, hx = 0.0, hy = 0.0, Io = 0.0;
  /// Momentum (or force) I v of a twist (or acceleration) v = (omega, vx, vy).
  Vec3 operator*(const Vec3& v) const {
    return {Io * v(0) - hy * v(1) + hx * v(2), m * v(1) - hy * v(0), m * v(2) + hx * v(0)};
  }
  SpatialInertia& operator+=(const SpatialInertia& o) {
    m += o.m; hx += o.hx; hy += o.hy; Io += o.Io;
    return *this;
  }
  bool is_zero() const { return m == 0.0 && Io == 0.0; }
  Mat3 matrix() const {
    Mat3 I;
    I << Io, -hy, hx, -hy, m, 0.0, hx, 0.0, m;
    return I;
  }
};

/// A Workspace serves the Model it was built for (the cached split follows that model's parents).
struct Workspace {
  explicit Workspace(const Model& model);

  int nq;
  // position dependent (one per body), written by forward_kinematics(q)
  std::vector<double> theta;      ///< body angle in the world (rad)
  std::vector<double> cos_theta;  ///< cos(theta): one sincos per revolute joint and state
  std::vector<double> sin_theta;  ///< sin(theta)
  std::vector<double> q_trig;     ///< the q(i) whose cos/sin are cos_q/sin_q (NaN: none yet)
  std::vector<double> cos_q, sin_q;  ///< cos, sin of each revolute coordinate, reused while q(i) is unchanged
  std::vector<Vec2> p_WB;         ///< body frame origin in the world (m)
  std::vector<Vec3> S;            ///< joint motion subspace in world coordinates about the origin
  std::vector<SpatialInertia> I_WB;  ///< body spatial inertia about the world origin (body_inertias())
  bool inertias_current = false;     ///< I_WB belongs to the last forward_kinematics
  bool force_inertias_current = false;  ///< I_WB of the force bodies (force_body) belongs to it
  // position dependent, written by mass_matrix() / factor_free_mass_matrix()
  std::vector<SpatialInertia> Ic;    ///< composite (subtree) spatial inertia about the world origin (factor_free_mass_matrix: force bodies only)
  Eigen::MatrixXd M;           ///< mass matrix (nq x nq), written by mass_matrix() only
  Eigen::MatrixXd Mff;         ///< nq x nq: the free block's L^T D L factors (top-left nf x nf used)
  bool mff_factored = false;   ///< Mff holds the factors of the current positions and split
  // velocity dependent
  std::vector<Vec3> V;         ///< body twist (omega, v of the point at the world origin)
  std::vector<Vec3> A;         ///< body spatial acceleration
  std::vector<Vec3> F;         ///< body spatial force (RNEA)
  std::vector<Vec3> f_ext;     ///< external spatial force on each body about the origin
  Eigen::VectorXd tau;         ///< generalized forces (nq)
  Eigen::VectorXd qdd;         ///< accelerations (nq)
  // the driven / free split (cached: rebuilt only when the driven flags change)
  int nf = 0;                  ///< number of free coordinates
  std::vector<int> free_idx;   ///< free coordinates in increasing order (first nf used)
  std::vector<int> free_parent;  ///< nearest free ancestor of free_idx[a], as a free index; -1 = none
  std::vector<int> free_pos;   ///< position of coordinate i in free_idx, -1 when driven (nq)
  std::vector<char> split_driven;  ///< the driven flags the split was built for (empty: none yet)
  /// Bodies the free rows of the dynamics see (with the split): `force_body`, in the subtree of a free
  /// coordinate (their inertias and forces enter M_ff and the free generalized forces); `motion_body`,
  /// those and their ancestors (their accelerations). The free accelerations never read the others.
  std::vector<char> force_body, motion_body;
  // scratch
  Eigen::VectorXd qdd_tmp;     ///< nq
  Eigen::VectorXd rhs_f;       ///< nq
};

}  // namespace gaitid::core
