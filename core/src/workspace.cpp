#include "gaitid/core/workspace.hpp"

namespace gaitid::core {

Workspace::Workspace(const Model& model)
    : nq(model.nq()),
      theta(static_cast<std::size_t>(nq), 0.0),
      p_WB(static_cast<std::size_t>(nq), Vec2::Zero()),
      S(static_cast<std::size_t>(nq), Vec3::Zero()),
      Ic(static_cast<std::size_t>(nq), Mat3::Zero()),
      M(Eigen::MatrixXd::Zero(nq, nq)),
      V(static_cast<std::size_t>(nq), Vec3::Zero()),
      A(static_cast<std::size_t>(nq), Vec3::Zero()),
      F(static_cast<std::size_t>(nq), Vec3::Zero()),
      f_ext(static_cast<std::size_t>(nq), Vec3::Zero()),
      tau(Eigen::VectorXd::Zero(nq)),
      qdd(Eigen::VectorXd::Zero(nq)),
      qdd_tmp(Eigen::VectorXd::Zero(nq)),
      Mff(Eigen::MatrixXd::Zero(nq, nq)),
      rhs_f(Eigen::VectorXd::Zero(nq)),
      free_idx(static_cast<std::size_t>(nq), 0) {}

}  // namespace gaitid::core
