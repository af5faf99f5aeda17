#pragma once
/// \file contact.hpp
/// Sphere-plane foot contact: Hunt-Crossley type normal force with the impact velocity captured at
/// onset, and friction that sticks (an elastic tangential deflection z) inside the friction cone and
/// slides with Coulomb's law outside it. The floor may move along x (treadmill belt).
#include "gaitid/core/model.hpp"
#include "gaitid/core/workspace.hpp"

namespace gaitid::core {

/// Discrete state of one contact, changed only at integrator events.
struct ContactState {
  bool active = false;       ///< in contact since an onset event (impact velocity captured)
  bool sliding = false;      ///< outside the friction cone
  double slide_sign = 1.0;   ///< direction of slip while sliding (+1: sphere moves +x relative to belt)
  double v_impact = 0.0;     ///< |penetration rate| at onset (m/s)
  double vT_ref = 0.0;       ///< tangential reference velocity for the damping term (m/s)
};

/// Kinematics and forces of one contact at the current state.
struct ContactEval {
  Vec2 point = Vec2::Zero();  ///< contact point on the floor, world (m)
  double depth = 0.0;         ///< penetration delta (m), > 0 in contact
  double depth_rate = 0.0;    ///< d delta / dt (m/s), > 0 while compressing
  double v_slip = 0.0;        ///< tangential velocity of the sphere's material point relative to the belt (m/s)
  double FN = 0.0;            ///< normal force on the sphere (N), >= 0
  double FT = 0.0;            ///< tangential force on the sphere (N), along +x
  double FT_stick = 0.0;      ///< the sticking force that the deflection would give (N)
  double zdot = 0.0;          ///< rate of the tangential deflection state (m/s)
};

/// Damping factor D of the normal law: F_N = c delta^n (1 + D delta_dot / v_impact).
/// For ContactLaw::Restitution it is found by bisection on the nondimensional impact
/// X'' = -X^n (1 + D X'), X(0) = 0, X'(0) = 1 (whose rebound speed depends on D and n only),
/// memoised per (e, n); the closed forms of the other laws are only approximately e.
double contact_damping_factor(ContactLaw law, double e, double n);

/// Rebound speed ratio of the nondimensional impact above for a given D (RK4, force clamped >= 0).
double nondimensional_restitution(double D, double n);

/// Evaluate one sphere with damping factor D. `ws` must hold forward_kinematics(q, qd).
/// `z` is its tangential deflection.
void evaluate_contact(const ContactSphere& sphere, double D, const Workspace& ws, double floor_height,
                      double belt_speed, const ContactState& state, double z, ContactEval& out);

/// Derivative of the sticking tangential force with respect to the deflection, dF_T/dz (N/m), at
/// deflection z and deflection rate zdot (= the slip velocity); 0 unless the contact sticks. F_T
/// depends on z only through this term, so it is the exact z column of the force Jacobian.
double stick_force_dz(const ContactSphere& sphere, const ContactState& state, double z, double zdot);

/// Elastic energy stored in the sphere (normal + tangential), J.
double contact_elastic_energy(const ContactSphere& sphere, double depth, double z, const ContactState& state);

}  // namespace gaitid::core
