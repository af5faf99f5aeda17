// Format moore2015: Moore, Hnat and van den Bogert 2015 (treadmill, data CSV + event CSV, no foot markers).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "format_common.hpp"
#include "lab_util.hpp"
#include "gaitid/io/moore2015.hpp"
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
  // Moore et al. 2015: hip and knee flexion +, ankle plantarflexion + with the foot segment's
  // -90 deg offset: model ankle = -(value) - 90 deg. No pelvis, trunk or toe angles: held at 0.
  // The pelvis follows the measured whole-body centre of mass.
  C = {{"pelvis_tx", col("COM_x")}, {"pelvis_ty", col("COM_y")}, {"pelvis_rot", constant(0)}, {"lumbar", constant(0)},
       {"hip_r", col("RightHipFlexionAngle")}, {"knee_r", col("RightKneeFlexionAngle", -1)},
       {"ankle_r", col("RightAnklePlantarFlexionAngle", -1, -90 * kDeg)}, {"mtp_r", constant(0)},
       {"hip_l", col("LeftHipFlexionAngle")}, {"knee_l", col("LeftKneeFlexionAngle", -1)},
       {"ankle_l", col("LeftAnklePlantarFlexionAngle", -1, -90 * kDeg)}, {"mtp_l", constant(0)}};
  // + = plantarflexing moment on the foot in the file; the trial's convention is + dorsiflexing.
  s.moments = {{"r", col("RightAnklePlantarFlexionMoment", -1)}, {"l", col("LeftAnklePlantarFlexionMoment", -1)}};
  s.grf = {{"r", col("RightGRF_y")}, {"l", col("LeftGRF_y")}};
  s.grf_x = {{"r", col("RightGRF_x")}, {"l", col("LeftGRF_x")}};
  s.pelvis_reference = "com";
  s.belt_mode = "column";
}

void check(const SpecContext& cx, const TrialSpec& s) {
  if (s.events_from == "markers") cx.fail("trial.events", "markers: moore2015 has no foot markers (its strides come from the event file)");
}

