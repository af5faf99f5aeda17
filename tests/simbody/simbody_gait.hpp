#pragma once
/// \file simbody_gait.hpp
/// An independent Simbody 3.7 model of gaitid's 12-coordinate sagittal gait model, built from the
/// Anthropometry numbers and the conventions documented in gait_model.hpp (never from gaitid's
/// Model bodies). Used by test_simbody and by the Simbody benchmarks.
///
/// Every translation unit that includes this header must be compiled with -UNDEBUG: Debian's
/// Simbody is built without NDEBUG and its State layout depends on it (see PEERS.md).
#include <Eigen/Core>
#include <Simbody.h>

#include <array>

#include "gaitid/core/gait_model.hpp"

namespace gaitid::simbody_ref {

class SimbodyGait {
 public:
  explicit SimbodyGait(const core::Anthropometry& a = core::Anthropometry{});
  SimbodyGait(const SimbodyGait&) = delete;
  SimbodyGait& operator=(const SimbodyGait&) = delete;

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  SimTK::Force::UniformGravity gravity;
  SimTK::Force::DiscreteForces discrete;
  /// Mobilized bodies in gaitid coordinate order (one mobility each).
  std::array<SimTK::MobilizedBody, core::gait::kNumCoords> mob;
  SimTK::State state;
  /// uidx[i]: index in Simbody's u (and q) vector of gaitid coordinate i.
  std::array<int, core::gait::kNumCoords> uidx{};

  /// Set q and u (gaitid order). Invalidates Position stage and above.
  void set_state(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd);
  /// Applied generalized forces (gaitid order) into DiscreteForces; body forces cleared.
  void set_mobility_forces(const Eigen::Ref<const Eigen::VectorXd>& tau);
  void clear_body_forces();
  /// Add a world force F at the world point p (x, y) to the body of coordinate `coord`'s mobilizer.
  /// Requires Position stage.
  void add_point_force(int coord, const Eigen::Vector2d& p_W, const Eigen::Vector2d& F_W);

  /// Mass matrix in gaitid order (realizes Position).
  Eigen::MatrixXd mass_matrix();
  /// Forward dynamics with every coordinate free: Simbody's own O(n) articulated-body solver
  /// (realize(Acceleration)), gaitid order.
  Eigen::VectorXd free_accelerations();
  /// Residual r(udot) = M udot + c - f_applied (gravity + DiscreteForces), gaitid order, by
  /// Simbody's inverse dynamics (calcResidualForceIgnoringConstraints). Realizes Dynamics.
  Eigen::VectorXd residual(const Eigen::Ref<const Eigen::VectorXd>& udot);
  /// Driven/free split solved from Simbody's M and residual: M_ff udot_f = -r_f(udot_d, udot_f = 0).
  Eigen::VectorXd split_accelerations(const std::vector<bool>& driven, const Eigen::Ref<const Eigen::VectorXd>& qdd_d);

 private:
  SimTK::Vector tmp_u_, tmp_r_;
};

}  // namespace gaitid::simbody_ref
