#pragma once
/// \file model.hpp
/// The constant description of a planar multibody tree: bodies, joints, force elements and
/// contact spheres. Everything that changes while simulating lives in `Workspace`.
///
/// Conventions: the plane is x (forward) / y (up); rotations are about +z (counter-clockwise
/// when viewed with x to the right). Every joint has one coordinate. SI units throughout.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace gaitid::core {

using Vec2 = Eigen::Vector2d;

enum class JointType { Revolute, PrismaticX, PrismaticY };

/// One rigid body and the joint that connects it to its parent (or to the world).
struct Body {
  std::string name;
  int parent = -1;            ///< index of the parent body; -1 = world. Must be < own index.
  JointType joint = JointType::Revolute;
  std::string coordinate;     ///< name of the joint coordinate
  Vec2 p_PJ = Vec2::Zero();   ///< joint location in the parent frame (m)
  double mass = 0.0;          ///< kg
  Vec2 com = Vec2::Zero();    ///< centre of mass in the body frame (m)
  double inertia = 0.0;       ///< rotational inertia about the centre of mass (kg m^2)
};

/// Normal-force law of a contact sphere: F_N = c_N delta^n (1 + D delta_dot / |v_impact|).
enum class ContactLaw {
  Source,              ///< D = n (1/e - 1) (the source study's Eq. 3.2 as printed)
  HuntCrossley,        ///< D = 1.5 (1 - e)
  LankaraniNikravesh,  ///< D = 0.75 (1 - e^2)
  Flores,              ///< D = 8 (1 - e) / (5 e) (Flores et al. 2011)
  Restitution,         ///< D solved numerically so that a free impact rebounds with exactly e
};

/// Tangential law of a contact sphere.
enum class FrictionLaw {
  /// The source's (eqs. 3.4-3.6): an elastic tangential deflection z with stiffness c_T |z|^n_T and
  /// restitution e_T while |F_T| < mu_st F_N, Coulomb sliding mu_sl F_N outside the cone; stick and
  /// slip are integrator events.
  StickSlip,
  /// Regularized Coulomb friction with a Stribeck peak and a viscous term, as Simbody's and OpenSim's
  /// Hunt-Crossley force: F_T = -F_N [min(v/v_t, 1) (mu_sl + 2 (mu_st - mu_sl) / (1 + (v/v_t)^2)) + mu_v |v|] sign(v),
  /// v the slip velocity against the floor. No tangential state and no stick/slip events: a "stuck" foot
  /// creeps at |v| < v_t with a force proportional to the creep, which damps the body's fore-aft motion
  /// on the foot (the elastic deflection of StickSlip oscillates undamped near z = 0, where c_T |z|^1.5
  /// and its damping both vanish).
  Regularized,
};

/// Material parameters of a contact sphere against the floor.
struct ContactParams {
  ContactLaw law = ContactLaw::Source;
  FrictionLaw friction = FrictionLaw::StickSlip;
  double cN = 6.5e5;        ///< normal stiffness (N/m^n)
  double n = 1.5;           ///< normal exponent
  double e = 0.4;           ///< normal restitution (0,1]
  double cT = 6.5e5;        ///< tangential stiffness (N/m^nT)
  double nT = 1.5;          ///< tangential exponent
  double eT = 0.01;         ///< tangential restitution [0,1]
  double mu_st = 0.5;       ///< sticking friction coefficient
  double mu_sl = 0.4;       ///< sliding friction coefficient
  double v_impact_min = 0.05;  ///< floor on |impact velocity| (m/s) so slow touch-downs stay finite
  double vT_ref_min = 0.05;    ///< floor on the tangential reference velocity (m/s)
  double v_t = 0.01;           ///< FrictionLaw::Regularized: transition velocity (m/s), where the force peaks at mu_st F_N
  double mu_v = 0.0;           ///< FrictionLaw::Regularized: viscous friction coefficient (s/m)
};

/// A sphere fixed to a body, touching the floor plane y = floor_height (+ its own offset).
struct ContactSphere {
  std::string name;
  int body = -1;
  Vec2 center = Vec2::Zero();  ///< sphere centre in the body frame (m)
  double radius = 0.02;        ///< m
  ContactParams params;
};

/// Torsional spring-damper on a revolute coordinate (or linear on a prismatic one):
/// tau = -k (q - theta0) - c qd, with k replaced by k_neg when q < theta0 (bilinear).
struct JointSpring {
  std::string name;
  int coordinate = -1;
  double k = 0.0;        ///< N m/rad
  double k_neg = -1.0;   ///< stiffness for q < theta0; < 0 means "same as k"
  double c = 0.0;        ///< N m s/rad
  double theta0 = 0.0;   ///< neutral angle (rad)
};

struct Model {
  std::vector<Body> bodies;
  std::vector<JointSpring> springs;
  std::vector<ContactSphere> contacts;
  Vec2 gravity{0.0, -9.81};  ///< m/s^2
  double floor_height = 0.0; ///< height of the floor plane (m)

  int nq() const { return static_cast<int>(bodies.size()); }
  /// Index of a coordinate by name; throws std::invalid_argument listing the names when absent.
  int coordinate(const std::string& name) const;
  /// Index of a body by name; throws std::invalid_argument when absent.
  int body(const std::string& name) const;
  /// Checks parents, masses and indices; throws std::invalid_argument with the offending field.
  void validate() const;
  double total_mass() const;
};

/// Whether a force on `body` can move a free coordinate (`is_free`: one flag per coordinate, each
/// body's own joint): true where the body's joint or one of its ancestors' is free. A point force on a
/// body enters the generalized forces of that body's joint and its ancestors' only, so a contact on a
/// body where this is false changes no free acceleration: the simulated free motion is the same with
/// or without it (the driven coordinates' motion is prescribed).
bool force_moves_free_coordinate(const Model& model, int body, const std::vector<bool>& is_free);

}  // namespace gaitid::core
