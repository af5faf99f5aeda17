#include "gaitid/core/workspace.hpp"

#include <limits>

namespace gaitid::core {

Workspace::Workspace(const Model& model)
    : nq(model.nq()),
      theta(static_cast<std::size_t>(nq), 0.0),
      cos_theta(static_cast<std::size_t>(nq), 1.0),
      sin_theta(static_cast<std::size_t>(nq), 0.0),
      q_trig(static_cast<std::size_t>(nq), std::numeric_limits<double>::quiet_NaN()),
      cos_q(static_cast<std::size_t>(nq), 1.0),
      sin_q(static_cast<std::size_t>(nq), 0.0),
      p_WB(static_cast<std::size_t>(nq), Vec2::Zero()),
      S(static_cast<std::size_t>(nq), Vec3::Zero()),
      I_WB(static_cast<std::size_t>(nq)),
      Ic(static_cast<std::size_t>(nq)),
      M(Eigen::MatrixXd::Zero(nq, nq)),
      Mff(Eigen::MatrixXd::Zero(nq, nq)),
      V(static_cast<std::size_t>(nq), Vec3::Zero()),
      A(static_cast<std::size_t>(nq), Vec3::Zero()),
      F(static_cast<std::size_t>(nq), Vec3::Zero()),
      f_ext(static_cast<std::size_t>(nq), Vec3::Zero()),
      tau(Eigen::VectorXd::Zero(nq)),
      qdd(Eigen::VectorXd::Zero(nq)),
      free_idx(static_cast<std::size_t>(nq), 0),
      free_parent(static_cast<std::size_t>(nq), -1),
      free_pos(static_cast<std::size_t>(nq), -1),
      split_driven(),
      force_body(static_cast<std::size_t>(nq), 1),
      motion_body(static_cast<std::size_t>(nq), 1),
      qdd_tmp(Eigen::VectorXd::Zero(nq)),
      rhs_f(Eigen::VectorXd::Zero(nq)) {
  split_driven.reserve(static_cast<std::size_t>(nq));
}

}  // namespace gaitid::core
