#include "gaitid/core/contact.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <utility>

#include "gaitid/core/kinematics.hpp"

namespace gaitid::core {

namespace {
// x^n for x >= 0; the Hertzian n = 1.5 (every law's default) as x sqrt(x), a quarter of pow's cost.
inline double pow_nonneg(double x, double n) {
  if (n == 1.5) return x * std::sqrt(x);
  if (n == 0.5) return std::sqrt(x);
  if (n == 1.0) return x;
  if (n == 2.0) return x * x;
  return std::pow(x, n);
}
}  // namespace

double contact_damping_factor(ContactLaw law, double e, double n) {
  switch (law) {
    case ContactLaw::Source: return n * (1.0 / e - 1.0);
    case ContactLaw::HuntCrossley: return 1.5 * (1.0 - e);
    case ContactLaw::LankaraniNikravesh: return 0.75 * (1.0 - e * e);
    case ContactLaw::Flores: return 8.0 * (1.0 - e) / (5.0 * e);
    case ContactLaw::Restitution: {
      static std::mutex mutex;
      static std::map<std::pair<double, double>, double> cache;
      {
        std::lock_guard<std::mutex> lock(mutex);
        auto it = cache.find({e, n});
        if (it != cache.end()) return it->second;
      }
      double D = 0.0;
      if (e < 1.0) {
        double lo = 0.0, hi = 1.0;
        while (nondimensional_restitution(hi, n) > e && hi < 1e6) hi *= 2.0;
        for (int it = 0; it < 50; ++it) {
          const double mid = 0.5 * (lo + hi);
          (nondimensional_restitution(mid, n) > e ? lo : hi) = mid;
        }
        D = 0.5 * (lo + hi);
      }
      std::lock_guard<std::mutex> lock(mutex);
      cache[{e, n}] = D;
      return D;
    }
  }
  return 0.0;
}

double nondimensional_restitution(double D, double n) {
  // State (X, V); force f = max(0, X^n (1 + D V)). Ends when X < 0 or the force vanishes while
  // receding (after that no force acts and V stays constant until separation).
  auto acc = [&](double X, double V) { return X > 0.0 ? -std::max(0.0, std::pow(X, n) * (1.0 + D * V)) : 0.0; };
  double X = 0.0, V = 1.0;
  const double dt = 2e-3;
  for (int k = 0; k < 200000; ++k) {
    const double k1x = V, k1v = acc(X, V);
    const double k2x = V + 0.5 * dt * k1v, k2v = acc(X + 0.5 * dt * k1x, V + 0.5 * dt * k1v);
    const double k3x = V + 0.5 * dt * k2v, k3v = acc(X + 0.5 * dt * k2x, V + 0.5 * dt * k2v);
    const double k4x = V + dt * k3v, k4v = acc(X + dt * k3x, V + dt * k3v);
    const double Xn = X + dt / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double Vn = V + dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (Xn <= 0.0 && k > 0) {  // interpolate the crossing
      const double s = X / (X - Xn);
      return -(V + s * (Vn - V));
    }
    X = Xn;
    V = Vn;
    if (V < 0.0 && 1.0 + D * V <= 0.0) return -V;
  }
  return -V;
}

void evaluate_contact(const ContactSphere& sphere, double D, const Workspace& ws, double floor_height,
                      double belt_speed, const ContactState& state, double z, ContactEval& out) {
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
  const double elastic = p.cN * pow_nonneg(out.depth, p.n);
  out.FN = std::max(0.0, elastic * (1.0 + D * out.depth_rate / v_imp));
  if (!state.active) return;
  if (p.friction == FrictionLaw::Regularized) {
    const double v = out.v_slip, av = std::abs(v), vr = av / p.v_t;
    const double mu = std::min(vr, 1.0) * (p.mu_sl + 2.0 * (p.mu_st - p.mu_sl) / (1.0 + vr * vr)) + p.mu_v * av;
    out.FT = v > 0.0 ? -mu * out.FN : (v < 0.0 ? mu * out.FN : 0.0);
    out.FT_stick = out.FT;
    return;
  }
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
  out.FT_stick = -p.cT * pow_nonneg(az, p.nT) * (sgn + 1.5 * (1.0 - p.eT) * out.zdot / vref);
  out.FT = out.FT_stick;
}

double stick_force_dz(const ContactSphere& sphere, const ContactState& state, double z, double zdot) {
  const ContactParams& p = sphere.params;
  if (!state.active || state.sliding || p.friction == FrictionLaw::Regularized) return 0.0;  // regularized: F_T does not depend on z
  const double az = std::abs(z);
  const double vref = std::max(state.vT_ref, p.vT_ref_min);
  // F = -cT |z|^nT (sgn z + k zdot / vref)  =>  dF/dz = -cT nT |z|^(nT-1) (1 + sgn z k zdot / vref).
  if (az == 0.0) return p.nT == 1.0 ? -p.cT : 0.0;
  const double sgn = z > 0.0 ? 1.0 : -1.0;
  return -p.cT * p.nT * pow_nonneg(az, p.nT - 1.0) * (1.0 + sgn * 1.5 * (1.0 - p.eT) * zdot / vref);
}

double contact_elastic_energy(const ContactSphere& sphere, double depth, double z, const ContactState& state) {
  const ContactParams& p = sphere.params;
  double U = 0.0;
  if (depth > 0.0) U += p.cN * std::pow(depth, p.n + 1.0) / (p.n + 1.0);
  if (state.active && !state.sliding && p.friction == FrictionLaw::StickSlip) U += p.cT * std::pow(std::abs(z), p.nT + 1.0) / (p.nT + 1.0);
  return U;
}

}  // namespace gaitid::core
