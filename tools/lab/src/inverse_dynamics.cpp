#include "gaitid/lab/inverse_dynamics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "gaitid/core/dynamics.hpp"
#include "gaitid/core/kinematics.hpp"
#include "gaitid/core/workspace.hpp"
#include "gaitid/lab/smoothing.hpp"

namespace gaitid::lab {

using identify::Trial;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::vector<double>& field(const Trial& t, const std::map<std::string, std::vector<double>>& m,
                                 const std::string& name, const std::string& side) {
  auto it = m.find(side);
  if (it == m.end())
    throw std::invalid_argument("inverse dynamics: trial '" + t.name + "': " + name + "." + side +
                                " is missing (grf_y." + side + " is given, so the GRF needs grf_x and cop_x too)");
  if (it->second.size() != t.time.size())
    throw std::invalid_argument("inverse dynamics: trial '" + t.name + "': " + name + "." + side + " has " +
                                std::to_string(it->second.size()) + " samples, time has " +
                                std::to_string(t.time.size()));
  return it->second;
}
}  // namespace

InverseDynamicsResult inverse_dynamics(const core::Model& model, const Trial& trial,
                                       const InverseDynamicsOptions& opt) {
  const std::size_t n = trial.time.size();
  if (n < 4)
    throw std::invalid_argument("inverse dynamics: trial '" + trial.name + "': expected at least 4 samples, found " +
                                std::to_string(n));
  for (const auto& [name, v] : trial.coordinates) {
    (void)model.coordinate(name);  // throws listing the model's coordinates
    if (v.size() != n)
      throw std::invalid_argument("inverse dynamics: trial '" + trial.name + "': coordinates." + name + " has " +
                                  std::to_string(v.size()) + " samples, time has " + std::to_string(n));
  }
  InverseDynamicsResult r;
  r.time = trial.time;
  const int nq = model.nq();
  for (int j = 0; j < nq; ++j) {
    const std::string& name = model.bodies[static_cast<std::size_t>(j)].coordinate;
    auto it = trial.coordinates.find(name);
    if (it == trial.coordinates.end()) {
      r.held_at_zero.push_back(name);
      r.q[name].assign(n, 0.0), r.qd[name].assign(n, 0.0), r.qdd[name].assign(n, 0.0);
      continue;
    }
    SmoothedSeries s = smooth_series(trial.time, it->second, opt.cutoff_hz);
    r.q[name] = std::move(s.x), r.qd[name] = std::move(s.xd), r.qdd[name] = std::move(s.xdd);
  }
  // Ground reaction per side as a spatial force about the world origin: (M_z, F_x, F_y).
  std::vector<std::string> sides;
  for (const std::string side : {"r", "l"}) {
    if (!trial.grf_y.count(side)) continue;
    const auto& fy = field(trial, trial.grf_y, "grf_y", side);
    const auto& fx = field(trial, trial.grf_x, "grf_x", side);
    const auto& cx = field(trial, trial.cop_x, "cop_x", side);
    const std::vector<double>* cy = trial.cop_y.count(side) ? &field(trial, trial.cop_y, "cop_y", side) : nullptr;
    std::vector<double> Fx(n), Fy(n), Mz(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (!(std::abs(fy[i]) >= opt.load_threshold)) {  // unloaded (or NaN force): no contact
        Fx[i] = Fy[i] = Mz[i] = 0.0;
        continue;
      }
      const double px = cx[i], py = cy ? (*cy)[i] : model.floor_height;
      Fx[i] = fx[i], Fy[i] = fy[i];
      Mz[i] = px * fy[i] - py * fx[i];  // NaN COP under load stays NaN and marks the sample
    }
    if (opt.grf_cutoff_hz > 0.0) {
      Fx = smooth_series(trial.time, Fx, opt.grf_cutoff_hz).x;
      Fy = smooth_series(trial.time, Fy, opt.grf_cutoff_hz).x;
      Mz = smooth_series(trial.time, Mz, opt.grf_cutoff_hz).x;
    }
    r.grf_fx[side] = std::move(Fx), r.grf_fy[side] = std::move(Fy), r.grf_mz[side] = std::move(Mz);
    r.grf_on_toes[side].assign(n, false);
    sides.push_back(side);
  }
  for (int j = 0; j < nq; ++j) r.tau[model.bodies[static_cast<std::size_t>(j)].coordinate].assign(n, kNaN);
  core::Workspace ws(model);
  Eigen::VectorXd q(nq), qd(nq), qdd(nq);
  for (std::size_t i = 0; i < n; ++i) {
    bool ok = true;
    for (int j = 0; j < nq; ++j) {
      const std::string& name = model.bodies[static_cast<std::size_t>(j)].coordinate;
      q(j) = r.q[name][i], qd(j) = r.qd[name][i], qdd(j) = r.qdd[name][i];
      ok = ok && std::isfinite(q(j)) && std::isfinite(qd(j)) && std::isfinite(qdd(j));
    }
    if (!ok) continue;
    core::forward_kinematics(model, ws, q, qd);
    core::clear_external_forces(ws);
    for (const std::string& side : sides) {
      const double Fx = r.grf_fx[side][i], Fy = r.grf_fy[side][i], Mz = r.grf_mz[side][i];
      if (!(std::isfinite(Fx) && std::isfinite(Fy) && std::isfinite(Mz))) ok = false;
      const int foot = model.body("foot_" + side), toes = model.body("toes_" + side);
      int body = foot;
      if (std::abs(Fy) >= opt.load_threshold) {
        // The force acts on the toes when its line meets the floor ahead of the metatarsal joint.
        const core::Vec2 cop(Mz / Fy + model.floor_height * Fx / Fy, model.floor_height);
        const core::Vec2 met = core::point_position(ws, toes, core::Vec2::Zero());
        const double th = ws.theta[static_cast<std::size_t>(foot)];
        const core::Vec2 along(std::cos(th), std::sin(th));
        if ((cop - met).dot(along) > 0.0) body = toes;
      }
      r.grf_on_toes[side][i] = body == toes;
      ws.f_ext[static_cast<std::size_t>(body)] += core::Vec3(Mz, Fx, Fy);
    }
    if (!ok) continue;
    const Eigen::VectorXd& tau = core::inverse_dynamics(model, ws, qdd);
    for (int j = 0; j < nq; ++j) r.tau[model.bodies[static_cast<std::size_t>(j)].coordinate][i] = tau(j);
  }
  return r;
}

