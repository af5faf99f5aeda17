#pragma once
/// \file kinematics.hpp
/// Forward kinematics of a planar tree and of points fixed to its bodies.
#include <Eigen/Core>

#include "gaitid/core/model.hpp"
#include "gaitid/core/workspace.hpp"

namespace gaitid::core {

/// Position stage: body poses and motion subspaces from q (nq), at most one sine and cosine per
/// revolute joint (none for a coordinate unchanged since the last call). Writes ws.theta,
/// ws.cos_theta, ws.sin_theta, ws.p_WB, ws.S and marks ws.I_WB stale.
void forward_kinematics(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q);

/// Body spatial inertias about the world origin (ws.I_WB) at the positions of the last
/// forward_kinematics, unless already current. The dynamics functions call it themselves.
void body_inertias(const Model& model, Workspace& ws);
/// The same for the bodies of Workspace::force_body alone (what the free rows of the dynamics read).
void force_body_inertias(const Model& model, Workspace& ws);

/// Velocity stage: body twists from qd (nq) at the positions of the last forward_kinematics(q).
/// Writes ws.V only, so a new qd at the same q costs no trigonometry.
void body_velocities(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& qd);

/// The two stages for the bodies flagged in `bodies` alone (nq flags, closed under parents: every
/// flagged body's parent flagged); the others keep their last poses and twists. The simulation's
/// right-hand side computes only the bodies its free rows and contacts read (simulate.cpp). Throws
/// std::invalid_argument for a flag count other than nq.
void forward_kinematics(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const std::vector<char>& bodies);
void body_velocities(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& qd,
                     const std::vector<char>& bodies);

/// Both stages: forward_kinematics(q), then body_velocities(qd).
void forward_kinematics(const Model& model, Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& qd);

/// World position of a point given in a body's frame (after forward_kinematics).
Vec2 point_position(const Workspace& ws, int body, const Vec2& p_B);
/// World velocity of a body-fixed point (after forward_kinematics with qd).
Vec2 point_velocity(const Workspace& ws, int body, const Vec2& p_B);
/// Velocity of the body-fixed material point currently at world position p_W.
inline Vec2 twist_at(const Vec3& V, const Vec2& p_W) { return {V(1) - V(0) * p_W.y(), V(2) + V(0) * p_W.x()}; }
/// 2 x nq Jacobian of a body-fixed point's world position (after forward_kinematics).
void point_jacobian(const Model& model, const Workspace& ws, int body, const Vec2& p_B,
                    Eigen::Ref<Eigen::MatrixXd> J);
/// Body angle Jacobian (1 x nq): 1 for each revolute ancestor joint.
void angle_jacobian(const Model& model, int body, Eigen::Ref<Eigen::RowVectorXd> J);
/// Whether coordinate j moves body b (j is b's joint or one of its ancestors').
bool is_ancestor(const Model& model, int j, int b);

/// Kinetic and potential energy of the bodies (J).
double kinetic_energy(const Model& model, const Workspace& ws);
double potential_energy(const Model& model, const Workspace& ws);
/// Centre of mass of the whole model (m), after forward_kinematics.
Vec2 center_of_mass(const Model& model, const Workspace& ws);

}  // namespace gaitid::core
