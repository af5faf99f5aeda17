// Format gatk2d: GaitAnalysisToolKit's planar right-leg trial (rawdata.txt: markers and force plates).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "format_common.hpp"
#include "lab_util.hpp"
#include "gaitid/io/gatk2d.hpp"
#include "gaitid/lab/column_map.hpp"
#include "gaitid/lab/gatk2d_data.hpp"
#include "gaitid/lab/inverse_dynamics.hpp"
#include "gaitid/lab/markers.hpp"
#include "gaitid/lab/stance_geometry.hpp"
#include "gaitid/lab/stance_windows.hpp"

namespace gaitid::lab {

namespace {
using namespace detail;
namespace fs = std::filesystem;
using core::gait::kCoordinateNames;

void defaults(TrialSpec& s) {
  auto& C = s.columns;
  // GaitAnalysisToolKit's planar right-leg trial: the right leg, pelvis (hip marker) and trunk from
  // the markers; no left-leg or toe markers: held constant. The file has no joint moments.
  ColumnMap mk;
  mk.from_markers = true;
  C = {{"pelvis_tx", mk}, {"pelvis_ty", mk}, {"pelvis_rot", constant(0)}, {"lumbar", mk}, {"hip_r", mk}, {"knee_r", mk},
       {"ankle_r", mk}, {"mtp_r", constant(0)}, {"hip_l", constant(0)}, {"knee_l", constant(0)}, {"ankle_l", constant(0)},
       {"mtp_l", constant(0)}};
  ColumnMap id;
  id.from_inverse_dynamics = true;
  s.moments = {{"r", id}};
  s.grf = {{"r", col("FP2.ForY")}};
  s.markers = {{"hip_r", "RGTRO"}, {"knee_r", "RLEK"}, {"ankle_r", "RLM"}, {"heel_r", "RHEE"}, {"met_r", "RMT5"}, {"shoulders", "RSHO"}};
  s.pelvis_reference = "hip";
}

void check(const SpecContext& cx, const TrialSpec& s) {
  if (s.stance_side != "r") cx.fail("trial.stance_side", "gatk2d holds the right leg only: expected r");
  for (const auto& [c, m] : s.columns)
    if (!m.from_markers && !m.constant && !m.from_floor) cx.fail("trial.columns." + c, "gatk2d coordinates come from the markers ({from: markers}) or a constant ({constant: X})");
  for (const auto& [side, m] : s.moments)
    if (!m.from_inverse_dynamics) cx.fail("trial.moments." + side, "rawdata.txt has no joint moments: expected {from: inverse_dynamics}");
}

/// GaitAnalysisToolKit's rawdata.txt: markers -> the source's joint angles (gaitid/lab/markers.hpp), the
/// subject's segments and foot from the same markers, the right ankle moment from gaitid's planar
/// inverse dynamics with force plate 2 (the file has no moments), stance from FP2's vertical force or
/// from the heel and metatarsal markers.
std::vector<identify::Trial> load_gatk2d(const SpecContext& cx, TrialSpec s, TrialSummary* sum) {
  const std::string path = must_file(cx, s, "data");
  io::Table raw;
  try {
    raw = io::read_gatk2d(path);
  } catch (const io::ReadError& e) {
    throw std::runtime_error(e.what());
  }
  std::vector<std::string> gaps;
  std::vector<std::string>* G = sum ? &sum->gaps : &gaps;
  try {
    for (const auto& g : io::fill_gaps(raw, s.max_gap_s))
      G->push_back(raw.source + ": " + g.column + ": " + std::to_string(g.count) + " samples " + fixed3(g.t_start) + "-" +
                   fixed3(g.t_end) + " s filled linearly (bridging " + fixed3(g.span) + " s)");
  } catch (const io::ReadError& e) {
    cx.fail("trial.max_gap_s", std::string(e.what()) + " (gaps up to " + fmt(s.max_gap_s) + " s are filled)");
  }
  // Markers (floor at y = 0) and the roles the config gives them.
  SagittalMarkers m;
  m.time = raw.time;
  MarkerRoles roles;
  auto role = [&](const std::string& key) -> std::string {
    auto it = s.markers.find(key);
    if (it == s.markers.end()) return "";
    std::stringstream ss(it->second);
    for (std::string one; std::getline(ss, one, '+');) {
      if (m.points.count(one)) continue;
      if (!add_gatk2d_marker(raw, one, s.floor_y, m))
        cx.fail("trial.markers." + key, "marker '" + one + "' is not in " + path + " (the file has: " + gatk2d_marker_names(raw) + ")");
    }
    return it->second;
  };
  roles.right = {role("hip_r"), role("knee_r"), role("ankle_r"), role("heel_r"), role("met_r"), role("toe_r")};
  roles.shoulders = role("shoulders");
  for (const auto& [k, r] : {std::pair<const char*, const std::string*>{"hip_r", &roles.right.hip}, {"knee_r", &roles.right.knee},
                             {"ankle_r", &roles.right.ankle}, {"heel_r", &roles.right.heel}})
    if (r->empty()) cx.fail(std::string("trial.markers.") + k, "missing: gatk2d needs the hip, knee, ankle and heel markers");
  if (roles.right.metatarsal.empty() && roles.right.toe_tip.empty())
    cx.fail("trial.markers.met_r", "missing: gatk2d needs a metatarsal (met_r) or toe-tip (toe_r) marker");
  // Subject: segments and foot from the markers; without a height, H from the leg (Winter's 0.245 H
  // thigh, 0.246 H shank), used only for what the markers cannot give (the toes).
  double H = s.height;
  const double thigh_m = mean_distance(m, roles.right.hip, roles.right.knee),
               shank_m = mean_distance(m, roles.right.knee, roles.right.ankle);
  if (!(H > 0)) H = height_from_leg(m, roles.right.hip, roles.right.knee, roles.right.ankle);
  const AnthropometryReport rep = anthropometry_from_markers(m, roles, s.mass, H);
  identify::Trial full;
  full.name = s.name;
  full.provenance = "measured: " + path + " (ankle moment: gaitid inverse dynamics)";
  full.time = raw.time;
  full.subject = rep.anthropometry;
  core::Anthropometry& a = full.subject;
  TrialSpec sub = s;
  sub.height = H;
  apply_subject(sub, a);
  // Angles with the model's offsets, then the kinematics smoothed as inverse dynamics uses them.
  const MarkerAngles ang = joint_angles(m, roles, AngleOptions::for_model(a));
  identify::Trial kin = full;
  for (const auto& [c, map] : s.columns) {
    if (!map.from_markers) continue;
    auto it = ang.coordinates.find(c);
    if (it == ang.coordinates.end())
      cx.fail("trial.columns." + c, "the markers named in trial.markers do not give " + c + ": give {constant: X}");
    kin.coordinates[c] = it->second;
  }
  const int fy_col = raw.find(s.grf.at("r").column);
  if (fy_col < 0) {
    std::string have;
    for (const auto& n : raw.names) have += (have.empty() ? "" : ", ") + n;
    cx.fail("trial.grf.r", "column '" + s.grf.at("r").column + "' is not in " + path + " (the file has: " + have + ")");
  }
  const std::string plate = s.grf.at("r").column.substr(0, s.grf.at("r").column.find('.'));
  for (const char* c : {".ForX", ".MomZ"})
    if (!raw.has(plate + c)) cx.fail("trial.grf.r", "inverse dynamics needs " + plate + c + " beside " + s.grf.at("r").column + " in " + path);
  const Gatk2dPlate fp = gatk2d_plate(raw, plate, s.floor_y);  // the COP on the floor (lab y = floor_y)
  const auto& fx = fp.fx;
  const auto& fy = fp.fy;
  const auto& cop = fp.cop_x;
  kin.grf_x["r"] = fx, kin.grf_y["r"] = fy, kin.cop_x["r"] = cop;
  const core::Model model = core::build_gait_model(a, core::ContactParams{}, core::ContactParams{});
  InverseDynamicsOptions io_opt;  // 6 Hz by default, as the toolkit's own analysis of this file
  io_opt.cutoff_hz = io_opt.grf_cutoff_hz = s.smoothing_hz;
  InverseDynamicsResult id;
  try {
    id = inverse_dynamics(model, kin, io_opt);
  } catch (const std::invalid_argument& e) {
    cx.fail("trial", std::string("inverse dynamics of ") + path + ": " + e.what());
  }
  for (const auto& [c, map] : s.columns) {
    if (map.from_markers) {
      full.coordinates[c] = id.q.at(c);
      for (double v : full.coordinates[c])
        if (!std::isfinite(v)) cx.fail("trial.columns." + c, "the smoothed marker angle is not finite everywhere in " + path);
    } else {
      full.coordinates[c].assign(full.time.size(), map.value);
    }
  }
  for (const std::string side : {"r", "l"})
    if (s.columns.at("mtp_" + side).from_floor) mtp_from_floor(a, full.coordinates, full.time.size(), side, sum);
  full.ankle_moment["r"] = id.tau.at("ankle_r");
  full.grf_y["r"] = fy;
  full.grf_x["r"] = fx;
  full.cop_x["r"] = cop;
  // Stance windows, belt speed.
  std::vector<core::Vec2> heel = m.trajectory(roles.right.heel),
                          toe = m.trajectory(!roles.right.toe_tip.empty() ? roles.right.toe_tip : roles.right.metatarsal);
  std::map<std::string, Windows> stance;
  double belt = kNaN;
  if (s.events_from == "markers") {
    stance["r"] = stance_from_markers(cx, s, full.time, heel, toe, "r", &belt);
  } else {
    stance["r"] = complete_windows(io::detect_stance(full.time, fy, s.events));
  }
  if (s.belt_mode == "value") {
    belt = s.belt_value;
  } else if (s.belt_mode == "auto" || s.belt_mode == "none") {
    std::vector<double> v;
    for (const auto& w : stance["r"]) {
      const double lo = w[0] + 0.25 * (w[1] - w[0]), hi = w[1] - 0.25 * (w[1] - w[0]);
      for (std::size_t i = 1; i + 1 < full.time.size(); ++i)
        if (full.time[i] >= lo && full.time[i] <= hi)
          v.push_back((heel[i + 1].x() - heel[i - 1].x()) / (full.time[i + 1] - full.time[i - 1]));
    }
    belt = median(v);
    if (!std::isfinite(belt)) cx.fail("trial.belt_speed", "auto: no heel-marker samples inside a complete stance window");
  }
  full.belt_speed.assign(full.time.size(), belt);
  if (sum) {
    sum->files = {{"data", path}};
    sum->facts.push_back({"sampling", fmt(1.0 / raw.mean_dt()) + " Hz (" + std::to_string(raw.rows()) + " rows, " +
                                          fixed3(raw.time.front()) + "-" + fixed3(raw.time.back()) + " s), markers and " + plate});
    sum->facts.push_back({"belt speed", fixed3(belt) + (s.belt_mode == "value" ? " m/s (config)"
                                                                               : " m/s (median heel-marker velocity over the middle half of the right stance windows)")});
    std::string src;
    for (const auto& [k, v] : rep.source) src += (src.empty() ? "" : "; ") + k + ": " + v;
    sum->facts.push_back({"segment sources", src});
    sum->facts.push_back({"segment lengths (markers)", "thigh " + fixed3(thigh_m) + " m (" + roles.right.hip + "-" + roles.right.knee +
                                                           "), shank " + fixed3(shank_m) + " m (" + roles.right.knee + "-" +
                                                           roles.right.ankle + ")" +
                                                           (s.height > 0 ? "" : "; height estimated from them: " + fixed3(H) + " m")});
    double lo = 1e300, hi = -1e300;
    for (std::size_t i = 0; i < full.time.size(); ++i)
      for (const auto& w : stance["r"])
        if (full.time[i] >= w[0] && full.time[i] <= w[1]) lo = std::min(lo, full.ankle_moment["r"][i]), hi = std::max(hi, full.ankle_moment["r"][i]);
    if (lo <= hi)
      sum->facts.push_back({"ankle moment r", "gaitid planar inverse dynamics (" + fmt(io_opt.cutoff_hz) + " Hz smoothing of the marker angles and " +
                                                  plate + "): " + fmt(lo, 4) + " to " + fmt(hi, 4) + " N.m over stance (+ dorsiflexing)"});
    sum->stance = stance;
    sum->stance_source = s.events_from == "markers" ? marker_events_text(s) + " of " + path
                                                    : "vertical force " + s.grf.at("r").column + " of " + path + " (on " +
                                                          fmt(s.events.on_threshold) + " N, off " + fmt(s.events.off_threshold) + " N)";
    for (const auto& [c, map] : s.columns)
      if (map.constant && c.size() > 2 && c.compare(c.size() - 2, 2, "_l") == 0) {
        sum->notes.push_back("the file has no left-leg markers: the left leg's coordinates are held constant (its spheres are not examined)");
        break;
      }
    sum->notes.push_back("coordinates: the source's marker angles (eqs. 4.1-4.6) smoothed at " + fmt(io_opt.cutoff_hz) +
                         " Hz; pelvis rotation " + (s.columns.at("pelvis_rot").constant ? "held at " + fmt(s.columns.at("pelvis_rot").value / kDeg) + " deg" : "from markers"));
    describe_subject(a, sum);
  }
  return cut_windows(cx, s, full, select_windows(cx, s, stance["r"], s.events_from == "markers" ? path + " (markers)" : path));
}

std::vector<identify::Trial> load(const SpecContext& cx, const TrialSpec& s, TrialSummary* sum) { return load_gatk2d(cx, s, sum); }
}  // namespace

TrialFormat gatk2d_format() {
  TrialFormat f;
  f.name = "gatk2d";
  f.description = "GaitAnalysisToolKit's 2-D inverse-dynamics input (markers and force plates, no moments)";
  f.roles = {"data"};
  f.defaults = defaults;
  f.check = check;
  f.load = load;
  return f;
}

}  // namespace gaitid::lab