Agreement agreement(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> t(a.size());
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i);
  return agreement(t, a, b, -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
}

Agreement agreement(const std::vector<double>& time, const std::vector<double>& a, const std::vector<double>& b,
                    double t0, double t1) {
  if (a.size() != b.size() || a.size() != time.size())
    throw std::invalid_argument("agreement: series of " + std::to_string(a.size()) + " and " + std::to_string(b.size()) +
                                " samples for " + std::to_string(time.size()) + " times");
  Agreement g;
  double sa = 0, sb = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (time[i] >= t0 && time[i] <= t1 && std::isfinite(a[i]) && std::isfinite(b[i])) sa += a[i], sb += b[i], ++g.samples;
  if (g.samples == 0) {
    g.rmse = g.correlation = kNaN;
    return g;
  }
  g.mean_a = sa / static_cast<double>(g.samples), g.mean_b = sb / static_cast<double>(g.samples);
  double se = 0, saa = 0, sbb = 0, sab = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!(time[i] >= t0 && time[i] <= t1 && std::isfinite(a[i]) && std::isfinite(b[i]))) continue;
    const double da = a[i] - g.mean_a, db = b[i] - g.mean_b;
    se += (a[i] - b[i]) * (a[i] - b[i]);
    saa += da * da, sbb += db * db, sab += da * db;
  }
  g.rmse = std::sqrt(se / static_cast<double>(g.samples));
  g.correlation = (saa > 0 && sbb > 0) ? sab / std::sqrt(saa * sbb) : kNaN;
  return g;
}

}  // namespace gaitid::lab
