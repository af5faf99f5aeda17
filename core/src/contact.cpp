#include "gaitid/core/contact.hpp"

#include <algorithm>
#include <cmath>

#include "gaitid/core/kinematics.hpp"

namespace gaitid::core {

double contact_damping_factor(ContactLaw law, double e, double n) {
  switch (law) {
    case ContactLaw::Source: return n * (1.0 / e - 1.0);
    case ContactLaw::HuntCrossley: return 1.5 * (1.0 - e);
    case ContactLaw::LankaraniNikravesh: return 0.75 * (1.0 - e * e);
    case ContactLaw::Flores: return 8.0 * (1.0 - e) / (5.0 * e);
  }
  return 0.0;
}

void evaluate_contact(const ContactSphere& sphere, const Workspace& ws, double floor_height, double belt_speed,
                      const ContactState& state, double z, ContactEval& out) {
  const ContactParams& p = sphere.params;
  const Vec2 c = point_position(ws, sphere.body, sphere.center);
  out.point = Vec2(c.x(), floor_height);
  out.depth = sphere.radius - (c.y() - floor_height);
  const Vec3& V = ws.V[static_cast<std::size_t>(sphere.body)];
  const Vec2 v_point = twist_at(V, out.point);  // material point of the body at the contact point
  out.depth_rate = -v_point.y();
  out.v_slip = v_point.x() - belt_speed;
  out.FN = out.FT = out.FT_stick = out.zdot = 0.0;
  if (out.depth <= 0.0) return;
  // Before the onset event is processed (the step that crosses the surface), use the current
  // penetration rate as the impact velocity: the force is continuous through delta = 0 either way.
  const double v_imp = state.active ? state.v_impact : std::max(std::abs(out.depth_rate), p.v_impact_min);
  const double D = contact_damping_factor(p.law, p.e, p.n);
  const double elastic = p.cN * std::pow(out.depth, p.n);
  out.FN = std::max(0.0, elastic * (1.0 + D * out.depth_rate / v_imp));
  if (!state.active) return;
  if (state.sliding) {
    out.FT = -p.mu_sl * out.FN * state.slide_sign;
    out.FT_stick = out.FT;
    return;
  }
  // Sticking: the deflection follows the slip; Eq. 3.4 of the source (Hunt-Crossley form).
  out.zdot = out.v_slip;
  const double az = std::abs(z);
  const double sgn = z > 0.0 ? 1.0 : (z < 0.0 ? -1.0 : 0.0);
  const double vref = std::max(state.vT_ref, p.vT_ref_min);
  out.FT_stick = -p.cT * std::pow(az, p.nT) * (sgn + 1.5 * (1.0 - p.eT) * out.zdot / vref);
  out.FT = out.FT_stick;
}

double contact_elastic_energy(const ContactSphere& sphere, double depth, double z, const ContactState& state) {
  const ContactParams& p = sphere.params;
  double U = 0.0;
  if (depth > 0.0) U += p.cN * std::pow(depth, p.n + 1.0) / (p.n + 1.0);
  if (state.active && !state.sliding) U += p.cT * std::pow(std::abs(z), p.nT + 1.0) / (p.nT + 1.0);
  return U;
}

}  // namespace gaitid::core
