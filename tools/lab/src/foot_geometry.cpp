#include "gaitid/lab/foot_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "gaitid/core/kinematics.hpp"
#include "gaitid/core/workspace.hpp"
#include "gaitid/lab/column_map.hpp"
#include "lab_util.hpp"

namespace gaitid::lab {

using namespace detail;
using core::gait::kCoordinateNames;

/// Heel, metatarsal-head and toe-tip markers expressed in the foot frame of the model driven by the
/// coordinates; each marker's place in the foot frame is its median over the samples in which that
/// foot stands (the foot is rigid; skin and IK errors matter most where it touches the floor). The
/// source's rule "radius = the lowest height the marker reaches" is applied to the marker as the
/// model carries it (the median point replayed through the driven coordinates), so that each sphere
/// centred on its marker just touches the floor at its lowest: the raw marker's lowest height is
/// reported beside it. The metatarsal angle is the angle of the metatarsal -> toe-tip marker line in
/// the foot frame (the source's psi = epsilon - gamma, eq. 4.4) less its median over the foot-flat
/// part of stance (the middle half), so the toes are at rest while the foot is flat; the toe sphere sits
/// toe_length ahead of the metatarsal joint on the metatarsal sphere's sole line (core/gait_model.hpp)
/// and the toe radius is the toe-tip marker's lowest height (the source's rule). Without a metatarsal
/// marker the metatarsal joint comes from the model file and no angle is measured. A label may join
/// markers with '+' (their mean).
MarkerFoot foot_from_markers(const SpecContext& cx, const core::Anthropometry& a, const std::string& side,
                                  const std::map<std::string, std::vector<double>>& C, const std::vector<double>& time,
                                  const io::TrcData& trc, const std::map<std::string, std::string>& labels,
                                  const Windows& stance, double floor_y, const io::OsimLeg* leg,
                                  TrialSummary* sum) {
  auto marker = [&](const std::string& role) {
    std::vector<core::Vec2> xy(time.size(), core::Vec2::Zero());
    const std::string key = "trial.markers." + role + "_" + side;
    const std::string label = labels.at(role + "_" + side);
    std::stringstream ss(label);
    std::string one;
    int n = 0;
    while (std::getline(ss, one, '+')) {
      if (std::find(trc.markers.begin(), trc.markers.end(), one) == trc.markers.end()) {
        std::string have;
        for (const auto& m : trc.markers) have += (have.empty() ? "" : ", ") + m;
        cx.fail(key, "marker '" + one + "' is not in " + trc.table.source + " (the file has: " + have + ")");
      }
      const auto x = on_time(trc.table.time, trc.table[one + ".x"], time), y = on_time(trc.table.time, trc.table[one + ".y"], time);
      for (std::size_t i = 0; i < time.size(); ++i) xy[i] += core::Vec2(x[i], y[i] - floor_y);
      ++n;
    }
    for (auto& v : xy) v /= n;
    return xy;
  };
  const bool has_met = labels.count("met_" + side) > 0;
  const auto heel = marker("heel"), toe = marker("toe");
  const auto met = has_met ? marker("met") : toe;
  const core::Model model = kinematic_model(a);
  core::Workspace ws(model);
  const int foot = model.body("foot_" + side);
  auto in_window = [&](double t, double from, double to) {
    if (stance.empty()) return true;
    for (const auto& w : stance)
      if (t >= w[0] + from * (w[1] - w[0]) && t <= w[0] + to * (w[1] - w[0])) return true;
    return false;
  };
  // Foot frame per sample: origin (ankle) and unit x (along the sole) in the world.
  const std::size_t N = time.size();
  std::vector<core::Vec2> origin(N), ex(N);
  for (std::size_t i = 0; i < N; ++i) {
    core::forward_kinematics(model, ws, q_at(C, i));
    origin[i] = core::point_position(ws, foot, core::Vec2::Zero());
    ex[i] = core::point_position(ws, foot, core::Vec2(1, 0)) - origin[i];
  }
  auto in_foot = [&](const core::Vec2& w, std::size_t i) {
    const core::Vec2 d = w - origin[i], ey(-ex[i].y(), ex[i].x());
    return core::Vec2(d.dot(ex[i]), d.dot(ey));
  };
  auto to_world_y = [&](const core::Vec2& pF, std::size_t i) {
    const core::Vec2 ey(-ex[i].y(), ex[i].x());
    return origin[i].y() + pF.x() * ex[i].y() + pF.y() * ey.y();
  };
  std::vector<double> hx, hy, mx, my, tx, ty, flat_angle;
  double h_min = 1e9, t_min = 1e9, m_min = 1e9;
  for (std::size_t i = 0; i < N; ++i) {
    if (!heel[i].allFinite() || !toe[i].allFinite() || !met[i].allFinite()) continue;
    h_min = std::min(h_min, heel[i].y());
    t_min = std::min(t_min, toe[i].y());
    m_min = std::min(m_min, met[i].y());
    if (!in_window(time[i], 0.0, 1.0)) continue;
    const core::Vec2 h = in_foot(heel[i], i), m = in_foot(met[i], i), t = in_foot(toe[i], i);
    hx.push_back(h.x()); hy.push_back(h.y());
    mx.push_back(m.x()); my.push_back(m.y());
    tx.push_back(t.x()); ty.push_back(t.y());
    if (in_window(time[i], 0.25, 0.75)) flat_angle.push_back(std::atan2(t.y() - m.y(), t.x() - m.x()));
  }
  if (hx.empty()) cx.fail("trial.markers", "the " + side_name(side) + " foot markers have no valid sample in " + trc.table.source);
  const core::Vec2 hF(median(hx), median(hy)), tF(median(tx), median(ty)), mF(median(mx), median(my));
  // The lowest height of each marker as the model carries it (median point in the foot frame).
  double h_rep = 1e9, m_rep = 1e9, t_rep = 1e9;
  for (std::size_t i = 0; i < N; ++i) {
    h_rep = std::min(h_rep, to_world_y(hF, i));
    m_rep = std::min(m_rep, to_world_y(mF, i));
    t_rep = std::min(t_rep, to_world_y(tF, i));
  }
  MarkerFoot out;
  core::FootGeometry& g = out.geometry;
  g.heel_radius = std::max(h_rep, 0.005);
  g.toe_radius = std::max(t_min, 0.005);
  g.heel = hF - core::Vec2(0, g.heel_radius);
  core::Vec2 mtp_joint;  // the metatarsal sphere's centre and the toes' pivot
  if (has_met) {
    g.metatarsal_radius = std::max(m_rep, 0.005);
    mtp_joint = mF;
    const double rest = median(flat_angle);
    out.mtp.assign(N, 0.0);
    for (std::size_t i = 0; i < N; ++i) {
      if (!toe[i].allFinite() || !met[i].allFinite()) continue;
      const core::Vec2 m = in_foot(met[i], i), t = in_foot(toe[i], i);
      out.mtp[i] = std::remainder(std::atan2(t.y() - m.y(), t.x() - m.x()) - rest, 2 * M_PI);
    }
  } else {
    if (!leg) cx.fail("trial.markers.met_" + side, "no metatarsal marker and no files.model to place the metatarsal joint");
    mtp_joint = core::Vec2(leg->mtp_x, leg->mtp_y);
    g.metatarsal_radius = std::max(mtp_joint.y() - (tF.y() - g.toe_radius), 0.005);
  }
  g.metatarsal = mtp_joint - core::Vec2(0, g.metatarsal_radius);
  g.toe_length = tF.x() - mtp_joint.x();
  if (sum) {
    sum->facts.push_back({"foot_" + side,
                          "markers in the foot frame (median over " + std::to_string(hx.size()) +
                              " stance samples), lowest height of the raw marker / of the marker as the model carries it: heel " +
                              labels.at("heel_" + side) + " (" + fixed3(hF.x()) + ", " + fixed3(hF.y()) + ") " + fixed3(h_min) +
                              " / " + fixed3(h_rep) + " m; metatarsal " +
                              (has_met ? labels.at("met_" + side) : std::string("joint of the model file")) + " (" +
                              fixed3(mtp_joint.x()) + ", " + fixed3(mtp_joint.y()) + ")" +
                              (has_met ? " " + fixed3(m_min) + " / " + fixed3(m_rep) + " m" : std::string()) + "; toe tip " +
                              labels.at("toe_" + side) + " (" + fixed3(tF.x()) + ", " + fixed3(tF.y()) + ") " + fixed3(t_min) +
                              " / " + fixed3(t_rep) + " m"});
    if (!out.mtp.empty()) {
      double lo = 1e9, hi = -1e9;
      for (std::size_t i = 0; i < N; ++i)
        if (in_window(time[i], 0.0, 1.0)) { lo = std::min(lo, out.mtp[i]); hi = std::max(hi, out.mtp[i]); }
      sum->facts.push_back({"mtp_" + side, "metatarsal angle from the " + labels.at("met_" + side) + " -> " + labels.at("toe_" + side) +
                                               " line in the foot frame, 0 at its mid-stance median: " + fmt(lo / kDeg, 3) + " to " +
                                               fmt(hi / kDeg, 3) + " deg over stance"});
    }
    if (g.toe_length <= 0.0) sum->notes.push_back("foot_" + side + ": the toe marker lies behind the metatarsal joint; toe length clamped to 0.01 m");
  }
  if (g.toe_length <= 0.0) g.toe_length = 0.01;
  return out;
}


core::FootGeometry anthropometric_foot(double H) {
  core::FootGeometry g;
  const double L = 0.152 * H, sole = -0.039 * H;
  g.heel = core::Vec2(-0.19 * L, sole);
  g.metatarsal = core::Vec2(0.54 * L, sole);
  g.toe_length = 0.27 * L;
  return g;  // radii: the defaults (heel 0.02, metatarsal 0.015, toe 0.01 m)
}

}  // namespace gaitid::lab