std::vector<identify::Trial> load_moore(const SpecContext& cx, TrialSpec s, TrialSummary* sum) {
  const std::string data_path = must_file(cx, s, "data"), ev_path = must_file(cx, s, "events");
  io::Table tab;
  io::Moore2015Events ev;
  try {
    tab = io::read_moore2015(data_path, 100.0);
    ev = io::read_moore2015_events(ev_path);
  } catch (const io::ReadError& e) {
    throw std::runtime_error(e.what());
  }
  std::vector<std::string> gaps;
  std::vector<std::string>* G = sum ? &sum->gaps : &gaps;
  if (sum)
    for (const auto& n : ev.notes) sum->notes.push_back(n);
  identify::Trial full;
  full.name = s.name;
  full.provenance = "measured: " + data_path + ", " + ev_path;
  full.time = tab.time;
  SeriesSource src{&tab, false, true};
  for (const auto& [c, m] : s.columns)
    full.coordinates[c] = read_series(cx, src, m, "trial.columns." + c, coordinate_kind(c), s.max_gap_s, G);
  for (const auto& [side, m] : s.moments)
    full.ankle_moment[side] = read_series(cx, src, m, "trial.moments." + side, SeriesKind::Moment, s.max_gap_s, G);
  std::map<std::string, Windows> from_force;
  for (const auto& [side, m] : s.grf) {
    full.grf_y[side] = read_series(cx, src, m, "trial.grf." + side, SeriesKind::Force, s.max_gap_s, G);
    from_force[side] = complete_windows(io::detect_stance(full.time, full.grf_y[side], s.events));
  }
  for (const auto& [side, m] : s.grf_x)
    if (s.grf_x_given || tab.find(m.column) >= 0)  // the default column only where the file has it
      full.grf_x[side] = read_series(cx, src, m, "trial.grf_x." + side, SeriesKind::Force, s.max_gap_s, G);
  // The centre of pressure only where the config names its columns (RightCOP_x, LeftCOP_x; the lab's
  // frame, m): the fits do not use it, gaitid_moment_timing's inverse dynamics does.
  if (s.cop_x_given)
    for (const auto& [side, m] : s.cop_x)
      full.cop_x[side] = read_series(cx, src, m, "trial.cop_x." + side, SeriesKind::Length, s.max_gap_s, G);
  core::Anthropometry& a = full.subject;
  apply_subject(s, a);
  a.foot_r = a.foot_l = anthropometric_foot(a.height);
  if (s.foot_from == "markers") cx.fail("trial.foot", "moore2015 has no foot markers: use anthropometric or explicit values");
  pelvis_to_hip(s, a, full.coordinates);
  for (double& y : full.coordinates["pelvis_ty"]) y -= s.floor_y;
  // Stance windows from the event file: heel strike to the next toe off of the same foot.
  std::map<std::string, Windows> stance;
  for (const std::string side : {"r", "l"}) {
    const auto& hs = side == "r" ? ev.rhs : ev.lhs;
    const auto& to = side == "r" ? ev.rto : ev.lto;
    for (std::size_t k = 0; k < hs.size(); ++k) {
      auto it = std::upper_bound(to.begin(), to.end(), hs[k]);
      if (it == to.end()) continue;
      if (k + 1 < hs.size() && *it > hs[k + 1]) continue;  // a toe off is missing for this stride
      if (hs[k] < full.time.front() || *it > full.time.back()) continue;
      stance[side].push_back({hs[k], *it});
    }
  }
  if (s.pelvis_tilt == "double_support") pelvis_tilt_double_support(cx, a, full.coordinates, full.time, full.grf_y, sum);
  if (s.foot_flat == "mid_stance") foot_flat_mid_stance(a, full.coordinates, full.time, stance, sum);
  for (const std::string side : {"r", "l"})
    if (s.columns.at("mtp_" + side).from_floor) mtp_from_floor(a, full.coordinates, full.time.size(), side, sum);
  if (s.pelvis_height == "stance_foot" || s.pelvis_height == "stance_side")
    pelvis_on_stance_foot(cx, a, full.coordinates, full.time, full.grf_y, sum, s.pelvis_height == "stance_side" ? s.stance_side : "",
                          stance[s.stance_side]);
  for (const std::string side : {"r", "l"})
    if (s.columns.at("mtp_" + side).from_floor) mtp_from_floor(a, full.coordinates, full.time.size(), side, nullptr);
  if (s.belt_mode == "column" || s.belt_mode == "none") {
    ColumnMap m = s.belt_mode == "column" && !s.belt_column.column.empty()
                      ? s.belt_column
                      : col(s.stance_side == "r" ? "RightBeltSpeed" : "LeftBeltSpeed", -1);
    full.belt_speed = read_series(cx, src, m, "trial.belt_speed", SeriesKind::Speed, s.max_gap_s, G);
  } else if (s.belt_mode == "value") {
    full.belt_speed.assign(full.time.size(), s.belt_value);
  } else {
    cx.fail("trial.belt_speed", "auto needs heel markers, which moore2015 lacks; give {column: RightBeltSpeed, sign: -1} or a number");
  }
  if (sum) {
    sum->files = {{"data", data_path}, {"events", ev_path}};
    sum->facts.push_back({"sampling", "resampled to 100 Hz (" + std::to_string(tab.rows()) + " rows, " + fixed3(tab.time.front()) +
                                          "-" + fixed3(tab.time.back()) + " s)"});
    double vmean = 0;
    for (double v : full.belt_speed) vmean += v;
    sum->facts.push_back({"belt speed", fixed3(vmean / static_cast<double>(full.belt_speed.size())) + " m/s mean (" +
                                            side_name(s.stance_side) + " belt column)"});
    sum->stance = stance;
    sum->stance_source = "event file " + ev_path;
    for (const std::string side : {"r", "l"})
      sum->facts.push_back({"force windows " + side, std::to_string(from_force[side].size()) +
                                                         " complete stance windows from the vertical GRF (" +
                                                         fmt(s.events.on_threshold) + " N)"});
    sum->notes.push_back("no markers: segment lengths and foot geometry from anthropometric ratios of the height");
    sum->notes.push_back("pelvis position from the measured whole-body centre of mass minus the model's own offset");
    describe_subject(a, sum);
  }
  return cut_windows(cx, s, full, select_windows(cx, s, stance[s.stance_side], ev_path));
}

std::vector<identify::Trial> load(const SpecContext& cx, const TrialSpec& s, TrialSummary* sum) { return load_moore(cx, s, sum); }
}  // namespace

TrialFormat moore2015_format() {
  TrialFormat f;
  f.name = "moore2015";
  f.description = "Moore et al. 2015 treadmill data (mocap CSV resampled to 100 Hz) and gait events";
  f.roles = {"data", "events"};
  f.defaults = defaults;
  f.check = check;
  f.load = load;
  return f;
}

}  // namespace gaitid::lab
