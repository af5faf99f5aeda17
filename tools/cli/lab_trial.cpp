#include "lab_trial.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include "gaitid/core/kinematics.hpp"
#include "gaitid/core/workspace.hpp"
#include "gaitid/identify/inverse_dynamics.hpp"
#include "gaitid/identify/markers.hpp"
#include "gaitid/identify/parameters.hpp"
#include "gaitid/io/data_dir.hpp"
#include "gaitid/io/gatk2d.hpp"
#include "gaitid/io/moore2015.hpp"
#include "gaitid/io/opensim.hpp"
#include "gaitid/io/table.hpp"
#include "osim_geometry.hpp"
#include "trial_io.hpp"

namespace gaitid::cli {

namespace fs = std::filesystem;
using core::gait::kCoordinateNames;

namespace {
constexpr double kDeg = M_PI / 180.0;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(double v, int prec = 4) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}
std::string fixed3(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}

// ---- YAML helpers: every message names the config file and the dotted key --------------------
struct Ctx {
  std::string path;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error(path + ": " + key + ": " + what);
  }
  void keys(const YAML::Node& n, const std::string& key, const std::vector<std::string>& allowed) const {
    if (!n.IsMap()) fail(key, "expected a mapping");
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
        throw std::runtime_error(path + ": " + key + "." + k + ": unknown key (did you mean '" + key + "." +
                                 identify::closest_name(k, allowed) + "'?)");
    }
  }
  double num(const YAML::Node& n, const std::string& key) const {
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "expected a number, found '" + (n.IsScalar() ? n.Scalar() : std::string("a structure")) + "'");
    }
  }
  std::string str(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(key, "expected a string");
    return n.Scalar();
  }
  std::array<double, 2> pair(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 2) fail(key, "expected [a, b]");
    return {num(n[0], key + "[0]"), num(n[1], key + "[1]")};
  }
};

enum class Kind { Angle, Length, Force, Moment, Speed };

Kind coordinate_kind(const std::string& c) { return c == "pelvis_tx" || c == "pelvis_ty" ? Kind::Length : Kind::Angle; }

