#include "trial_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <tuple>

#include "gaitid/core/gait_model.hpp"
#include "gaitid/identify/parameters.hpp"
#include "gaitid/lab/column_map.hpp"
#include "gaitid/lab/trial_formats.hpp"

namespace gaitid::config {

using core::gait::kCoordinateNames;
using lab::ColumnMap;
using lab::expand_path;
using lab::SeriesKind;
using lab::TrialSpec;

namespace {
constexpr double kDeg = M_PI / 180.0;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

SeriesKind coordinate_kind(const std::string& c) { return lab::coordinate_kind(c); }

ColumnMap parse_column(const YamlReader& cx, const YAML::Node& n, const std::string& key, SeriesKind kind, const std::string& format = "") {
  ColumnMap m;
  if (n.IsScalar()) {
    m.column = n.Scalar();
    return m;
  }
  cx.keys(n, key, {"column", "sign", "offset_deg", "offset", "unit", "constant", "from"});
  if (n["from"] && (format == "gatk2d" || format == "c3d")) {
    const bool moment = kind == SeriesKind::Moment;
    const std::string want = moment ? "inverse_dynamics" : "markers";
    const std::string from = cx.str(n["from"], key + ".from");
    const bool mtp = key == "trial.columns.mtp_r" || key == "trial.columns.mtp_l";
    if (mtp && from == "floor" && n.size() == 1) {
      m.from_floor = true;
      return m;
    }
    if (from != want || kind == SeriesKind::Force || kind == SeriesKind::Speed)
      cx.fail(key + ".from", "expected " + want + " (" + format + ": angles from the markers, the ankle moment from gaitid's inverse dynamics), found '" + from + "'");
    if (n.size() != 1) cx.fail(key, "from: " + from + " takes no other keys");
    (moment ? m.from_inverse_dynamics : m.from_markers) = true;
    return m;
  }
  if (n["from"]) {
    const bool mtp = key == "trial.columns.mtp_r" || key == "trial.columns.mtp_l";
    if (!mtp) cx.fail(key + ".from", "only the metatarsal angles (mtp_r, mtp_l) can come from the foot markers or the floor");
    const std::string from = cx.str(n["from"], key + ".from");
    if (from != "markers" && from != "floor") cx.fail(key + ".from", "expected markers or floor, found '" + from + "'");
    if (n.size() != 1) cx.fail(key, "from: " + from + " takes no other keys");
    (from == "markers" ? m.from_markers : m.from_floor) = true;
    return m;
  }
  if (n["column"]) m.column = cx.str(n["column"], key + ".column");
  if (n["sign"]) m.sign = cx.num(n["sign"], key + ".sign");
  if (m.sign != 1.0 && m.sign != -1.0) cx.fail(key + ".sign", "expected 1 or -1, found " + fmt(m.sign));
  if (n["unit"]) m.unit = cx.str(n["unit"], key + ".unit");
  const std::set<std::string> units = kind == SeriesKind::Angle ? std::set<std::string>{"deg", "rad"}
                                      : kind == SeriesKind::Length ? std::set<std::string>{"m", "mm"}
                                      : kind == SeriesKind::Force  ? std::set<std::string>{"N"}
                                      : kind == SeriesKind::Moment ? std::set<std::string>{"N.m", "N*m", "Nm"}
                                                             : std::set<std::string>{"m/s"};
  if (!m.unit.empty() && !units.count(m.unit)) {
    std::string all;
    for (const auto& u : units) all += (all.empty() ? "" : ", ") + u;
    cx.fail(key + ".unit", "expected " + all + ", found '" + m.unit + "'");
  }
  if (n["offset_deg"]) {
    if (kind != SeriesKind::Angle) cx.fail(key + ".offset_deg", "only angles take offset_deg; use offset (SI)");
    m.offset = cx.num(n["offset_deg"], key + ".offset_deg") * kDeg;
  }
  if (n["offset"]) m.offset = cx.num(n["offset"], key + ".offset");
  if (n["constant"]) {
    m.constant = true;
    m.value = cx.num(n["constant"], key + ".constant") * (kind == SeriesKind::Angle && m.unit != "rad" ? kDeg : 1.0);
    if (n["column"]) cx.fail(key, "give either column or constant, not both");
  } else if (m.column.empty()) {
    cx.fail(key, "expected column: NAME or constant: VALUE");
  }
  return m;
}


}  // namespace

TrialSpec parse_trial_spec(const YAML::Node& T, const std::string& config_path, const std::string& config_dir) {
  YamlReader cx{config_path, {}};
  TrialSpec s;
  s.config_path = config_path;
  s.config_dir = config_dir;
  const std::vector<std::string> top{"format", "name", "file", "files", "subject", "stance_side", "stance", "strides",
                                     "window", "pad_s", "belt_speed", "floor_y", "pelvis_reference", "pelvis_origin_to_hip",
                                     "pelvis_height", "pelvis_tilt", "foot_flat", "columns", "moments", "grf", "grf_x", "cop_x", "markers", "foot", "events", "max_gap_s",
                                     "strict", "lab_frame", "plates", "standing", "smoothing_hz"};
  cx.keys(T, "trial", top);
  if (T["format"]) s.format = cx.str(T["format"], "trial.format");
  if (T["strict"]) s.strict = cx.flag(T["strict"], "trial.strict");
  for (const char* k : {"lab_frame", "plates", "standing"})
    if (T[k] && s.format != "c3d") cx.fail(std::string("trial.") + k, "only for format c3d");
  if (T["smoothing_hz"] && s.format != "c3d" && s.format != "gatk2d") cx.fail("trial.smoothing_hz", "only for formats c3d and gatk2d (angles from markers)");
  const std::vector<std::string> formats = lab::trial_format_names();
  const lab::TrialFormat* format = lab::find_trial_format(s.format);
  if (!format) {
    std::string list;
    for (std::size_t i = 0; i < formats.size(); ++i) list += (i == 0 ? "" : i + 1 == formats.size() ? " or " : ", ") + formats[i];
    cx.fail("trial.format", "expected " + list + ", found '" + s.format + "' (did you mean '" + identify::closest_name(s.format, formats) + "'?)");
  }
  s.name = T["name"] ? cx.str(T["name"], "trial.name") : (s.format == "gaitid_csv" ? "trial" : s.format);
  if (T["stance_side"]) s.stance_side = cx.str(T["stance_side"], "trial.stance_side");
  if (s.stance_side != "r" && s.stance_side != "l") cx.fail("trial.stance_side", "expected r or l, found '" + s.stance_side + "'");
  if (s.format == "gaitid_csv") {
    for (const char* k : {"subject", "stance", "strides", "window", "pad_s", "belt_speed", "floor_y", "pelvis_reference",
                          "pelvis_origin_to_hip", "pelvis_height", "pelvis_tilt", "foot_flat", "foot_flat", "columns", "moments", "grf", "grf_x", "cop_x", "markers", "foot", "events", "max_gap_s"})
      if (T[k]) cx.fail(std::string("trial.") + k, "only for lab formats (opensim, moore2015, gatk2d); a gaitid CSV trial carries its own");
    if (T["file"]) s.csv_files.push_back(expand_path(cx.str(T["file"], "trial.file"), config_dir));
    if (T["files"]) {
      if (!T["files"].IsSequence()) cx.fail("trial.files", "expected a list of gaitid CSV files");
      for (std::size_t i = 0; i < T["files"].size(); ++i)
        s.csv_files.push_back(expand_path(cx.str(T["files"][i], "trial.files"), config_dir));
    }
    return s;
  }
  if (T["file"]) cx.fail("trial.file", "format " + s.format + " names its files under trial.files: {role: path}");
  if (format->defaults) format->defaults(s);
  if (!T["files"] || !T["files"].IsMap()) cx.fail("trial.files", "expected a mapping of roles to paths for format " + s.format);
  cx.keys(T["files"], "trial.files", format->roles);
  for (const auto& kv : T["files"])
    s.files[kv.first.as<std::string>()] = expand_path(cx.str(kv.second, "trial.files." + kv.first.as<std::string>()), config_dir);
  if (!T["subject"]) cx.fail("trial.subject", "expected {mass: kg, height: m}" + std::string(s.format == "gatk2d" ? " (gatk2d: height optional)" : ""));
  cx.keys(T["subject"], "trial.subject", {"mass", "height", "thigh_length", "shank_length", "hat_length"});
  for (auto [k, v] : {std::pair<const char*, double*>{"mass", &s.mass}, {"height", &s.height}, {"thigh_length", &s.thigh_length},
                      {"shank_length", &s.shank_length}, {"hat_length", &s.hat_length}})
    if (T["subject"][k]) *v = cx.num(T["subject"][k], std::string("trial.subject.") + k);
  const bool mass_from_standing = s.format == "c3d" && !T["subject"]["mass"] && T["standing"];
  if (!(s.mass > 0) && !mass_from_standing)
    cx.fail("trial.subject.mass", "expected a mass > 0 kg" + std::string(s.format == "c3d" ? " (or trial.standing: [t0, t1], quiet standing on the plates)" : ""));
  const bool height_estimated = (s.format == "gatk2d" || s.format == "c3d") && !T["subject"]["height"];  // from the leg markers
  if (!height_estimated && !(s.height > 0.5 && s.height < 2.6)) cx.fail("trial.subject.height", "expected a height in metres (0.5-2.6), found " + fmt(s.height));
  if (T["stance"] && T["strides"]) cx.fail("trial.stance", "give stance: N or strides: [...], not both");
  if (T["stance"]) s.strides = {static_cast<int>(cx.num(T["stance"], "trial.stance"))};
  if (T["strides"]) {
    if (!T["strides"].IsSequence() || T["strides"].size() == 0) cx.fail("trial.strides", "expected a non-empty list of stride indices");
    s.strides.clear();
    for (std::size_t i = 0; i < T["strides"].size(); ++i) s.strides.push_back(static_cast<int>(cx.num(T["strides"][i], "trial.strides")));
  }
  if (T["window"]) {
    s.has_window = true;
    s.window = cx.pair(T["window"], "trial.window");
    if (!(s.window[1] > s.window[0])) cx.fail("trial.window", "expected [t0, t1] with t1 > t0");
    if (T["stance"] || T["strides"]) cx.fail("trial.window", "give window or stance/strides, not both");
  }
  if (T["pad_s"]) s.pad_s = T["pad_s"].IsScalar() && T["pad_s"].Scalar() == "all" ? -1.0 : cx.num(T["pad_s"], "trial.pad_s");
  if (T["belt_speed"]) {
    const YAML::Node& B = T["belt_speed"];
    if (B.IsScalar() && B.Scalar() == "auto") s.belt_mode = "auto";
    else if (B.IsScalar()) { s.belt_mode = "value"; s.belt_value = cx.num(B, "trial.belt_speed"); }
    else { s.belt_mode = "column"; s.belt_column = parse_column(cx, B, "trial.belt_speed", SeriesKind::Speed); }
    if (s.belt_mode == "column" && s.format != "moore2015") cx.fail("trial.belt_speed", "a belt-speed column exists only in moore2015 data");
  }
  if (T["floor_y"]) s.floor_y = cx.num(T["floor_y"], "trial.floor_y"), s.has_floor_y = true;
  if (T["lab_frame"]) {
    cx.keys(T["lab_frame"], "trial.lab_frame", {"forward", "up"});
    const std::set<std::string> axes{"auto", "+x", "-x", "+y", "-y", "+z", "-z"};
    for (auto [k, v] : {std::pair<const char*, std::string*>{"forward", &s.c3d_forward}, {"up", &s.c3d_up}}) {
      if (!T["lab_frame"][k]) continue;
      *v = cx.str(T["lab_frame"][k], std::string("trial.lab_frame.") + k);
      if (!axes.count(*v)) cx.fail(std::string("trial.lab_frame.") + k, "expected auto, +x, -x, +y, -y, +z or -z, found '" + *v + "'");
    }
    if (s.c3d_forward != "auto" && s.c3d_up != "auto" && s.c3d_forward.substr(1) == s.c3d_up.substr(1))
      cx.fail("trial.lab_frame", "forward and up lie along the same axis (" + s.c3d_forward + ", " + s.c3d_up + ")");
  }
  if (T["plates"] && !(T["plates"].IsScalar() && T["plates"].Scalar() == "auto")) {
    if (!T["plates"].IsMap()) cx.fail("trial.plates", "expected auto or {r: [plate numbers], l: [...]}");
    cx.keys(T["plates"], "trial.plates", {"r", "l"});
    for (const auto& kv : T["plates"]) {
      const std::string side = kv.first.as<std::string>(), key = "trial.plates." + side;
      std::vector<int> v;
      if (kv.second.IsSequence())
        for (std::size_t i = 0; i < kv.second.size(); ++i) v.push_back(static_cast<int>(cx.num(kv.second[i], key)));
      else
        v.push_back(static_cast<int>(cx.num(kv.second, key)));
      for (int p : v)
        if (p < 1) cx.fail(key, "expected plate numbers from 1, found " + std::to_string(p));
      s.c3d_plates[side] = v;
    }
  }
  if (T["standing"]) {
    s.has_standing = true;
    s.standing = cx.pair(T["standing"], "trial.standing");
    if (!(s.standing[1] > s.standing[0])) cx.fail("trial.standing", "expected [t0, t1] with t1 > t0 (s)");
  }
  if (T["smoothing_hz"]) s.smoothing_hz = cx.num(T["smoothing_hz"], "trial.smoothing_hz");
  if (T["pelvis_reference"]) {
    s.pelvis_reference = cx.str(T["pelvis_reference"], "trial.pelvis_reference");
    if (s.pelvis_reference != "origin" && s.pelvis_reference != "hip" && s.pelvis_reference != "com")
      cx.fail("trial.pelvis_reference", "expected origin, hip or com, found '" + s.pelvis_reference + "'");
  }
  if (T["pelvis_height"]) {
    s.pelvis_height = cx.str(T["pelvis_height"], "trial.pelvis_height");
    if (s.pelvis_height != "measured" && s.pelvis_height != "stance_foot" && s.pelvis_height != "stance_side")
      cx.fail("trial.pelvis_height", "expected measured, stance_foot or stance_side, found '" + s.pelvis_height + "'");
  }
  if (T["pelvis_tilt"]) {
    s.pelvis_tilt = cx.str(T["pelvis_tilt"], "trial.pelvis_tilt");
    if (s.pelvis_tilt != "measured" && s.pelvis_tilt != "double_support")
      cx.fail("trial.pelvis_tilt", "expected measured or double_support, found '" + s.pelvis_tilt + "'");
    if (s.pelvis_tilt == "double_support" && s.format != "moore2015")
      cx.fail("trial.pelvis_tilt", "double_support is for formats without a measured pelvis angle (moore2015)");
  }
  if (T["foot_flat"]) {
    s.foot_flat = cx.str(T["foot_flat"], "trial.foot_flat");
    if (s.foot_flat != "measured" && s.foot_flat != "mid_stance")
      cx.fail("trial.foot_flat", "expected measured or mid_stance, found '" + s.foot_flat + "'");
    if (s.foot_flat == "mid_stance" && s.format != "moore2015")
      cx.fail("trial.foot_flat", "mid_stance is for formats whose ankle angle is not measured in the model's foot frame (moore2015)");
  }
  if (T["pelvis_origin_to_hip"]) {
    s.has_pelvis_offset = true;
    s.pelvis_origin_to_hip = cx.pair(T["pelvis_origin_to_hip"], "trial.pelvis_origin_to_hip");
  }
  if (T["columns"]) {
    std::vector<std::string> names(kCoordinateNames.begin(), kCoordinateNames.end());
    cx.keys(T["columns"], "trial.columns", names);
    for (const auto& kv : T["columns"]) {
      const std::string c = kv.first.as<std::string>();
      s.columns[c] = parse_column(cx, kv.second, "trial.columns." + c, coordinate_kind(c), s.format);
    }
  }
  for (const auto& [key, target, kind] : {std::tuple<const char*, std::map<std::string, ColumnMap>*, SeriesKind>{"moments", &s.moments, SeriesKind::Moment},
                                          {"grf", &s.grf, SeriesKind::Force}, {"grf_x", &s.grf_x, SeriesKind::Force},
                                          {"cop_x", &s.cop_x, SeriesKind::Length}}) {
    if (!T[key]) continue;
    if (std::string(key) == "grf_x") s.grf_x_given = true;
    if (std::string(key) == "cop_x") s.cop_x_given = true;
    cx.keys(T[key], std::string("trial.") + key, {"r", "l"});
    for (const auto& kv : T[key]) {
      const std::string side = kv.first.as<std::string>();
      (*target)[side] = parse_column(cx, kv.second, std::string("trial.") + key + "." + side, kind, s.format);
    }
  }
  if (T["markers"] && s.format == "c3d") {
    cx.keys(T["markers"], "trial.markers", {"hip_r", "knee_r", "ankle_r", "heel_r", "met_r", "toe_r", "hip_l", "knee_l", "ankle_l",
                                            "heel_l", "met_l", "toe_l", "shoulders"});
    s.markers.clear();
    for (const auto& kv : T["markers"]) s.markers[kv.first.as<std::string>()] = cx.str(kv.second, "trial.markers." + kv.first.as<std::string>());
  } else if (T["markers"] && s.format == "gatk2d") {
    cx.keys(T["markers"], "trial.markers", {"hip_r", "knee_r", "ankle_r", "heel_r", "met_r", "toe_r", "shoulders"});
    for (const auto& kv : T["markers"]) s.markers[kv.first.as<std::string>()] = cx.str(kv.second, "trial.markers." + kv.first.as<std::string>());
  } else if (T["markers"]) {
    if (s.format != "opensim") cx.fail("trial.markers", "format " + s.format + " has no marker file");
    cx.keys(T["markers"], "trial.markers", {"heel_r", "met_r", "toe_r", "heel_l", "met_l", "toe_l"});
    s.markers.clear();
    for (const auto& kv : T["markers"]) s.markers[kv.first.as<std::string>()] = cx.str(kv.second, "trial.markers." + kv.first.as<std::string>());
    for (const char* k : {"heel_r", "toe_r", "heel_l", "toe_l"})
      if (!s.markers.count(k)) cx.fail(std::string("trial.markers.") + k, "missing (heel and toe-tip markers of both feet are needed; met_* is optional)");
  }
  if (T["foot"]) {
    cx.keys(T["foot"], "trial.foot", {"from"});
    s.foot_from = cx.str(T["foot"]["from"], "trial.foot.from");
    if (s.foot_from != "markers" && s.foot_from != "anthropometric")
      cx.fail("trial.foot.from", "expected markers or anthropometric, found '" + s.foot_from + "'");
  }
  s.marker_events.belt_speed = kNaN;  // estimated from the low heel unless belt_speed gives a number
  if (T["events"] && T["events"].IsScalar()) {
    const std::string e = T["events"].Scalar();
    if (e != "markers" && e != "force") cx.fail("trial.events", "expected markers, force or a mapping of thresholds, found '" + e + "'");
    s.events_from = e;
  } else if (T["events"] && T["events"]["from"]) {
    const YAML::Node& E = T["events"];
    s.events_from = cx.str(E["from"], "trial.events.from");
    if (s.events_from != "markers") cx.fail("trial.events.from", "expected markers (force events take on_threshold, off_threshold, ...), found '" + s.events_from + "'");
    cx.keys(E, "trial.events", {"from", "heel_height", "toe_height", "speed_tolerance", "min_duration", "min_gap"});
    auto& o = s.marker_events;
    for (auto [k, v] : {std::pair<const char*, double*>{"heel_height", &o.heel_height}, {"toe_height", &o.toe_height},
                        {"speed_tolerance", &o.speed_tolerance}, {"min_duration", &o.min_duration}, {"min_gap", &o.min_gap}})
      if (E[k]) *v = cx.num(E[k], std::string("trial.events.") + k);
    if (!(o.heel_height > 0 && o.toe_height > 0 && o.speed_tolerance > 0))
      cx.fail("trial.events", "heel_height, toe_height (m) and speed_tolerance (m/s) must be > 0");
  } else if (T["events"]) {
    cx.keys(T["events"], "trial.events", {"on_threshold", "off_threshold", "min_duration", "min_gap"});
    const YAML::Node& E = T["events"];
    if (E["on_threshold"]) s.events.on_threshold = cx.num(E["on_threshold"], "trial.events.on_threshold");
    if (E["off_threshold"]) s.events.off_threshold = cx.num(E["off_threshold"], "trial.events.off_threshold");
    if (E["min_duration"]) s.events.min_duration = cx.num(E["min_duration"], "trial.events.min_duration");
    if (E["min_gap"]) s.events.min_gap = cx.num(E["min_gap"], "trial.events.min_gap");
  }
  if (T["max_gap_s"]) s.max_gap_s = cx.num(T["max_gap_s"], "trial.max_gap_s");
  for (const char* c : kCoordinateNames)
    if (!s.columns.count(c)) cx.fail(std::string("trial.columns.") + c, "no source for this model coordinate (give column: or constant:)");
  if (!s.moments.count(s.stance_side)) cx.fail("trial.moments." + s.stance_side, "the stance leg's ankle moment has no source");
  if (s.belt_mode == "value") s.marker_events.belt_speed = s.belt_value;
  if (format->check) format->check(lab::SpecContext{config_path}, s);
  return s;
}

}  // namespace gaitid::config
