#include "gaitid/lab/stance_windows.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "lab_util.hpp"

namespace gaitid::lab {

using namespace detail;
using core::gait::kCoordinateNames;

double belt_from_heel(const io::TrcData& trc, const std::string& label, const Windows& windows) {
  const auto& t = trc.table.time;
  const auto& x = trc.table[label + ".x"];
  std::vector<double> v;
  for (const auto& w : windows) {
    const double a = w[0] + 0.25 * (w[1] - w[0]), b = w[1] - 0.25 * (w[1] - w[0]);
    for (std::size_t i = 1; i + 1 < t.size(); ++i)
      if (t[i] >= a && t[i] <= b) v.push_back((x[i + 1] - x[i - 1]) / (t[i + 1] - t[i - 1]));
  }
  return median(v);
}

Windows complete_windows(const std::vector<io::StanceWindow>& w) {
  Windows out;
  for (const auto& s : w)
    if (s.complete()) out.push_back({s.start, s.end});
  return out;
}


/// The stance windows the spec selects among the stance side's complete windows.
Windows select_windows(const SpecContext& cx, const TrialSpec& s, const Windows& all,
                                          const std::string& source) {
  Windows out;
  if (s.has_window) {
    for (const auto& w : all)
      if (w[0] >= s.window[0] && w[0] <= s.window[1]) { out.push_back(w); break; }
    if (out.empty())
      cx.fail("trial.window", "no heel strike of the " + side_name(s.stance_side) + " foot in [" + fixed3(s.window[0]) + ", " +
                                  fixed3(s.window[1]) + "] s (" + source + " has complete stance windows " + windows_text(all) + ")");
    return out;
  }
  for (int k : s.strides) {
    if (k < 0 || k >= static_cast<int>(all.size()))
      cx.fail("trial.strides", "stride " + std::to_string(k) + " does not exist: " + source + " has " +
                                   std::to_string(all.size()) + " complete " + side_name(s.stance_side) +
                                   " stance windows (0.." + std::to_string(static_cast<int>(all.size()) - 1) + "): " + windows_text(all));
    out.push_back(all[static_cast<std::size_t>(k)]);
  }
  return out;
}

identify::Trial crop(const identify::Trial& full, double a, double b) {
  identify::Trial t = full;
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < full.time.size(); ++i)
    if (full.time[i] >= a - 1e-9 && full.time[i] <= b + 1e-9) keep.push_back(i);
  auto pick = [&](const std::vector<double>& v) {
    std::vector<double> o;
    o.reserve(keep.size());
    for (std::size_t i : keep) o.push_back(v[i]);
    return o;
  };
  t.time = pick(full.time);
  for (auto& [k, v] : t.coordinates) v = pick(full.coordinates.at(k));
  for (auto& [k, v] : t.ankle_moment) v = pick(full.ankle_moment.at(k));
  for (auto& [k, v] : t.grf_y) v = pick(full.grf_y.at(k));
  for (auto& [k, v] : t.grf_x) v = pick(full.grf_x.at(k));
  for (auto& [k, v] : t.cop_x) v = pick(full.cop_x.at(k));
  for (auto& [k, v] : t.cop_y) v = pick(full.cop_y.at(k));
  if (!full.belt_speed.empty()) t.belt_speed = pick(full.belt_speed);
  return t;
}

/// Trials for the selected windows: the stance window snapped to the trial's samples inside it.
std::vector<identify::Trial> cut_windows(const SpecContext& cx, const TrialSpec& s, const identify::Trial& full,
                                 const Windows& windows) {
  std::vector<identify::Trial> out;
  for (std::size_t k = 0; k < windows.size(); ++k) {
    const auto& w = windows[k];
    const double a = s.pad_s < 0 ? full.time.front() : std::max(full.time.front(), w[0] - s.pad_s);
    const double b = s.pad_s < 0 ? full.time.back() : std::min(full.time.back(), w[1] + s.pad_s);
    identify::Trial t = crop(full, a, b);
    t.stance_side = s.stance_side;
    t.stance_start = std::max(w[0], t.time.front());
    t.stance_end = std::min(w[1], t.time.back());
    if (windows.size() > 1 || s.strides.size() > 1) t.name = full.name + "_stride" + std::to_string(s.has_window ? 0 : s.strides[k]);
    try {
      t.validate();
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(cx.path + ": trial: " + e.what());
    }
    out.push_back(std::move(t));
  }
  return out;
}


// ---- formats -------------------------------------------------------------------------------
/// trial.events: markers. Complete stance windows of one foot from its heel and toe (or metatarsal)
/// marker trajectories (x forward, y up); the belt speed used (estimated from the low heel unless
/// trial.belt_speed gives a number) goes to *belt.
Windows stance_from_markers(const SpecContext& cx, const TrialSpec& s, const std::vector<double>& time,
                                                       const std::vector<core::Vec2>& heel, const std::vector<core::Vec2>& toe,
                                                       const std::string& side, double* belt) {
  std::vector<double> hx, hy, tx, ty;
  for (std::size_t i = 0; i < time.size(); ++i) {
    hx.push_back(heel[i].x()), hy.push_back(heel[i].y());
    tx.push_back(toe[i].x()), ty.push_back(toe[i].y());
  }
  try {
    return complete_windows(io::detect_stance_markers(time, hx, hy, tx, ty, s.marker_events, belt));
  } catch (const std::invalid_argument& e) {
    cx.fail("trial.events", "markers (" + side_name(side) + " foot): " + e.what());
  }
}

std::string marker_events_text(const TrialSpec& s) {
  return "heel and toe marker kinematics (low: within " + fmt(s.marker_events.heel_height * 1e3, 3) + " / " +
         fmt(s.marker_events.toe_height * 1e3, 3) + " mm of each marker's lowest height, moving with the floor within " +
         fmt(s.marker_events.speed_tolerance, 3) + " m/s)";
}

}  // namespace gaitid::lab