ColumnMap parse_column(const Ctx& cx, const YAML::Node& n, const std::string& key, Kind kind, const std::string& format = "") {
  ColumnMap m;
  if (n.IsScalar()) {
    m.column = n.Scalar();
    return m;
  }
  cx.keys(n, key, {"column", "sign", "offset_deg", "offset", "unit", "constant", "from"});
  if (n["from"] && format == "gatk2d") {
    const bool moment = kind == Kind::Moment;
    const std::string want = moment ? "inverse_dynamics" : "markers";
    const std::string from = cx.str(n["from"], key + ".from");
    const bool mtp = key == "trial.columns.mtp_r" || key == "trial.columns.mtp_l";
    if (mtp && from == "floor" && n.size() == 1) {
      m.from_floor = true;
      return m;
    }
    if (from != want || kind == Kind::Force || kind == Kind::Speed)
      cx.fail(key + ".from", "expected " + want + " (gatk2d: angles from the markers, the ankle moment from gaitid's inverse dynamics), found '" + from + "'");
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
  const std::set<std::string> units = kind == Kind::Angle ? std::set<std::string>{"deg", "rad"}
                                      : kind == Kind::Length ? std::set<std::string>{"m", "mm"}
                                      : kind == Kind::Force  ? std::set<std::string>{"N"}
                                      : kind == Kind::Moment ? std::set<std::string>{"N.m", "N*m", "Nm"}
                                                             : std::set<std::string>{"m/s"};
  if (!m.unit.empty() && !units.count(m.unit)) {
    std::string all;
    for (const auto& u : units) all += (all.empty() ? "" : ", ") + u;
    cx.fail(key + ".unit", "expected " + all + ", found '" + m.unit + "'");
  }
  if (n["offset_deg"]) {
    if (kind != Kind::Angle) cx.fail(key + ".offset_deg", "only angles take offset_deg; use offset (SI)");
    m.offset = cx.num(n["offset_deg"], key + ".offset_deg") * kDeg;
  }
  if (n["offset"]) m.offset = cx.num(n["offset"], key + ".offset");
  if (n["constant"]) {
    m.constant = true;
    m.value = cx.num(n["constant"], key + ".constant") * (kind == Kind::Angle && m.unit != "rad" ? kDeg : 1.0);
    if (n["column"]) cx.fail(key, "give either column or constant, not both");
  } else if (m.column.empty()) {
    cx.fail(key, "expected column: NAME or constant: VALUE");
  }
  return m;
}

ColumnMap col(const std::string& c, double sign = 1.0, double offset = 0.0) {
  ColumnMap m;
  m.column = c;
  m.sign = sign;
  m.offset = offset;
  return m;
}
ColumnMap constant(double v) {
  ColumnMap m;
  m.constant = true;
  m.value = v;
  return m;
}

void defaults_for(TrialSpec& s) {
  auto& C = s.columns;
  if (s.format == "opensim") {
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
  } else if (s.format == "moore2015") {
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
  } else if (s.format == "gatk2d") {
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
}

// ---- reading series ------------------------------------------------------------------------
struct Source {
  const io::Table* table = nullptr;
  bool angles_in_degrees = false;   // OpenSim's inDegrees
  bool unit_known = false;          // the file declares units per column
};

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// The mapped series in SI on the table's own time base, short NaN gaps filled (listed in gaps).
std::vector<double> read_series(const Ctx& cx, const Source& src, const ColumnMap& m, const std::string& key, Kind kind,
                                double max_gap_s, std::vector<std::string>* gaps) {
  const io::Table& t = *src.table;
  if (m.constant) return std::vector<double>(t.rows(), m.value);
  if (m.from_markers || m.from_floor) return std::vector<double>(t.rows(), 0.0);  // replaced once the feet are placed
  int ci = t.find(m.column);
  if (ci < 0) {
    std::string have;
    for (const auto& n : t.names) have += (have.empty() ? "" : ", ") + n;
    throw std::runtime_error(cx.path + ": " + key + ": column '" + m.column + "' is not in " + t.source +
                             " (the file has: " + have + ")");
  }
  const auto c = static_cast<std::size_t>(ci);
  io::Table one;
  one.source = t.source;
  one.time = t.time;
  one.names = {m.column};
  one.units = {t.units[c]};
  one.columns = {t.columns[c]};
  try {
    for (const auto& g : io::fill_gaps(one, max_gap_s))
      if (gaps)
        gaps->push_back(t.source + ": " + m.column + ": " + std::to_string(g.count) + " samples " + fixed3(g.t_start) +
                        "-" + fixed3(g.t_end) + " s filled linearly");
  } catch (const io::ReadError& e) {
    throw std::runtime_error(cx.path + ": " + key + ": " + e.what());
  }
  std::vector<double> v = one.columns[0];
  double scale = 1.0;
  const std::string file_unit = t.units[c];
  std::string unit = m.unit;
  if (kind == Kind::Angle) {
    std::string declared = src.unit_known ? file_unit : (src.angles_in_degrees ? "deg" : "rad");
    if (unit.empty()) unit = declared;
    if (!declared.empty() && unit != declared)
      cx.fail(key + ".unit", "says " + unit + " but " + t.source + " stores " + m.column + " in " + declared +
                                 (src.unit_known ? "" : (src.angles_in_degrees ? " (inDegrees=yes)" : " (inDegrees=no)")));
    double big = 0;
    for (double x : v) if (std::isfinite(x)) big = std::max(big, std::abs(x));
    if (unit == "rad" && big > 2 * M_PI + 0.5)
      cx.fail(key, "column " + m.column + " of " + t.source + " reaches " + fmt(big) + ": that looks like degrees, not radians");
    scale = unit == "deg" ? kDeg : 1.0;
  } else if (kind == Kind::Length) {
    if (unit.empty()) unit = file_unit.empty() ? "m" : file_unit;
    const double med = std::abs(median(v));
    if (unit == "m" && med > 30)
      cx.fail(key, "column " + m.column + " of " + t.source + " has a median of " + fmt(med) + ": that looks like millimetres, not metres");
    if (unit == "mm" && med < 3 && med > 0)
      cx.fail(key, "column " + m.column + " of " + t.source + " has a median of " + fmt(med) + ": that looks like metres, not millimetres");
    scale = unit == "mm" ? 1e-3 : 1.0;
  }
  for (double& x : v) x = m.sign * (x * scale) + m.offset;
  return v;
}

std::vector<double> on_time(const std::vector<double>& from_t, const std::vector<double>& v, const std::vector<double>& to_t) {
  std::vector<double> out;
  out.reserve(to_t.size());
  for (double t : to_t) out.push_back(io::interpolate(from_t, v, t));
  return out;
}

std::string windows_text(const std::vector<std::array<double, 2>>& w) {
  if (w.empty()) return "none";
  std::string s;
  for (const auto& x : w) s += (s.empty() ? "" : ", ") + ("[" + fixed3(x[0]) + ", " + fixed3(x[1]) + "]");
  return s;
}

std::string side_name(const std::string& s) { return s == "r" ? "right" : "left"; }

core::Model kinematic_model(const core::Anthropometry& a) { return core::build_gait_model(a, {}, {}, 22.5); }

Eigen::VectorXd q_at(const std::map<std::string, std::vector<double>>& C, std::size_t i) {
  Eigen::VectorXd q(core::gait::kNumCoords);
  for (int j = 0; j < core::gait::kNumCoords; ++j) q(j) = C.at(kCoordinateNames[static_cast<std::size_t>(j)])[i];
  return q;
}

/// What the foot markers give one foot: its geometry and, where the metatarsal and toe-tip markers
/// exist, the metatarsal angle (toe extension +) at the trial's samples.
struct FootFromMarkers {
  core::FootGeometry geometry;
  std::vector<double> mtp;  ///< rad; empty without a metatarsal marker
};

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
FootFromMarkers foot_from_markers(const Ctx& cx, const core::Anthropometry& a, const std::string& side,
                                  const std::map<std::string, std::vector<double>>& C, const std::vector<double>& time,
                                  const io::TrcData& trc, const std::map<std::string, std::string>& labels,
                                  const std::vector<std::array<double, 2>>& stance, double floor_y, const OsimLeg* leg,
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
  FootFromMarkers out;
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

double belt_from_heel(const io::TrcData& trc, const std::string& label, const std::vector<std::array<double, 2>>& windows) {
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

std::vector<std::array<double, 2>> complete(const std::vector<io::StanceWindow>& w) {
  std::vector<std::array<double, 2>> out;
  for (const auto& s : w)
    if (s.complete()) out.push_back({s.start, s.end});
  return out;
}


/// The stance windows the spec selects among the stance side's complete windows.
std::vector<std::array<double, 2>> select(const Ctx& cx, const TrialSpec& s, const std::vector<std::array<double, 2>>& all,
                                          const std::string& source) {
  std::vector<std::array<double, 2>> out;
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
std::vector<identify::Trial> cut(const Ctx& cx, const TrialSpec& s, const identify::Trial& full,
                                 const std::vector<std::array<double, 2>>& windows) {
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

std::string must_file(const Ctx& cx, const TrialSpec& s, const std::string& role) {
  auto it = s.files.find(role);
  if (it == s.files.end()) cx.fail("trial.files." + role, "required for format " + s.format);
  if (!fs::exists(it->second)) cx.fail("trial.files." + role, "'" + it->second + "' does not exist");
  return it->second;
}

void apply_subject(const TrialSpec& s, core::Anthropometry& a) {
  a.mass = s.mass;
  a.height = s.height;
  if (s.thigh_length > 0) a.thigh_length = s.thigh_length;
  if (s.shank_length > 0) a.shank_length = s.shank_length;
  if (s.hat_length > 0) a.hat_length = s.hat_length;
}

void describe_subject(const core::Anthropometry& a, TrialSummary* sum) {
  if (!sum) return;
  const double H = a.height;
  sum->facts.push_back({"subject", "mass " + fmt(a.mass) + " kg, height " + fmt(H) + " m"});
  sum->facts.push_back({"segments", "thigh " + fixed3(a.thigh_length > 0 ? a.thigh_length : 0.245 * H) + " m, shank " +
                                        fixed3(a.shank_length > 0 ? a.shank_length : 0.246 * H) + " m, HAT " +
                                        fixed3(a.hat_length > 0 ? a.hat_length : 0.288 * H) + " m"});
  for (const auto& [side, f] : {std::pair<std::string, const core::FootGeometry*>{"r", &a.foot_r}, {"l", &a.foot_l}})
    sum->facts.push_back({"spheres_" + side, "heel (" + fixed3(f->heel.x()) + ", " + fixed3(f->heel.y()) + ") r " +
                                                 fixed3(f->heel_radius) + "; metatarsal (" + fixed3(f->metatarsal.x()) + ", " +
                                                 fixed3(f->metatarsal.y()) + ") r " + fixed3(f->metatarsal_radius) +
                                                 "; toe length " + fixed3(f->toe_length) + " r " + fixed3(f->toe_radius) + " m"});
}

/// pelvis_tx/ty measured at the OpenSim pelvis origin or the whole-body COM -> the hip joint centre.
void pelvis_to_hip(const TrialSpec& s, const core::Anthropometry& a, std::map<std::string, std::vector<double>>& C) {
  auto& X = C["pelvis_tx"];
  auto& Y = C["pelvis_ty"];
  const auto& rot = C["pelvis_rot"];
  if (s.pelvis_reference == "origin") {
    for (std::size_t i = 0; i < X.size(); ++i) {
      const double c = std::cos(rot[i]), sn = std::sin(rot[i]);
      const auto& o = s.pelvis_origin_to_hip;
      X[i] += c * o[0] - sn * o[1];
      Y[i] += sn * o[0] + c * o[1];
    }
  } else if (s.pelvis_reference == "com") {
    const core::Model model = kinematic_model(a);
    core::Workspace ws(model);
    for (std::size_t i = 0; i < X.size(); ++i) {
      Eigen::VectorXd q = q_at(C, i);
      q(0) = q(1) = 0.0;
      core::forward_kinematics(model, ws, q);
      const core::Vec2 com = core::center_of_mass(model, ws);
      X[i] -= com.x();
      Y[i] -= com.y();
    }
  }
}

/// The stance foot's lowest contact-sphere bottom (m above the floor) at each sample, from the model
/// driven by the coordinates.
std::vector<double> lowest_sphere(const core::Anthropometry& a, const std::map<std::string, std::vector<double>>& C,
                                  std::size_t n, const std::string& side) {
  const core::Model model = kinematic_model(a);
  core::Workspace ws(model);
  const std::size_t first = side == "r" ? core::gait::kHeelR : core::gait::kHeelL;
  std::vector<double> low(n);
  for (std::size_t i = 0; i < n; ++i) {
    core::forward_kinematics(model, ws, q_at(C, i));
    double y = 1e300;
    for (std::size_t c = first; c < first + 3; ++c) {
      const auto& sph = model.contacts[c];
      y = std::min(y, core::point_position(ws, sph.body, sph.center).y() - sph.radius);
    }
    low[i] = y;
  }
  return low;
}

/// foot_flat: mid_stance. A lab's ankle angle measures the shank against its own foot line (Moore's:
/// "offset by about -90 deg"), which need not be parallel to the model's sole. Add to each side's ankle
/// angle the constant that puts that foot's heel and metatarsal spheres at one height in the middle of
/// its stance windows (30-70 %, the median of the height difference), so that a foot lying flat on the
/// floor reads the measured angle there.
void foot_flat_mid_stance(const core::Anthropometry& a, std::map<std::string, std::vector<double>>& C,
                          const std::vector<double>& time, const std::map<std::string, std::vector<std::array<double, 2>>>& stance,
                          TrialSummary* sum) {
  const core::Model model = kinematic_model(a);
  core::Workspace ws(model);
  for (const auto& [side, windows] : stance) {
    const std::size_t heel = side == "r" ? core::gait::kHeelR : core::gait::kHeelL;
    const auto& H = model.contacts[heel];
    const auto& M = model.contacts[heel + 1];
    const core::Vec2 span = (M.center - core::Vec2(0, M.radius)) - (H.center - core::Vec2(0, H.radius));
    std::vector<double> tilt;  // rad: how far the sole points up (toe above heel)
    for (std::size_t i = 0; i < time.size(); ++i) {
      bool mid = false;
      for (const auto& w : windows) mid = mid || (time[i] >= w[0] + 0.3 * (w[1] - w[0]) && time[i] <= w[0] + 0.7 * (w[1] - w[0]));
      if (!mid) continue;
      core::forward_kinematics(model, ws, q_at(C, i));
      const core::Vec2 h = core::point_position(ws, H.body, H.center) - core::Vec2(0, H.radius);
      const core::Vec2 m = core::point_position(ws, M.body, M.center) - core::Vec2(0, M.radius);
      tilt.push_back(std::atan2(m.y() - h.y(), m.x() - h.x()));
    }
    if (tilt.empty()) continue;
    const double d = -median(tilt);
    for (double& q : C["ankle_" + side]) q += d;
    if (sum)
      sum->facts.push_back({"ankle_" + side + " zero", "+" + fmt(d / kDeg, 3) + " deg added so that the sole lies flat at mid-stance (" +
                                                        std::to_string(windows.size()) + " windows; heel-metatarsal span " + fixed3(span.norm()) + " m)"});
  }
}

/// pelvis_tilt: double_support. A lab that gives hip angles against its pelvis but no pelvis angle
/// (Moore's) leaves the pelvis tilt unknown; a constant tilt error rotates both thighs alike, which in
/// double support lifts one foot and sinks the other. Choose the constant pelvis_rot (lumbar takes its
/// negative, so the trunk keeps its measured angle) that makes the two feet's lowest spheres equally
/// high where both carry at least 100 N: a golden-section search over -30..30 deg of the mean squared
/// height difference.
void pelvis_tilt_double_support(const Ctx& cx, const core::Anthropometry& a, std::map<std::string, std::vector<double>>& C,
                                const std::vector<double>& time, const std::map<std::string, std::vector<double>>& grf_y,
                                TrialSummary* sum) {
  if (!grf_y.count("r") || !grf_y.count("l"))
    cx.fail("trial.pelvis_tilt", "double_support needs the vertical force of both feet (trial.grf.r and trial.grf.l)");
  std::vector<std::size_t> both;
  for (std::size_t i = 0; i < time.size(); ++i)
    if (grf_y.at("r")[i] >= 100.0 && grf_y.at("l")[i] >= 100.0) both.push_back(i);
  if (both.size() < 5) cx.fail("trial.pelvis_tilt", "double_support: fewer than 5 samples with both feet loaded (>= 100 N)");
  std::map<std::string, std::vector<double>> D;
  for (const char* c : kCoordinateNames) {
    auto& v = D[c];
    for (std::size_t i : both) v.push_back(C.at(c)[i]);
  }
  const std::vector<double> rot0 = D["pelvis_rot"], lum0 = D["lumbar"];
  auto cost = [&](double tilt) {
    for (std::size_t k = 0; k < both.size(); ++k) { D["pelvis_rot"][k] = rot0[k] + tilt; D["lumbar"][k] = lum0[k] - tilt; }
    const auto r = lowest_sphere(a, D, both.size(), "r"), l = lowest_sphere(a, D, both.size(), "l");
    double e = 0;
    for (std::size_t k = 0; k < both.size(); ++k) e += (r[k] - l[k]) * (r[k] - l[k]);
    return e / static_cast<double>(both.size());
  };
  double lo = -30 * kDeg, hi = 30 * kDeg;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = cost(x1), f2 = cost(x2);
  for (int it = 0; it < 40; ++it) {
    if (f1 < f2) { hi = x2; x2 = x1; f2 = f1; x1 = hi - g * (hi - lo); f1 = cost(x1); }
    else { lo = x1; x1 = x2; f1 = f2; x2 = lo + g * (hi - lo); f2 = cost(x2); }
  }
  const double tilt = 0.5 * (lo + hi), before = std::sqrt(cost(0.0)), after = std::sqrt(cost(tilt));
  for (double& q : C["pelvis_rot"]) q += tilt;
  for (double& q : C["lumbar"]) q -= tilt;
  if (sum)
    sum->facts.push_back({"pelvis tilt", fmt(tilt / kDeg, 3) + " deg (constant; lumbar " + fmt(-tilt / kDeg, 3) +
                                             " deg) so that both feet touch in double support: RMS height difference of the feet " +
                                             fmt(before * 1e3, 3) + " -> " + fmt(after * 1e3, 3) + " mm over " + std::to_string(both.size()) +
                                             " samples"});
}

/// mtp_*: {from: floor}. Without toe markers, the metatarsal angle that keeps the toe sphere out of the
/// floor: 0 while it clears it, otherwise the toe extension about the metatarsal joint that lifts its
/// lowest point to the floor (the toes of a push-off stay on the ground while the foot rolls over them).
/// Kinematic, not measured: reported as such.
void mtp_from_floor(const core::Anthropometry& a, std::map<std::string, std::vector<double>>& C, std::size_t n,
                    const std::string& side, TrialSummary* sum) {
  const core::Model model = kinematic_model(a);
  core::Workspace ws(model);
  const auto& T = model.contacts[side == "r" ? core::gait::kToeR : core::gait::kToeL];
  const int toes = T.body;
  auto& mtp = C["mtp_" + side];
  double hi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::VectorXd q = q_at(C, i);
    q(side == "r" ? core::gait::kMtpR : core::gait::kMtpL) = 0.0;
    core::forward_kinematics(model, ws, q);
    const core::Vec2 j = core::point_position(ws, toes, core::Vec2::Zero());
    const core::Vec2 c = core::point_position(ws, toes, T.center);
    const double need = T.radius - j.y();  // the toe centre's height above the joint that touches the floor
    const core::Vec2 d = c - j;
    double psi = 0.0;
    if (c.y() < T.radius && d.norm() > std::abs(need)) {
      // rotate d counter-clockwise by psi until j.y + (R(psi) d).y = radius, on the forward branch
      const double phi = std::atan2(d.y(), d.x()), target = std::asin(std::clamp(need / d.norm(), -1.0, 1.0));
      psi = std::max(0.0, target - phi);
    }
    mtp[i] = psi;
    hi = std::max(hi, psi);
  }
  if (sum)
    sum->facts.push_back({"mtp_" + side, "metatarsal angle from the floor (no toe markers): the toe extension that keeps the toe sphere "
                                         "out of the floor, 0 to " + fmt(hi / kDeg, 3) + " deg"});
}

/// pelvis_height: stance_foot. The pelvis height comes from a reference (the whole-body centre of
/// mass) whose offset from the feet the model's anthropometric geometry does not reproduce, and the
/// error changes over stance (2-7 cm of penetration at push-off on Moore's subject 15). Replace it by
/// the height at which each loaded foot's lowest sphere just touches the floor, the feet weighted by
/// their share of the measured vertical force (double support: a blend; a sample with less than 20 N
/// in total keeps the weights of the nearest loaded sample). The horizontal pelvis path stays measured.
///
/// pelvis_height: stance_side. The same, except that inside each stance window of the trial's stance
/// side that foot alone sets the height, double support included. With the pelvis driven the two legs
/// do not share load, so the stance foot's contact is what the fit must explain; the blend of
/// stance_foot puts it up to 2 cm into (or above) the floor in double support when the two legs'
/// anthropometric geometry disagree. The change to the blend fades in over the 0.1 s before heel
/// strike and out over the 0.1 s after toe off (smoothstep), so the driven path stays smooth.
void pelvis_on_stance_foot(const Ctx& cx, const core::Anthropometry& a, std::map<std::string, std::vector<double>>& C,
                           const std::vector<double>& time, const std::map<std::string, std::vector<double>>& grf_y,
                           TrialSummary* sum, const std::string& side_only, const std::vector<std::array<double, 2>>& side_windows) {
  const std::string mode = side_only.empty() ? "stance_foot" : "stance_side";
  if (!grf_y.count("r") || !grf_y.count("l"))
    cx.fail("trial.pelvis_height", mode + " needs the vertical force of both feet (trial.grf.r and trial.grf.l)");
  if (!side_only.empty() && side_windows.empty())
    cx.fail("trial.pelvis_height", "stance_side: no complete " + side_name(side_only) + " stance window in the recording");
  const std::vector<double> low_r = lowest_sphere(a, C, time.size(), "r"), low_l = lowest_sphere(a, C, time.size(), "l");
  const auto& fr = grf_y.at("r");
  const auto& fl = grf_y.at("l");
  std::vector<double> w(time.size(), kNaN);  // right foot's share
  for (std::size_t i = 0; i < time.size(); ++i) {
    const double r = std::max(fr[i], 0.0), l = std::max(fl[i], 0.0);
    if (r + l >= 20.0) w[i] = r / (r + l);
  }
  double last = kNaN;
  for (std::size_t i = 0; i < w.size(); ++i) (std::isfinite(w[i]) ? last : w[i]) = std::isfinite(w[i]) ? w[i] : last;
  last = kNaN;
  for (std::size_t i = w.size(); i-- > 0;) (std::isfinite(w[i]) ? last : w[i]) = std::isfinite(w[i]) ? w[i] : last;
  auto& Y = C["pelvis_ty"];
  std::vector<double> d(time.size());
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (!std::isfinite(w[i])) cx.fail("trial.pelvis_height", mode + ": no sample carries 20 N of vertical force");
    d[i] = -(w[i] * low_r[i] + (1.0 - w[i]) * low_l[i]);
  }
  double moved = 0.0;
  if (!side_only.empty()) {
    const std::vector<double>& own = side_only == "r" ? low_r : low_l;
    auto smooth = [](double x) { x = std::clamp(x, 0.0, 1.0); return x * x * (3.0 - 2.0 * x); };
    std::vector<double> c(time.size(), 0.0);  // change to the blend
    for (std::size_t j = 0; j < side_windows.size(); ++j) {
      const auto& win = side_windows[j];
      // Ramps of 0.1 s, but never past the middle of the gap to a neighbouring window (windows in time order).
      const double before = j > 0 ? std::min(0.1, 0.5 * (win[0] - side_windows[j - 1][1])) : 0.1;
      const double after = j + 1 < side_windows.size() ? std::min(0.1, 0.5 * (side_windows[j + 1][0] - win[1])) : 0.1;
      if (!(before > 0.0) || !(after > 0.0))
        cx.fail("trial.pelvis_height", "stance_side: the " + side_name(side_only) + " stance windows overlap or are out of order near " +
                                           fixed3(win[0]) + " s");
      std::size_t a0 = time.size(), a1 = 0;
      for (std::size_t i = 0; i < time.size(); ++i)
        if (time[i] >= win[0] && time[i] <= win[1]) { a0 = std::min(a0, i); a1 = i; }
      if (a0 > a1) continue;
      const double c0 = -own[a0] - d[a0], c1 = -own[a1] - d[a1];
      for (std::size_t i = 0; i < time.size(); ++i) {
        if (i >= a0 && i <= a1) c[i] = -own[i] - d[i];
        else if (i < a0 && time[i] > win[0] - before) c[i] = c0 * smooth((time[i] - (win[0] - before)) / before);
        else if (i > a1 && time[i] < win[1] + after) c[i] = c1 * smooth(((win[1] + after) - time[i]) / after);
      }
    }
    for (std::size_t i = 0; i < time.size(); ++i) { d[i] += c[i]; moved = std::max(moved, std::abs(c[i])); }
  }
  double lo = 1e9, hi = -1e9;
  for (std::size_t i = 0; i < time.size(); ++i) {
    Y[i] += d[i];
    lo = std::min(lo, d[i]);
    hi = std::max(hi, d[i]);
  }
  if (sum)
    sum->facts.push_back({"pelvis height", "shifted " + fixed3(lo) + " to " + fixed3(hi) +
                                               " m from the centre-of-mass path so that each loaded foot's lowest sphere touches the floor "
                                               "(feet weighted by their share of the vertical force)" +
                                               (side_only.empty() ? std::string()
                                                                  : "; inside the " + side_name(side_only) + " stance windows that foot alone (" +
                                                                        fmt(moved * 1e3, 3) + " mm at most from the blend)")});
}

// ---- formats -------------------------------------------------------------------------------
/// trial.events: markers. Complete stance windows of one foot from its heel and toe (or metatarsal)
/// marker trajectories (x forward, y up); the belt speed used (estimated from the low heel unless
/// trial.belt_speed gives a number) goes to *belt.
std::vector<std::array<double, 2>> stance_from_markers(const Ctx& cx, const TrialSpec& s, const std::vector<double>& time,
                                                       const std::vector<core::Vec2>& heel, const std::vector<core::Vec2>& toe,
                                                       const std::string& side, double* belt) {
  std::vector<double> hx, hy, tx, ty;
  for (std::size_t i = 0; i < time.size(); ++i) {
    hx.push_back(heel[i].x()), hy.push_back(heel[i].y());
    tx.push_back(toe[i].x()), ty.push_back(toe[i].y());
  }
  try {
    return complete(io::detect_stance_markers(time, hx, hy, tx, ty, s.marker_events, belt));
  } catch (const std::invalid_argument& e) {
    cx.fail("trial.events", "markers (" + side_name(side) + " foot): " + e.what());
  }
}

std::string marker_events_text(const TrialSpec& s) {
  return "heel and toe marker kinematics (low: within " + fmt(s.marker_events.heel_height * 1e3, 3) + " / " +
         fmt(s.marker_events.toe_height * 1e3, 3) + " mm of each marker's lowest height, moving with the floor within " +
         fmt(s.marker_events.speed_tolerance, 3) + " m/s)";
}


std::vector<identify::Trial> load_opensim(const Ctx& cx, TrialSpec s, TrialSummary* sum) {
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
  Source ik_src{&ik.table, ik.in_degrees, false};
  for (const auto& [c, m] : s.columns)
    full.coordinates[c] = read_series(cx, ik_src, m, "trial.columns." + c, coordinate_kind(c), s.max_gap_s, G);
  Source id_src{&id.table, id.in_degrees, false};
  for (const auto& [side, m] : s.moments)
    full.ankle_moment[side] = on_time(id.table.time, read_series(cx, id_src, m, "trial.moments." + side, Kind::Moment, s.max_gap_s, G), full.time);
  Source grf_src{&grf.table, false, false};
  std::map<std::string, std::vector<std::array<double, 2>>> stance;
  for (const auto& [side, m] : s.grf) {
    if (grf_path.empty()) break;
    const auto fy = read_series(cx, grf_src, m, "trial.grf." + side, Kind::Force, s.max_gap_s, G);
    stance[side] = complete(io::detect_stance(grf.table.time, fy, s.events));
    full.grf_y[side] = on_time(grf.table.time, fy, full.time);
  }
  for (const auto& [side, m] : s.grf_x) {
    if (grf_path.empty()) break;
    full.grf_x[side] = on_time(grf.table.time, read_series(cx, grf_src, m, "trial.grf_x." + side, Kind::Force, s.max_gap_s, G), full.time);
  }
  for (const auto& [side, m] : s.cop_x) {
    if (grf_path.empty()) break;
    // The plate's COP is 0 (or undefined) while the foot is unloaded: NaN there, as Trial documents.
    std::vector<double> p = read_series(cx, grf_src, m, "trial.cop_x." + side, Kind::Length, s.max_gap_s, G);
    const auto& fy = grf.table[s.grf.at(side).column];
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!(std::abs(fy[i]) > s.events.off_threshold)) p[i] = kNaN;
    full.cop_x[side] = on_time(grf.table.time, p, full.time);
  }
  // Subject and segments.
  core::Anthropometry& a = full.subject;
  apply_subject(s, a);
  std::unique_ptr<OsimGeometry> osim;
  if (s.files.count("model")) {
    osim = std::make_unique<OsimGeometry>(read_osim_geometry(must_file(cx, s, "model")));
    if (!s.has_pelvis_offset) s.pelvis_origin_to_hip = {osim->r.hip_x, osim->r.hip_y};
    const double knee_r = median(full.coordinates["knee_r"]), knee_l = median(full.coordinates["knee_l"]);
    if (s.thigh_length <= 0) a.thigh_length = 0.5 * (osim->r.thigh_length(knee_r) + osim->l.thigh_length(knee_l));
    if (s.shank_length <= 0) a.shank_length = -0.5 * (osim->r.ankle_y + osim->l.ankle_y);
    if (sum)
      sum->facts.push_back({"model file", "hip joint at (" + fixed3(osim->r.hip_x) + ", " + fixed3(osim->r.hip_y) +
                                              ") m in the pelvis frame; femur at the median knee angle " +
                                              fixed3(osim->r.thigh_length(knee_r)) + " / " + fixed3(osim->l.thigh_length(knee_l)) +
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
      FootFromMarkers f = foot_from_markers(cx, a, side, full.coordinates, full.time, *trc, s.markers, stance[side], s.floor_y,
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
  return cut(cx, s, full, select(cx, s, stance[s.stance_side], force_events ? grf_path : trc->table.source + " (markers)"));
}

std::vector<identify::Trial> load_moore(const Ctx& cx, TrialSpec s, TrialSummary* sum) {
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
  identify::Trial full;
  full.name = s.name;
  full.provenance = "measured: " + data_path + ", " + ev_path;
  full.time = tab.time;
  Source src{&tab, false, true};
  for (const auto& [c, m] : s.columns)
    full.coordinates[c] = read_series(cx, src, m, "trial.columns." + c, coordinate_kind(c), s.max_gap_s, G);
  for (const auto& [side, m] : s.moments)
    full.ankle_moment[side] = read_series(cx, src, m, "trial.moments." + side, Kind::Moment, s.max_gap_s, G);
  std::map<std::string, std::vector<std::array<double, 2>>> from_force;
  for (const auto& [side, m] : s.grf) {
    full.grf_y[side] = read_series(cx, src, m, "trial.grf." + side, Kind::Force, s.max_gap_s, G);
    from_force[side] = complete(io::detect_stance(full.time, full.grf_y[side], s.events));
  }
  for (const auto& [side, m] : s.grf_x)
    full.grf_x[side] = read_series(cx, src, m, "trial.grf_x." + side, Kind::Force, s.max_gap_s, G);
  core::Anthropometry& a = full.subject;
  apply_subject(s, a);
  a.foot_r = a.foot_l = anthropometric_foot(a.height);
  if (s.foot_from == "markers") cx.fail("trial.foot", "moore2015 has no foot markers: use anthropometric or explicit values");
  pelvis_to_hip(s, a, full.coordinates);
  for (double& y : full.coordinates["pelvis_ty"]) y -= s.floor_y;
  // Stance windows from the event file: heel strike to the next toe off of the same foot.
  std::map<std::string, std::vector<std::array<double, 2>>> stance;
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
    full.belt_speed = read_series(cx, src, m, "trial.belt_speed", Kind::Speed, s.max_gap_s, G);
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
  return cut(cx, s, full, select(cx, s, stance[s.stance_side], ev_path));
}

/// GaitAnalysisToolKit's rawdata.txt: markers -> the source's joint angles (identify/markers.hpp), the
/// subject's segments and foot from the same markers, the right ankle moment from gaitid's planar
/// inverse dynamics with force plate 2 (the file has no moments), stance from FP2's vertical force or
/// from the heel and metatarsal markers.
std::vector<identify::Trial> load_gatk2d(const Ctx& cx, TrialSpec s, TrialSummary* sum) {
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
  identify::SagittalMarkers m;
  m.time = raw.time;
  identify::MarkerRoles roles;
  auto role = [&](const std::string& key) -> std::string {
    auto it = s.markers.find(key);
    if (it == s.markers.end()) return "";
    std::stringstream ss(it->second);
    for (std::string one; std::getline(ss, one, '+');) {
      if (m.points.count(one)) continue;
      if (!raw.has(one + ".PosX") || !raw.has(one + ".PosY")) {
        std::string have;
        for (const auto& n : raw.names)
          if (n.size() > 5 && n.compare(n.size() - 5, 5, ".PosX") == 0) have += (have.empty() ? "" : ", ") + n.substr(0, n.size() - 5);
        cx.fail("trial.markers." + key, "marker '" + one + "' is not in " + path + " (the file has: " + have + ")");
      }
      const auto& x = raw[one + ".PosX"];
      const auto& y = raw[one + ".PosY"];
      auto& p = m.points[one];
      for (std::size_t i = 0; i < x.size(); ++i) p.emplace_back(x[i], y[i] - s.floor_y);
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
  const double thigh_m = identify::mean_distance(m, roles.right.hip, roles.right.knee),
               shank_m = identify::mean_distance(m, roles.right.knee, roles.right.ankle);
  if (!(H > 0)) H = 0.5 * (thigh_m / 0.245 + shank_m / 0.246);
  const identify::AnthropometryReport rep = identify::anthropometry_from_markers(m, roles, s.mass, H);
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
  const identify::MarkerAngles ang = identify::joint_angles(m, roles, identify::AngleOptions::for_model(a));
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
  const auto& fx = raw[plate + ".ForX"];
  const auto& fy = raw.columns[static_cast<std::size_t>(fy_col)];
  const auto& mz = raw[plate + ".MomZ"];
  std::vector<double> cop(fy.size(), kNaN);
  // Moment about the lab origin M = x F_y - y F_x with the COP on the floor (lab y = floor_y).
  for (std::size_t i = 0; i < fy.size(); ++i)
    if (std::abs(fy[i]) > 1e-6) cop[i] = (mz[i] + s.floor_y * fx[i]) / fy[i];
  kin.grf_x["r"] = fx, kin.grf_y["r"] = fy, kin.cop_x["r"] = cop;
  const core::Model model = core::build_gait_model(a, core::ContactParams{}, core::ContactParams{});
  identify::InverseDynamicsOptions io_opt;  // 6 Hz, as the toolkit's own analysis of this file
  identify::InverseDynamicsResult id;
  try {
    id = identify::inverse_dynamics(model, kin, io_opt);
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
  std::map<std::string, std::vector<std::array<double, 2>>> stance;
  double belt = kNaN;
  if (s.events_from == "markers") {
    stance["r"] = stance_from_markers(cx, s, full.time, heel, toe, "r", &belt);
  } else {
    stance["r"] = complete(io::detect_stance(full.time, fy, s.events));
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
  return cut(cx, s, full, select(cx, s, stance["r"], s.events_from == "markers" ? path + " (markers)" : path));
}
}  // namespace

std::string expand_path(const std::string& p, const std::string& dir) {
  std::string out = p;
  const std::string tok = "${data}";
  for (std::size_t k; (k = out.find(tok)) != std::string::npos;) out.replace(k, tok.size(), io::data_dir());
  if (fs::path(out).is_absolute()) return out;
  return (fs::path(dir) / out).lexically_normal().string();
}

core::FootGeometry anthropometric_foot(double H) {
  core::FootGeometry g;
  const double L = 0.152 * H, sole = -0.039 * H;
  g.heel = core::Vec2(-0.19 * L, sole);
  g.metatarsal = core::Vec2(0.54 * L, sole);
  g.toe_length = 0.27 * L;
  return g;  // radii: the defaults (heel 0.02, metatarsal 0.015, toe 0.01 m)
}

TrialSpec parse_trial_spec(const YAML::Node& T, const std::string& config_path, const std::string& config_dir) {
  Ctx cx{config_path};
  TrialSpec s;
  s.config_path = config_path;
  s.config_dir = config_dir;
  const std::vector<std::string> top{"format", "name", "file", "files", "subject", "stance_side", "stance", "strides",
                                     "window", "pad_s", "belt_speed", "floor_y", "pelvis_reference", "pelvis_origin_to_hip",
                                     "pelvis_height", "pelvis_tilt", "foot_flat", "columns", "moments", "grf", "grf_x", "cop_x", "markers", "foot", "events", "max_gap_s"};
  cx.keys(T, "trial", top);
  if (T["format"]) s.format = cx.str(T["format"], "trial.format");
  const std::vector<std::string> formats{"gaitid_csv", "opensim", "moore2015", "gatk2d"};
  if (std::find(formats.begin(), formats.end(), s.format) == formats.end())
    cx.fail("trial.format", "expected gaitid_csv, opensim, moore2015 or gatk2d, found '" + s.format + "' (did you mean '" +
                                identify::closest_name(s.format, formats) + "'?)");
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
  defaults_for(s);
  if (!T["files"] || !T["files"].IsMap()) cx.fail("trial.files", "expected a mapping of roles to paths for format " + s.format);
  const std::vector<std::string> roles = s.format == "opensim" ? std::vector<std::string>{"coordinates", "moments", "grf", "markers", "model"}
                                         : s.format == "gatk2d" ? std::vector<std::string>{"data"}
                                                                : std::vector<std::string>{"data", "events"};
  cx.keys(T["files"], "trial.files", roles);
  for (const auto& kv : T["files"])
    s.files[kv.first.as<std::string>()] = expand_path(cx.str(kv.second, "trial.files." + kv.first.as<std::string>()), config_dir);
  if (!T["subject"]) cx.fail("trial.subject", "expected {mass: kg, height: m}" + std::string(s.format == "gatk2d" ? " (gatk2d: height optional)" : ""));
  cx.keys(T["subject"], "trial.subject", {"mass", "height", "thigh_length", "shank_length", "hat_length"});
  for (auto [k, v] : {std::pair<const char*, double*>{"mass", &s.mass}, {"height", &s.height}, {"thigh_length", &s.thigh_length},
                      {"shank_length", &s.shank_length}, {"hat_length", &s.hat_length}})
    if (T["subject"][k]) *v = cx.num(T["subject"][k], std::string("trial.subject.") + k);
  if (!(s.mass > 0)) cx.fail("trial.subject.mass", "expected a mass > 0 kg");
  const bool height_estimated = s.format == "gatk2d" && !T["subject"]["height"];  // from the leg markers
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
    else { s.belt_mode = "column"; s.belt_column = parse_column(cx, B, "trial.belt_speed", Kind::Speed); }
    if (s.belt_mode == "column" && s.format != "moore2015") cx.fail("trial.belt_speed", "a belt-speed column exists only in moore2015 data");
  }
  if (T["floor_y"]) s.floor_y = cx.num(T["floor_y"], "trial.floor_y");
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
  for (const auto& [key, target, kind] : {std::tuple<const char*, std::map<std::string, ColumnMap>*, Kind>{"moments", &s.moments, Kind::Moment},
                                          {"grf", &s.grf, Kind::Force}, {"grf_x", &s.grf_x, Kind::Force},
                                          {"cop_x", &s.cop_x, Kind::Length}}) {
    if (!T[key]) continue;
    cx.keys(T[key], std::string("trial.") + key, {"r", "l"});
    for (const auto& kv : T[key]) {
      const std::string side = kv.first.as<std::string>();
      (*target)[side] = parse_column(cx, kv.second, std::string("trial.") + key + "." + side, kind, s.format);
    }
  }
  if (T["markers"] && s.format == "gatk2d") {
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
  if (s.events_from == "markers" && s.format == "moore2015") cx.fail("trial.events", "markers: moore2015 has no foot markers (its strides come from the event file)");
  if (s.belt_mode == "value") s.marker_events.belt_speed = s.belt_value;
  if (s.format == "gatk2d") {
    if (s.stance_side != "r") cx.fail("trial.stance_side", "gatk2d holds the right leg only: expected r");
    for (const auto& [c, m] : s.columns)
      if (!m.from_markers && !m.constant && !m.from_floor) cx.fail("trial.columns." + c, "gatk2d coordinates come from the markers ({from: markers}) or a constant ({constant: X})");
    for (const auto& [side, m] : s.moments)
      if (!m.from_inverse_dynamics) cx.fail("trial.moments." + side, "rawdata.txt has no joint moments: expected {from: inverse_dynamics}");
  }
  return s;
}

std::vector<identify::Trial> load_trials(const TrialSpec& s, TrialSummary* sum) {
  Ctx cx{s.config_path};
  if (sum) sum->format = s.format;
  if (s.format == "opensim") return load_opensim(cx, s, sum);
  if (s.format == "moore2015") return load_moore(cx, s, sum);
  if (s.format == "gatk2d") return load_gatk2d(cx, s, sum);
  std::vector<identify::Trial> out;
  if (s.csv_files.empty()) cx.fail("trial.file", "no trial file given");
  for (const auto& f : s.csv_files) {
    if (!fs::exists(f)) cx.fail("trial.file", "'" + f + "' does not exist");
    out.push_back(read_trial_csv(f));
    if (sum) sum->files.push_back({"trial", f});
  }
  return out;
}

std::vector<identify::Trial> load_trials(const YAML::Node& T, const std::string& dir, const std::string& path, TrialSummary* sum) {
  return load_trials(parse_trial_spec(T, path, dir), sum);
}

}  // namespace gaitid::cli
