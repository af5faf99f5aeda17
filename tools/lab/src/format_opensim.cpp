// Format opensim: an OpenSim trial (IK .mot, ID .sto, GRF .mot, optional .trc markers and .osim model).
#include <algorithm>
#include <cmath>
#include <limits>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "format_common.hpp"
#include "lab_util.hpp"
#include "gaitid/io/opensim.hpp"
#include "gaitid/io/osim.hpp"
#include "gaitid/lab/column_map.hpp"
#include "gaitid/lab/foot_geometry.hpp"
#include "gaitid/lab/stance_geometry.hpp"
#include "gaitid/lab/stance_windows.hpp"

namespace gaitid::lab {

namespace {
using namespace detail;
namespace fs = std::filesystem;
using core::gait::kCoordinateNames;

void defaults(TrialSpec& s) {
  auto& C = s.columns;
  // OpenSim gait10dof18musc: every coordinate is a rotation about +z or a translation of the
  // pelvis origin; ankle + = dorsiflexion, knee - = flexion, as the model's.
  C = {{"pelvis_tx", col("pelvis_tx")},  {"pelvis_ty", col("pelvis_ty")},      {"pelvis_rot", col("pelvis_tilt")},
       {"lumbar", col("lumbar_extension")}, {"hip_r", col("hip_flexion_r")},  {"knee_r", col("knee_angle_r")},
       {"ankle_r", col("ankle_angle_r")}, {"mtp_r", constant(0)},              {"hip_l", col("hip_flexion_l")},
       {"knee_l", col("knee_angle_l")},  {"ankle_l", col("ankle_angle_l")},    {"mtp_l", constant(0)}};
  s.moments = {{"r", col("ankle_angle_r_moment")}, {"l", col("ankle_angle_l_moment")}};
  s.grf = {{"r", col("ground_force_vy")}, {"l", col("1_ground_force_vy")}};
  s.grf_x = {{"r", col("ground_force_vx")}, {"l", col("1_ground_force_vx")}};
  s.cop_x = {{"r", col("ground_force_px")}, {"l", col("1_ground_force_px")}};
  s.markers = {{"heel_r", "R.Heel"}, {"met_r", "R.Toe.Lat+R.Toe.Med"}, {"toe_r", "R.Toe.Tip"},
               {"heel_l", "L.Heel"}, {"met_l", "L.Toe.Lat+L.Toe.Med"}, {"toe_l", "L.Toe.Tip"}};
  s.pelvis_reference = "origin";
}

/// Femur length at knee angle q (m): |tibia origin in the femur| from the knee's translation splines,
/// translation1 (x) resampled on translation2's (y) knots and both linear between those knots (the
/// first .osim reader's reading, kept so that the thigh length and the fits stay as they were).
double femur_length(const io::OsimLeg& leg, double q) {
  io::KnotFunction tx{leg.knee_ty.x, {}};
  for (double k : tx.x) tx.y.push_back(leg.knee_tx(k));
  return std::hypot(tx(q), leg.knee_ty(q));
}

std::vector<identify::Trial> load_opensim(const SpecContext& cx, TrialSpec s, TrialSummary* sum) {
  const bool force_events = s.events_from != "markers";  // events: markers works without a GRF file
  const std::string ik_path = must_file(cx, s, "coordinates"), id_path = must_file(cx, s, "moments"),
                    grf_path = force_events || s.files.count("grf") ? must_file(cx, s, "grf") : "";
  io::StorageData ik, id, grf;
  try {
    ik = io::read_storage(ik_path);
    id = io::read_storage(id_path);
    if (!grf_path.empty()) grf = io::read_storage(grf_path);
  } catch (const io::ReadError& e) {
    throw std::runtime_error(e.what());
  }
  std::vector<std::string> gaps;
  std::vector<std::string>* G = sum ? &sum->gaps : &gaps;
  identify::Trial full;
  full.name = s.name;
  full.provenance = "measured: " + ik_path + ", " + id_path + ", " + grf_path;
  full.time = ik.table.time;
  SeriesSource ik_src{&ik.table, ik.in_degrees, false};
  for (const auto& [c, m] : s.columns)
    full.coordinates[c] = read_series(cx, ik_src, m, "trial.columns." + c, coordinate_kind(c), s.max_gap_s, G);
  SeriesSource id_src{&id.table, id.in_degrees, false};
  for (const auto& [side, m] : s.moments)
    full.ankle_moment[side] = on_time(id.table.time, read_series(cx, id_src, m, "trial.moments." + side, SeriesKind::Moment, s.max_gap_s, G), full.time);
  SeriesSource grf_src{&grf.table, false, false};
  std::map<std::string, Windows> stance;
  for (const auto& [side, m] : s.grf) {
    if (grf_path.empty()) break;
    const auto fy = read_series(cx, grf_src, m, "trial.grf." + side, SeriesKind::Force, s.max_gap_s, G);
    stance[side] = complete_windows(io::detect_stance(grf.table.time, fy, s.events));
    full.grf_y[side] = on_time(grf.table.time, fy, full.time);
  }
  for (const auto& [side, m] : s.grf_x) {
    if (grf_path.empty()) break;
    if (!s.grf_x_given && grf.table.find(m.column) < 0) continue;  // the default column, absent from this file
    full.grf_x[side] = on_time(grf.table.time, read_series(cx, grf_src, m, "trial.grf_x." + side, SeriesKind::Force, s.max_gap_s, G), full.time);
  }
  for (const auto& [side, m] : s.cop_x) {
    if (grf_path.empty() || !s.grf.count(side)) break;
    if (!s.cop_x_given && grf.table.find(m.column) < 0) continue;
    // The plate's COP is 0 (or undefined) while the foot is unloaded: NaN there, as Trial documents.
    std::vector<double> p = read_series(cx, grf_src, m, "trial.cop_x." + side, SeriesKind::Length, s.max_gap_s, G);
    const std::vector<double> fy = read_series(cx, grf_src, s.grf.at(side), "trial.grf." + side, SeriesKind::Force, s.max_gap_s, nullptr);
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!(std::abs(fy[i]) > s.events.off_threshold)) p[i] = std::numeric_limits<double>::quiet_NaN();
    full.cop_x[side] = on_time(grf.table.time, p, full.time);
  }
  // Subject and segments.
  core::Anthropometry& a = full.subject;
  apply_subject(s, a);
  std::unique_ptr<io::OsimModel> osim;
  if (s.files.count("model")) {
    osim = std::make_unique<io::OsimModel>(io::read_osim(must_file(cx, s, "model")));
    if (!s.has_pelvis_offset) s.pelvis_origin_to_hip = {osim->r.hip_x, osim->r.hip_y};
    const double knee_r = median(full.coordinates["knee_r"]), knee_l = median(full.coordinates["knee_l"]);
    if (s.thigh_length <= 0) a.thigh_length = 0.5 * (femur_length(osim->r, knee_r) + femur_length(osim->l, knee_l));
    if (s.shank_length <= 0) a.shank_length = -0.5 * (osim->r.ankle_y + osim->l.ankle_y);
    if (sum)
      sum->facts.push_back({"model file", "hip joint at (" + fixed3(osim->r.hip_x) + ", " + fixed3(osim->r.hip_y) +
                                              ") m in the pelvis frame; femur at the median knee angle " +
                                              fixed3(femur_length(osim->r, knee_r)) + " / " + fixed3(femur_length(osim->l, knee_l)) +
                                              " m (r/l); tibia " + fixed3(-osim->r.ankle_y) + " m; body masses " +
                                              fmt(osim->total_mass) + " kg"});
  } else if (s.pelvis_reference == "origin" && !s.has_pelvis_offset) {
    cx.fail("trial.pelvis_origin_to_hip", "the pelvis columns give the OpenSim pelvis origin: give files.model or pelvis_origin_to_hip: [x, y]");
  }
  pelvis_to_hip(s, a, full.coordinates);
  for (double& y : full.coordinates["pelvis_ty"]) y -= s.floor_y;
  // Markers: foot geometry, belt speed.
  std::unique_ptr<io::TrcData> trc;
  if (s.files.count("markers")) {
    try {
      trc = std::make_unique<io::TrcData>(io::read_trc(must_file(cx, s, "markers")));
      for (const auto& g : io::fill_gaps(trc->table, s.max_gap_s))
        G->push_back(trc->table.source + ": " + g.column + ": " + std::to_string(g.count) + " samples " + fixed3(g.t_start) +
                     "-" + fixed3(g.t_end) + " s filled linearly");
    } catch (const io::ReadError& e) {
      throw std::runtime_error(cx.path + ": trial.files.markers: " + e.what());
    }
  }
  if (!force_events) {  // stance from the heel and toe markers instead of the force
    if (!trc) cx.fail("trial.events", "markers needs files.markers");
    auto xy = [&](const std::string& key) {
      const std::string label = s.markers.at(key);
      std::vector<core::Vec2> p(trc->table.rows(), core::Vec2::Zero());
      std::stringstream ss(label);
      int n = 0;
      for (std::string one; std::getline(ss, one, '+'); ++n) {
        if (!trc->table.has(one + ".x")) cx.fail("trial.markers." + key, "marker '" + one + "' is not in " + trc->table.source);
        const auto& x = trc->table[one + ".x"];
        const auto& y = trc->table[one + ".y"];
        for (std::size_t i = 0; i < p.size(); ++i) p[i] += core::Vec2(x[i], y[i] - s.floor_y);
      }
      for (auto& v : p) v /= n;
      return p;
    };
    for (const std::string side : {"r", "l"}) {
      double belt = kNaN;
      stance[side] = stance_from_markers(cx, s, trc->table.time, xy("heel_" + side), xy("toe_" + side), side, &belt);
      if (sum) sum->facts.push_back({"marker events " + side, fixed3(belt) + " m/s floor speed under the " + side_name(side) +
                                                               " foot (estimated from its low heel unless belt_speed gives a number)"});
    }
  }
  const std::string foot_from = !s.foot_from.empty() ? s.foot_from : (trc ? "markers" : "anthropometric");
  if (foot_from == "markers") {
    if (!trc) cx.fail("trial.foot", "from: markers needs files.markers");
    for (const std::string side : {"r", "l"}) {
      MarkerFoot f = foot_from_markers(cx, a, side, full.coordinates, full.time, *trc, s.markers, stance[side], s.floor_y,
                                            osim ? (side == "r" ? &osim->r : &osim->l) : nullptr, sum);
      (side == "r" ? a.foot_r : a.foot_l) = f.geometry;
      if (s.columns.at("mtp_" + side).from_markers) {
        if (f.mtp.empty()) cx.fail("trial.columns.mtp_" + side, "from: markers needs trial.markers.met_" + side);
        full.coordinates["mtp_" + side] = f.mtp;
      }
    }
  } else if (foot_from == "anthropometric") {
    a.foot_r = a.foot_l = anthropometric_foot(a.height);
  }
  for (const std::string side : {"r", "l"})
    if (s.columns.at("mtp_" + side).from_markers && foot_from != "markers")
      cx.fail("trial.columns.mtp_" + side, "from: markers needs trial.foot.from: markers");
  if (s.pelvis_height == "stance_foot" || s.pelvis_height == "stance_side") {
    std::map<std::string, std::vector<double>> f;
    for (const auto& [side, v] : full.grf_y) f[side] = v;
    pelvis_on_stance_foot(cx, a, full.coordinates, full.time, f, sum, s.pelvis_height == "stance_side" ? s.stance_side : "",
                          stance[s.stance_side]);
  }
  if (s.belt_mode == "auto" || (s.belt_mode == "none" && trc)) {
    if (!trc) cx.fail("trial.belt_speed", "auto needs files.markers (the stance heel marker's velocity); or give a number in m/s");
    const double v = belt_from_heel(*trc, s.markers.at("heel_" + s.stance_side), stance[s.stance_side]);
    if (!std::isfinite(v)) cx.fail("trial.belt_speed", "auto: no heel-marker samples inside a complete stance window");
    full.belt_speed.assign(full.time.size(), v);
    if (sum) sum->facts.push_back({"belt speed", fixed3(v) + " m/s (median heel-marker velocity over the middle half of the " +
                                                     side_name(s.stance_side) + " stance windows)"});
  } else if (s.belt_mode == "value") {
    full.belt_speed.assign(full.time.size(), s.belt_value);
    if (sum) sum->facts.push_back({"belt speed", fixed3(s.belt_value) + " m/s (config)"});
  }
  if (sum) {
    sum->files = {{"coordinates", ik_path}, {"moments", id_path}};
    if (!grf_path.empty()) sum->files.push_back({"grf", grf_path});
    if (trc) sum->files.push_back({"markers", trc->table.source});
    if (osim) sum->files.push_back({"model", osim->source});
    sum->facts.push_back({"sampling", "coordinates " + fmt(1.0 / ik.table.mean_dt()) + " Hz (" + std::to_string(ik.table.rows()) +
                                          " rows, " + fixed3(ik.table.time.front()) + "-" + fixed3(ik.table.time.back()) +
                                          " s), moments " + fmt(1.0 / id.table.mean_dt()) + " Hz, GRF " +
                                          (grf_path.empty() ? std::string("none") : fmt(1.0 / grf.table.mean_dt()) + " Hz") +
                                          (trc ? ", markers " + fmt(trc->data_rate) + " Hz (" + std::to_string(trc->markers.size()) + ")" : std::string())});
    sum->stance = stance;
    sum->stance_source = force_events ? "vertical GRF of " + grf_path + " (on " + fmt(s.events.on_threshold) + " N, off " +
                                            fmt(s.events.off_threshold) + " N)"
                                      : marker_events_text(s) + " of " + trc->table.source;
    describe_subject(a, sum);
  }
  return cut_windows(cx, s, full, select_windows(cx, s, stance[s.stance_side], force_events ? grf_path : trc->table.source + " (markers)"));
}

std::vector<identify::Trial> load(const SpecContext& cx, const TrialSpec& s, TrialSummary* sum) { return load_opensim(cx, s, sum); }
}  // namespace

TrialFormat opensim_format() {
  TrialFormat f;
  f.name = "opensim";
  f.description = "OpenSim IK coordinates, ID moments and GRF (.mot/.sto), markers (.trc) and model (.osim)";
  f.roles = {"coordinates", "moments", "grf", "markers", "model"};
  f.defaults = defaults;
  f.load = load;
  return f;
}

}  // namespace gaitid::lab
