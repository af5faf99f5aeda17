#include "gaitid/lab/replay.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

#include "gaitid/core/kinematics.hpp"
#include "gaitid/core/time_function.hpp"
#include "gaitid/core/workspace.hpp"

namespace gaitid::lab {

using identify::Trial;

using core::gait::kCoordinateNames;
using core::gait::kNumCoords;

ReplayResult replay(const Trial& trial, const ReplayOptions& o) {
  trial.validate();
  if (!(o.dt > 0)) throw std::invalid_argument("replay: dt must be > 0");
  std::vector<std::unique_ptr<core::CubicSpline>> q_fn;
  for (int j = 0; j < kNumCoords; ++j)
    q_fn.push_back(std::make_unique<core::CubicSpline>(trial.time, trial.coordinate(kCoordinateNames[static_cast<std::size_t>(j)])));
  std::unique_ptr<core::CubicSpline> belt;
  if (!trial.belt_speed.empty()) belt = std::make_unique<core::CubicSpline>(trial.time, trial.belt_speed);
  std::vector<ReplayWindow> windows = o.windows;
  if (windows.empty()) windows.push_back({trial.stance_side, trial.stance_start, trial.stance_end});
  for (const auto& w : windows) {
    if (w.side != "r" && w.side != "l") throw std::invalid_argument("replay: window side must be r or l, found '" + w.side + "'");
    if (!(w.end > w.start) || w.start < trial.time.front() - 1e-9 || w.end > trial.time.back() + 1e-9)
      throw std::invalid_argument("replay: window [" + std::to_string(w.start) + ", " + std::to_string(w.end) +
                                  "] s lies outside the trial's time [" + std::to_string(trial.time.front()) + ", " +
                                  std::to_string(trial.time.back()) + "] s");
  }
  core::Model model = core::build_gait_model(trial.subject, {}, {}, 22.5);
  model.floor_height = o.floor_height;
  core::Workspace ws(model);
  const std::size_t ns = model.contacts.size();
  ReplayResult res;
  for (const auto& c : model.contacts) res.spheres.push_back({c.name, -1e300, 0.0});
  struct WState {
    std::vector<bool> in_contact;
    std::vector<double> slip;  // per sphere, since the current contact began (m)
    double max_pen = -1e300, max_slide = 0, touching = 0;
    int deepest = -1, slider = -1;
    long samples = 0;
  };
  std::vector<WState> ws_state(windows.size());
  for (auto& s : ws_state) {
    s.in_contact.assign(ns, false);
    s.slip.assign(ns, 0.0);
  }
  Eigen::VectorXd q(kNumCoords), qd(kNumCoords);
  const double t0 = trial.time.front(), t1 = trial.time.back();
  const long n = static_cast<long>(std::floor((t1 - t0) / o.dt + 1e-9));
  std::vector<double> depth(ns), slip_rate(ns);
  for (long k = 0; k <= n; ++k) {
    const double t = t0 + static_cast<double>(k) * o.dt;
    for (int j = 0; j < kNumCoords; ++j) {
      const core::TimeSample s = q_fn[static_cast<std::size_t>(j)]->eval(t);
      q(j) = s.x;
      qd(j) = s.xd;
    }
    core::forward_kinematics(model, ws, q, qd);
    const double vb = belt ? belt->value(t) : 0.0;
    for (std::size_t c = 0; c < ns; ++c) {
      const auto& sph = model.contacts[c];
      const core::Vec2 centre = core::point_position(ws, sph.body, sph.center);
      const core::Vec2 bottom = centre - core::Vec2(0.0, sph.radius);
      depth[c] = model.floor_height - bottom.y();
      // Velocity of the sphere's material point now at its lowest point: what a friction element sees.
      slip_rate[c] = core::twist_at(ws.V[static_cast<std::size_t>(sph.body)], bottom).x() - vb;
      if (depth[c] > res.spheres[c].max_penetration_mm * 1e-3) {
        res.spheres[c].max_penetration_mm = depth[c] * 1e3;
        res.spheres[c].t_max_penetration = t;
      }
    }
    for (std::size_t w = 0; w < windows.size(); ++w) {
      const auto& win = windows[w];
      WState& st = ws_state[w];
      if (t < win.start - 1e-12 || t > win.end + 1e-12) continue;
      ++st.samples;
      const std::size_t first = win.side == "r" ? core::gait::kHeelR : core::gait::kHeelL;
      bool any = false;
      for (std::size_t c = first; c < first + 3; ++c) {
        if (depth[c] > st.max_pen) { st.max_pen = depth[c]; st.deepest = static_cast<int>(c); }
        if (depth[c] > 0.0) {
          any = true;
          // Trapezoid-free rectangle rule at dt: the slip accumulates while the sphere stays in contact.
          if (st.in_contact[c]) st.slip[c] += slip_rate[c] * o.dt;
          else st.slip[c] = 0.0;
          st.in_contact[c] = true;
          if (std::abs(st.slip[c]) > st.max_slide) { st.max_slide = std::abs(st.slip[c]); st.slider = static_cast<int>(c); }
        } else {
          st.in_contact[c] = false;
        }
      }
      if (any) st.touching += 1;
    }
  }
  res.max_penetration_mm = -1e300;
  for (std::size_t w = 0; w < windows.size(); ++w) {
    const WState& st = ws_state[w];
    WindowReplay r;
    r.window = windows[w];
    r.max_penetration_mm = st.max_pen * 1e3;
    r.deepest_sphere = st.deepest >= 0 ? model.contacts[static_cast<std::size_t>(st.deepest)].name : "";
    r.max_slide_mm = st.max_slide * 1e3;
    r.sliding_sphere = st.slider >= 0 ? model.contacts[static_cast<std::size_t>(st.slider)].name : "";
    r.contact_fraction = st.samples > 0 ? st.touching / static_cast<double>(st.samples) : 0.0;
    res.max_penetration_mm = std::max(res.max_penetration_mm, r.max_penetration_mm);
    res.max_slide_mm = std::max(res.max_slide_mm, r.max_slide_mm);
    res.windows.push_back(r);
  }
  return res;
}

}  // namespace gaitid::lab
