// Format c3d: a lab's own C3D file (markers and force plates) -> the sagittal model's trial.
//
// The lab frame is mapped onto the model's plane (x forward along the progression, y up from the
// floor); the marker roles the config names (one label or several joined by '+', their mean) give
// the source's joint angles (eqs. 4.1-4.6, gaitid/lab/markers.hpp), the segment lengths and the foot
// spheres; each plate contact goes to the foot whose heel-metatarsal line lies nearest its centre of
// pressure; the ankle moments come from gaitid's planar inverse dynamics with the plates under each
// foot; stance windows from the plates (and, for steps off the plates, from the heel and toe markers).
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "format_common.hpp"
#include "lab_util.hpp"
#include "gaitid/io/c3d.hpp"
#include "gaitid/lab/column_map.hpp"
#include "gaitid/lab/gatk2d_data.hpp"
#include "gaitid/lab/inverse_dynamics.hpp"
#include "gaitid/lab/markers.hpp"
#include "gaitid/lab/stance_geometry.hpp"
#include "gaitid/lab/stance_windows.hpp"

namespace gaitid::lab {

namespace {
using namespace detail;
using Eigen::Vector2d;
using Eigen::Vector3d;
constexpr double kG = 9.81;


void defaults(TrialSpec& s) {
  ColumnMap mk;
  mk.from_markers = true;
  s.columns = {{"pelvis_tx", mk}, {"pelvis_ty", mk}, {"pelvis_rot", constant(0)}, {"lumbar", mk},  {"hip_r", mk},
               {"knee_r", mk},    {"ankle_r", mk},   {"mtp_r", constant(0)},      {"hip_l", mk},   {"knee_l", mk},
               {"ankle_l", mk},   {"mtp_l", constant(0)}};
  ColumnMap id;
  id.from_inverse_dynamics = true;
  s.moments = {{"r", id}, {"l", id}};
  s.grf.clear();
  s.grf_x.clear();
  s.cop_x.clear();
  s.markers.clear();  // a lab names its own markers
  s.pelvis_reference = "hip";
}

void check(const SpecContext& cx, const TrialSpec& s) {
  for (const auto& [c, m] : s.columns)
    if (!m.from_markers && !m.constant && !m.from_floor)
      cx.fail("trial.columns." + c, "c3d coordinates come from the markers ({from: markers}) or a constant ({constant: X})");
  for (const auto& [side, m] : s.moments)
    if (!m.from_inverse_dynamics) cx.fail("trial.moments." + side, "a C3D file has no joint moments: expected {from: inverse_dynamics}");
  for (const char* k : {"grf", "grf_x", "cop_x"})
    if ((std::string(k) == "grf" && !s.grf.empty()) || (std::string(k) == "grf_x" && s.grf_x_given) || (std::string(k) == "cop_x" && s.cop_x_given))
      cx.fail(std::string("trial.") + k, "c3d takes the forces from the file's force plates (trial.plates)");
}

Vector3d axis_vector(const std::string& a) {
  Vector3d v = Vector3d::Zero();
  v[a[1] - 'x'] = a[0] == '-' ? -1.0 : 1.0;
  return v;
}
std::string axis_name(const Vector3d& v) {
  Eigen::Index i;
  v.cwiseAbs().maxCoeff(&i);
  return std::string(v[i] < 0 ? "-" : "+") + static_cast<char>('x' + i);
}

std::vector<std::string> split_plus(const std::string& role) {
  std::vector<std::string> out;
  std::stringstream ss(role);
  for (std::string one; std::getline(ss, one, '+');)
    if (!one.empty()) out.push_back(one);
  return out;
}

std::string label_list(const io::C3DFile& f) {
  std::string have;
  for (const auto& l : f.point_labels) have += (have.empty() ? "" : ", ") + l;
  return have;
}

/// Lab-frame trajectory of a role (mean of its markers; NaN where any is invalid).
std::vector<Vector3d> lab_trajectory(const io::C3DFile& f, const std::string& role) {
  std::vector<Vector3d> out(f.frames, Vector3d::Zero());
  const auto names = split_plus(role);
  for (const auto& n : names) {
    const int idx = f.point_index(n);
    for (std::size_t k = 0; k < f.frames; ++k) out[k] += f.point(k, static_cast<std::size_t>(idx));
  }
  for (auto& p : out) p /= static_cast<double>(names.size());
  return out;
}

double mean_along(const std::vector<Vector3d>& a, const std::vector<Vector3d>& b, const Vector3d& dir) {
  double s = 0;
  int n = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double d = (b[k] - a[k]).dot(dir);
    if (std::isfinite(d)) s += d, ++n;
  }
  return n ? s / n : kNaN;
}

/// Horizontal distance of point p from the segment a-b (NaN where any is not finite).
double segment_distance(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& up) {
  auto flat = [&](const Vector3d& v) { return Vector3d(v - v.dot(up) * up); };
  const Vector3d P = flat(p), A = flat(a), B = flat(b);
  const Vector3d d = B - A;
  const double L2 = d.squaredNorm();
  const double t = L2 > 0 ? std::clamp((P - A).dot(d) / L2, 0.0, 1.0) : 0.0;
  return (P - (A + t * d)).norm();
}

struct PlateContact {
  std::size_t plate = 0;  ///< index in f.plates
  io::StanceWindow window;
  std::string side;       ///< "r", "l" or "" (not assigned)
  double distance[2] = {kNaN, kNaN};  ///< mean COP distance from the r / l foot line (m)
};

std::vector<identify::Trial> load_c3d(const SpecContext& cx, TrialSpec s, TrialSummary* sum) {
  const std::string path = must_file(cx, s, "c3d");
  io::C3DOptions copt;
  copt.strict = s.strict;
  io::C3DFile f;
  try {
    f = io::read_c3d(path, copt);
  } catch (const io::ReadError& e) {
    cx.fail("trial.files.c3d", std::string(e.what()) + (s.strict ? " (trial.strict: true)" : ""));
  }
  std::vector<std::string> warnings_own, notes_own, gaps_own;
  std::vector<std::string>& W = sum ? sum->warnings : warnings_own;
  std::vector<std::string>& N = sum ? sum->notes : notes_own;
  std::vector<std::string>& G = sum ? sum->gaps : gaps_own;
  for (const auto& w : f.warnings) W.push_back(w);
  if (f.frames < 4) cx.fail("trial.files.c3d", path + " holds " + std::to_string(f.frames) + " frames (expected at least 4)");
  // Every marker the roles name must be in the file.
  for (const auto& [key, role] : s.markers) {
    const auto names = split_plus(role);
    if (names.empty()) cx.fail("trial.markers." + key, "empty marker label");
    for (const auto& n : names)
      if (std::find(f.point_labels.begin(), f.point_labels.end(), n) == f.point_labels.end())
        cx.fail("trial.markers." + key, "marker '" + n + "' is not in " + path + " (the file has: " + label_list(f) + ")");
  }
  auto role_of = [&](const std::string& key) { return s.markers.count(key) ? s.markers.at(key) : std::string(); };
  // The stance leg's roles (the error lists what the file has, so a lab can map its own names).
  for (const std::string role : {"hip", "knee", "ankle", "heel"})
    if (role_of(role + "_" + s.stance_side).empty())
      cx.fail("trial.markers." + role + "_" + s.stance_side,
              "missing: the stance leg needs hip, knee, ankle, heel and metatarsal (met) or toe markers; " + path + " has: " + label_list(f));
  if (role_of("met_" + s.stance_side).empty() && role_of("toe_" + s.stance_side).empty())
    cx.fail("trial.markers.met_" + s.stance_side, "missing: the stance foot needs a metatarsal (met) or toe-tip (toe) marker; " + path + " has: " + label_list(f));
  // ---- the lab frame -> the model's plane
  std::vector<std::size_t> usable;
  for (std::size_t p = 0; p < f.plates.size(); ++p) {
    if (f.plates[p].supported) usable.push_back(p);
    else W.push_back(path + ": plate " + std::to_string(p + 1) + " skipped: " + f.plates[p].note);
  }
  Vector3d up;
  std::string up_from;
  if (s.c3d_up != "auto") {
    up = axis_vector(s.c3d_up), up_from = "trial.lab_frame.up";
  } else {
    if (usable.empty()) cx.fail("trial.lab_frame.up", "auto takes the vertical from the force plates' normal, and " + path + " has no plate gaitid can convert: give up: +z (or the lab's vertical axis)");
    std::map<int, int> votes;
    for (std::size_t p : usable) ++votes[f.plates[p].up_axis];
    const int ax = std::max_element(votes.begin(), votes.end(), [](auto& a, auto& b) { return a.second < b.second; })->first;
    up = Vector3d::Zero(), up[ax] = 1.0, up_from = "the plates' normal";
  }
  const std::string hip_mid = [&] {
    const std::string r = role_of("hip_r"), l = role_of("hip_l");
    return r.empty() ? l : l.empty() ? r : r + "+" + l;
  }();
  double travel = kNaN;
  Vector3d fwd;
  std::string fwd_from;
  if (s.c3d_forward != "auto") {
    fwd = axis_vector(s.c3d_forward), fwd_from = "trial.lab_frame.forward";
    if (std::abs(fwd.dot(up)) > 0.5) cx.fail("trial.lab_frame.forward", s.c3d_forward + " lies along the vertical (" + axis_name(up) + ", " + up_from + ")");
  } else {
    // Overground: the pelvis travels; on a treadmill it stays and the feet point forward.
    const auto hips = lab_trajectory(f, hip_mid);
    std::size_t a = 0, b = hips.size();
    while (a < hips.size() && !hips[a].allFinite()) ++a;
    while (b > a && !hips[b - 1].allFinite()) --b;
    Vector3d d = Vector3d::Zero();
    if (b > a + 1) d = hips[b - 1] - hips[a];
    d -= d.dot(up) * up;
    travel = d.norm();
    if (travel > 0.5) {
      fwd_from = "the pelvis markers' travel (" + fixed3(travel) + " m)";
    } else {
      d.setZero();
      for (const std::string side : {"r", "l"}) {
        const std::string h = role_of("heel_" + side), m = !role_of("met_" + side).empty() ? role_of("met_" + side) : role_of("toe_" + side);
        if (h.empty() || m.empty()) continue;
        const auto H = lab_trajectory(f, h), M = lab_trajectory(f, m);
        for (std::size_t k = 0; k < f.frames; ++k)
          if ((M[k] - H[k]).allFinite()) d += M[k] - H[k];
      }
      d -= d.dot(up) * up;
      fwd_from = "the heel -> metatarsal marker direction (the pelvis travels " + fixed3(travel) + " m: a treadmill)";
    }
    if (!(d.norm() > 0)) cx.fail("trial.lab_frame.forward", "auto: neither the pelvis markers nor the foot markers give a direction of progression in " + path + ": give forward: +x (or the lab's axis)");
    Eigen::Index i;
    d.cwiseAbs().maxCoeff(&i);
    fwd = Vector3d::Zero(), fwd[i] = d[i] < 0 ? -1.0 : 1.0;
    if (std::abs(fwd.dot(up)) > 0.5) cx.fail("trial.lab_frame.forward", "auto found the progression along the vertical " + axis_name(up) + ": give forward:");
  }
  double floor = 0;
  std::string floor_from = "trial.floor_y";
  if (s.has_floor_y) {
    floor = s.floor_y;
  } else if (!usable.empty()) {
    double sum_h = 0;
    for (std::size_t p : usable)
      for (const auto& c : f.plates[p].corners) sum_h += c.dot(up);
    floor = sum_h / (4.0 * static_cast<double>(usable.size()));
    floor_from = "the plates' surface";
  } else {
    floor_from = "the lab origin (no plate; trial.floor_y sets it)";
  }
  auto to_plane = [&](const Vector3d& p) { return Vector2d(p.dot(fwd), p.dot(up) - floor); };
  // ---- sagittal markers, short gaps filled
  std::vector<double> time(f.frames);
  for (std::size_t k = 0; k < f.frames; ++k) time[k] = f.frame_time(k);
  SagittalMarkers m;
  m.time = time;
  {
    std::set<std::string> labels;
    for (const auto& [key, role] : s.markers)
      for (const auto& n : split_plus(role)) labels.insert(n);
    io::Table t;
    t.source = path;
    t.time = time;
    for (const auto& n : labels) {
      const int idx = f.point_index(n);
      std::vector<double> x(f.frames), y(f.frames);
      for (std::size_t k = 0; k < f.frames; ++k) {
        const Vector2d q = to_plane(f.point(k, static_cast<std::size_t>(idx)));
        x[k] = q.x(), y[k] = q.y();
      }
      t.names.push_back(n + ".x"), t.units.push_back("m"), t.columns.push_back(std::move(x));
      t.names.push_back(n + ".y"), t.units.push_back("m"), t.columns.push_back(std::move(y));
    }
    try {
      for (const auto& g : io::fill_gaps(t, s.max_gap_s))
        if (g.column.size() > 2 && g.column.compare(g.column.size() - 2, 2, ".x") == 0)
          G.push_back(path + ": marker " + g.column.substr(0, g.column.size() - 2) + ": " + std::to_string(g.count) + " frames " +
                      fixed3(g.t_start) + "-" + fixed3(g.t_end) + " s filled linearly (bridging " + fixed3(g.span) + " s)");
    } catch (const io::ReadError&) {
      // longer gaps stay NaN: the angles are NaN there and the stance window must not need them
    }
    for (const auto& n : labels) {
      const auto& x = t[n + ".x"];
      const auto& y = t[n + ".y"];
      std::vector<Vector2d> v(f.frames);
      for (std::size_t k = 0; k < f.frames; ++k) v[k] = Vector2d(x[k], y[k]);
      m.points[n] = std::move(v);
    }
  }
  MarkerRoles roles;
  roles.right = {role_of("hip_r"), role_of("knee_r"), role_of("ankle_r"), role_of("heel_r"), role_of("met_r"), role_of("toe_r")};
  roles.left = {role_of("hip_l"), role_of("knee_l"), role_of("ankle_l"), role_of("heel_l"), role_of("met_l"), role_of("toe_l")};
  roles.shoulders = role_of("shoulders");
  // ---- plates: contacts, each given to a foot
  std::vector<double> at(f.analog_samples());
  for (std::size_t k = 0; k < at.size(); ++k) at[k] = f.analog_time(k);
  std::vector<PlateContact> contacts;
  for (std::size_t p : usable) {
    const auto& pl = f.plates[p];
    std::vector<double> fn(at.size());
    double peak = 0;
    for (std::size_t k = 0; k < at.size(); ++k) fn[k] = pl.force[k].dot(up), peak = std::max(peak, fn[k]);
    const auto ws = io::detect_stance(at, fn, s.events);
    if (ws.empty()) N.push_back("plate " + std::to_string(p + 1) + " carries no load (peak normal force " + fmt(peak) + " N, contact from " + fmt(s.events.on_threshold) + " N)");
    for (const auto& w : ws) {
      PlateContact c;
      c.plate = p;
      c.window = w;
      contacts.push_back(c);
    }
  }
  for (auto& c : contacts) {
    const auto& pl = f.plates[c.plate];
    auto given = [&](const std::string& side) {
      auto it = s.c3d_plates.find(side);
      return it != s.c3d_plates.end() && std::find(it->second.begin(), it->second.end(), static_cast<int>(c.plate + 1)) != it->second.end();
    };
    for (int side = 0; side < 2; ++side) {
      const LegMarkerRoles& r = side == 0 ? roles.right : roles.left;
      const std::string fore = !r.metatarsal.empty() ? r.metatarsal : r.toe_tip;
      if (r.heel.empty() || fore.empty()) continue;
      const auto H = lab_trajectory(f, r.heel), M = lab_trajectory(f, fore);
      double sd = 0;
      int n = 0;
      for (std::size_t k = c.window.first; k <= c.window.last && k < at.size(); k += std::max<std::size_t>(1, f.analog_per_frame)) {
        const std::size_t fr = std::min(f.frames - 1, k / std::max<std::size_t>(1, f.analog_per_frame));
        const double d = segment_distance(pl.cop[k], H[fr], M[fr], up);
        if (std::isfinite(d)) sd += d, ++n;
      }
      c.distance[side] = n ? sd / n : kNaN;
    }
    if (given("r") || given("l")) {
      c.side = given("r") ? "r" : "l";
      const int me = c.side == "r" ? 0 : 1;
      if (std::isfinite(c.distance[me]) && std::isfinite(c.distance[1 - me]) && c.distance[me] > 0.1 && c.distance[me] > c.distance[1 - me])
        W.push_back(cx.path + ": trial.plates gives plate " + std::to_string(c.plate + 1) + " (" + fixed3(c.window.start) + "-" + fixed3(c.window.end) + " s) to the " +
                    side_name(c.side) + " foot, but its COP lies " + fixed3(c.distance[me]) + " m from that foot's heel-metatarsal line and " +
                    fixed3(c.distance[1 - me]) + " m from the other's: check the plate numbers");
    } else if (!s.c3d_plates.empty()) {
      c.side = "";
    } else if (std::isfinite(c.distance[0]) || std::isfinite(c.distance[1])) {
      c.side = !std::isfinite(c.distance[1]) || (std::isfinite(c.distance[0]) && c.distance[0] <= c.distance[1]) ? "r" : "l";
    }
    N.push_back("plate " + std::to_string(c.plate + 1) + ": " + fixed3(c.window.start) + "-" + fixed3(c.window.end) + " s " +
                (c.side.empty() ? std::string("not assigned to a foot") : side_name(c.side) + " foot") +
                (c.window.complete() ? "" : " (touches the start or end of the recording)") + "; mean COP distance from the heel-metatarsal line: right " +
                (std::isfinite(c.distance[0]) ? fixed3(c.distance[0]) + " m" : std::string("-")) + ", left " +
                (std::isfinite(c.distance[1]) ? fixed3(c.distance[1]) + " m" : std::string("-")) +
                (s.c3d_plates.empty() ? "" : " (trial.plates)"));
  }
  // A plate the config assigns must carry a load.
  for (const auto& [side, plates] : s.c3d_plates)
    for (int p : plates) {
      if (p > static_cast<int>(f.plates.size()))
        cx.fail("trial.plates." + side, "plate " + std::to_string(p) + " does not exist: " + path + " has " + std::to_string(f.plates.size()) + " force plates");
      if (!f.plates[p - 1].supported) cx.fail("trial.plates." + side, "plate " + std::to_string(p) + " of " + path + " cannot be converted: " + f.plates[p - 1].note);
      if (std::none_of(contacts.begin(), contacts.end(), [&](const PlateContact& c) { return static_cast<int>(c.plate) + 1 == p; }))
        cx.fail("trial.plates." + side, "plate " + std::to_string(p) + " of " + path + " carries no load (no contact reaches " + fmt(s.events.on_threshold) +
                                           " N of normal force): a plate with no load cannot give the " + side_name(side) + " foot's force");
    }
  // Per side and analog sample: the assigned contacts' force and their force-weighted COP (lab frame).
  const std::size_t ns = at.size();
  std::map<std::string, std::vector<Vector3d>> side_force, side_cop_w;
  std::map<std::string, std::vector<double>> side_fn;
  for (const std::string side : {"r", "l"}) {
    side_force[side].assign(ns, Vector3d::Zero());
    side_cop_w[side].assign(ns, Vector3d::Zero());
    side_fn[side].assign(ns, 0.0);
  }
  for (const auto& c : contacts) {
    if (c.side.empty()) continue;
    const auto& pl = f.plates[c.plate];
    const std::size_t end = c.window.ends_in_contact ? ns - 1 : std::min(ns - 1, c.window.last);
    for (std::size_t k = c.window.first; k <= end; ++k) {
      side_force[c.side][k] += pl.force[k];
      const double fn = pl.force[k].dot(up);
      if (pl.cop[k].allFinite() && fn > 0) side_cop_w[c.side][k] += fn * pl.cop[k], side_fn[c.side][k] += fn;
    }
  }
  // On the frames: the mean over the analog samples within half a frame of each frame's time.
  const std::size_t spf = std::max<std::size_t>(1, f.analog_per_frame);
  std::map<std::string, std::vector<double>> grf_x, grf_y, cop_x;
  for (const std::string side : {"r", "l"}) {
    auto& gx = grf_x[side];
    auto& gy = grf_y[side];
    auto& cpx = cop_x[side];
    gx.assign(f.frames, 0.0), gy.assign(f.frames, 0.0), cpx.assign(f.frames, kNaN);
    for (std::size_t k = 0; k < f.frames; ++k) {
      const long c0 = static_cast<long>(k * spf), h = static_cast<long>(spf / 2);
      const long a = std::max(0L, c0 - h), b = std::min(static_cast<long>(ns) - 1, c0 + static_cast<long>(spf) - 1 - h);
      if (b < a) continue;
      Vector3d F = Vector3d::Zero(), Cw = Vector3d::Zero();
      double fw = 0;
      for (long j = a; j <= b; ++j) F += side_force[side][j], Cw += side_cop_w[side][j], fw += side_fn[side][j];
      F /= static_cast<double>(b - a + 1);
      gx[k] = F.dot(fwd), gy[k] = F.dot(up);
      if (fw > 0 && gy[k] > s.events.off_threshold) cpx[k] = (Cw / fw).dot(fwd);
    }
  }
  // ---- body mass: the config's, or the quiet-standing force
  double mass = s.mass;
  if (s.has_standing) {
    double sw = 0;
    int n = 0;
    for (std::size_t k = 0; k < ns; ++k) {
      if (at[k] < s.standing[0] || at[k] > s.standing[1]) continue;
      double t = 0;
      for (std::size_t p : usable) t += f.plates[p].force[k].dot(up);
      sw += t, ++n;
    }
    if (n == 0) cx.fail("trial.standing", "no analog sample of " + path + " in [" + fixed3(s.standing[0]) + ", " + fixed3(s.standing[1]) + "] s (the file runs " + fixed3(at.empty() ? 0 : at.front()) + "-" + fixed3(at.empty() ? 0 : at.back()) + " s)");
    const double ms = sw / n / kG;
    if (!(ms > 1.0)) cx.fail("trial.standing", "the plates carry " + fmt(sw / n) + " N on average in [" + fixed3(s.standing[0]) + ", " + fixed3(s.standing[1]) + "] s: nobody stands on them");
    if (mass > 0) {
      if (std::abs(mass - ms) > 0.1 * ms)
        W.push_back(cx.path + ": trial.subject.mass " + fmt(mass) + " kg disagrees with the quiet-standing force by " +
                    fmt(100 * (mass - ms) / ms, 3) + " % (" + fmt(sw / n) + " N = " + fmt(ms) + " kg over " + fixed3(s.standing[0]) + "-" +
                    fixed3(s.standing[1]) + " s of " + path + "); the config's mass is used");
    } else {
      mass = ms;
    }
    if (sum) sum->facts.push_back({"standing", fmt(sw / n) + " N on the plates over " + fixed3(s.standing[0]) + "-" + fixed3(s.standing[1]) + " s = " + fmt(ms) + " kg"});
  }
  // ---- subject: segments and feet from the markers
  double H = s.height;
  if (!(H > 0)) {
    const LegMarkerRoles& r = roles.side(s.stance_side);
    H = height_from_leg(m, r.hip, r.knee, r.ankle);
    if (!(H > 0.5 && H < 2.6)) cx.fail("trial.subject.height", "not given, and the leg markers give " + fmt(H) + " m (Winter's ratios): give height:");
  }
  AnthropometryReport rep;
  try {
    rep = anthropometry_from_markers(m, roles, mass, H);
  } catch (const std::invalid_argument& e) {
    cx.fail("trial.markers", std::string(e.what()) + " in " + path);
  }
  identify::Trial full;
  full.name = s.name;
  full.provenance = "measured: " + path + " (C3D markers and force plates; ankle moments: gaitid inverse dynamics)";
  full.time = time;
  full.subject = rep.anthropometry;
  core::Anthropometry& a = full.subject;
  TrialSpec sub = s;
  sub.height = H;
  sub.mass = mass;
  apply_subject(sub, a);
  // ---- angles, inverse dynamics
  const MarkerAngles ang = joint_angles(m, roles, AngleOptions::for_model(a));
  identify::Trial kin = full;
  for (const auto& [c, map] : s.columns) {
    if (map.from_markers) {
      auto it = ang.coordinates.find(c);
      if (it == ang.coordinates.end())
        cx.fail("trial.columns." + c, "the markers named in trial.markers do not give " + c + " (its segment's roles are missing): name them or give {constant: X}");
      kin.coordinates[c] = it->second;
    } else {
      kin.coordinates[c].assign(time.size(), map.value);
    }
  }
  for (const std::string side : {"r", "l"}) kin.grf_x[side] = grf_x[side], kin.grf_y[side] = grf_y[side], kin.cop_x[side] = cop_x[side];
  // The COP registered to the model's foot. The planar chain puts the hip at the pelvis point (the
  // mid-point of both hip markers) and uses one thigh and one shank length for both legs, so the
  // model's ankle lies centimetres from the ankle markers when the pelvis rotates about the vertical;
  // the ankle moment needs the COP where it lies against the foot: each side's COP is shifted by
  // (model ankle - ankle markers), horizontally and vertically (cop_y), frame by frame.
  for (const std::string side : {"r", "l"}) {
    const LegMarkerRoles& r = roles.side(side);
    if (r.ankle.empty() || !kin.coordinates.count("hip_" + side) || !kin.coordinates.count("knee_" + side) ||
        !kin.coordinates.count("pelvis_tx") || !kin.coordinates.count("pelvis_ty"))
      continue;
    const auto ank = m.trajectory(r.ankle);
    const auto& hip = kin.coordinates.at("hip_" + side);
    const auto& knee = kin.coordinates.at("knee_" + side);
    const auto& px = kin.coordinates.at("pelvis_tx");
    const auto& py = kin.coordinates.at("pelvis_ty");
    std::vector<double> cy(time.size(), kNaN);
    double shift_sum = 0, shift_max = 0;
    int n = 0;
    for (std::size_t k = 0; k < time.size(); ++k) {
      const double th = hip[k], ts = hip[k] + knee[k];
      const Vector2d model_ankle(px[k] + a.thigh_length * std::sin(th) + a.shank_length * std::sin(ts),
                                 py[k] - a.thigh_length * std::cos(th) - a.shank_length * std::cos(ts));
      const Vector2d d = model_ankle - ank[k];
      if (!d.allFinite() || !std::isfinite(kin.cop_x[side][k])) continue;
      kin.cop_x[side][k] += d.x();
      cy[k] = d.y();
      shift_sum += d.norm(), shift_max = std::max(shift_max, d.norm()), ++n;
    }
    kin.cop_y[side] = cy;
    if (n > 0)
      N.push_back(side_name(side) + " COP registered to the model's ankle (the planar chain's ankle against the ankle markers): shifted by " +
                  fixed3(1e3 * shift_sum / n) + " mm on average, at most " + fixed3(1e3 * shift_max) + " mm, over " + std::to_string(n) + " loaded frames");
  }
  // The stance windows: complete contacts of the stance side on the plates.
  std::map<std::string, Windows> plate_windows;
  for (const auto& c : contacts)
    if (!c.side.empty() && c.window.complete()) plate_windows[c.side].push_back({c.window.start, c.window.end});
  for (auto& [k, w] : plate_windows) std::sort(w.begin(), w.end());
  const Windows chosen = select_windows(cx, s, plate_windows[s.stance_side], path + " (force plates)");
  // A stance window needs its markers: all-NaN there is an error naming the marker.
  for (const auto& w : chosen)
    for (const auto& [key, role] : s.markers) {
      if (key.size() > 2 && key.compare(key.size() - 2, 2, "_" + std::string(s.stance_side == "r" ? "l" : "r")) == 0) continue;
      for (const auto& n : split_plus(role)) {
        std::size_t ok = 0, in = 0;
        for (std::size_t k = 0; k < time.size(); ++k)
          if (time[k] >= w[0] && time[k] <= w[1]) ++in, ok += m.points.at(n)[k].allFinite();
        if (ok == 0)
          cx.fail("trial.markers." + key, "marker '" + n + "' of " + path + " has no valid sample in the " + side_name(s.stance_side) +
                                              " stance window " + fixed3(w[0]) + "-" + fixed3(w[1]) + " s (" + std::to_string(in) + " frames, all missing)");
      }
    }
  const core::Model model = core::build_gait_model(a, core::ContactParams{}, core::ContactParams{});
  InverseDynamicsOptions io_opt;
  io_opt.cutoff_hz = io_opt.grf_cutoff_hz = s.smoothing_hz;
  io_opt.load_threshold = s.events.off_threshold;
  // The smoothing splines need finite samples: inverse dynamics runs over the frames where every
  // marker-driven coordinate is finite (the longest such stretch holding the chosen windows).
  std::size_t k0 = 0, k1 = time.size();
  {
    std::vector<bool> ok(time.size(), true);
    for (const auto& [c, v] : kin.coordinates)
      for (std::size_t k = 0; k < v.size(); ++k) ok[k] = ok[k] && std::isfinite(v[k]);
    const double need0 = chosen.empty() ? time.front() : chosen.front()[0], need1 = chosen.empty() ? time.back() : chosen.back()[1];
    std::size_t best0 = 0, best1 = 0;
    for (std::size_t i = 0; i < ok.size();) {
      if (!ok[i]) { ++i; continue; }
      std::size_t j = i;
      while (j < ok.size() && ok[j]) ++j;
      const bool holds = time[i] <= need0 + 1e-9 && time[j - 1] >= need1 - 1e-9;
      if (holds || (best1 == best0 && j - i > best1 - best0)) best0 = i, best1 = j;
      if (holds) break;
      i = j;
    }
    if (best1 < best0 + 4 || !(time[best0] <= need0 + 1e-9 && time[best1 - 1] >= need1 - 1e-9)) {
      std::string which;
      for (const auto& [c, v] : kin.coordinates)
        for (std::size_t k = 0; k < v.size(); ++k)
          if (time[k] >= need0 && time[k] <= need1 && !std::isfinite(v[k])) { which += (which.empty() ? "" : ", ") + c; break; }
      cx.fail("trial.markers", "the marker angles are missing (NaN after filling gaps up to trial.max_gap_s = " + fmt(s.max_gap_s) + " s) inside the stance window " +
                                   fixed3(need0) + "-" + fixed3(need1) + " s of " + path + ": " + which);
    }
    k0 = best0, k1 = best1;
    if (k0 > 0 || k1 < time.size())
      N.push_back("the marker angles are complete over " + fixed3(time[k0]) + "-" + fixed3(time[k1 - 1]) + " s of the recording's " + fixed3(time.front()) + "-" +
                  fixed3(time.back()) + " s: the trial keeps those frames");
  }
  auto cut = [&](std::vector<double> v) { return std::vector<double>(v.begin() + static_cast<long>(k0), v.begin() + static_cast<long>(k1)); };
  kin.time = cut(kin.time);
  for (auto& [c, v] : kin.coordinates) v = cut(v);
  for (auto* mp : {&kin.grf_x, &kin.grf_y, &kin.cop_x, &kin.cop_y})
    for (auto& [c, v] : *mp) v = cut(v);
  InverseDynamicsResult id;
  try {
    id = inverse_dynamics(model, kin, io_opt);
  } catch (const std::invalid_argument& e) {
    cx.fail("trial", std::string("inverse dynamics of ") + path + ": " + e.what());
  }
  full.time = kin.time;
  for (const auto& [c, map] : s.columns) {
    if (map.from_markers) full.coordinates[c] = id.q.at(c);
    else full.coordinates[c].assign(full.time.size(), map.value);
  }
  for (const std::string side : {"r", "l"})
    if (s.columns.at("mtp_" + side).from_floor) mtp_from_floor(a, full.coordinates, full.time.size(), side, sum);
  for (const auto& [side, mm] : s.moments) full.ankle_moment[side] = id.tau.at("ankle_" + side);
  full.grf_x = kin.grf_x, full.grf_y = kin.grf_y, full.cop_x = kin.cop_x, full.cop_y = kin.cop_y;
  // ---- steps off the plates, from the markers; the belt
  std::map<std::string, Windows> marker_windows;
  io::MarkerStanceOptions mo = s.marker_events;
  if (s.belt_mode == "none") mo.belt_speed = 0.0;  // overground: the floor stands still
  for (const std::string side : {"r", "l"}) {
    const LegMarkerRoles& r = roles.side(side);
    const std::string fore = !r.toe_tip.empty() ? r.toe_tip : r.metatarsal;
    if (r.heel.empty() || fore.empty()) continue;
    const auto hp = m.trajectory(r.heel), tp = m.trajectory(fore);
    std::vector<double> hx, hy, tx, ty;
    for (std::size_t k = 0; k < time.size(); ++k) hx.push_back(hp[k].x()), hy.push_back(hp[k].y()), tx.push_back(tp[k].x()), ty.push_back(tp[k].y());
    try {
      for (const auto& w : io::detect_stance_markers(time, hx, hy, tx, ty, mo)) {
        bool on_plate = false;
        for (const auto& c : contacts)
          if (c.side == side && c.window.start < w.end && c.window.end > w.start) on_plate = true;
        if (!on_plate) marker_windows[side].push_back({w.start, w.end});
      }
    } catch (const std::invalid_argument&) {
    }
  }
  double belt = 0.0;
  std::string belt_text = "0 m/s (overground: the floor stands still)";
  if (s.belt_mode == "value") {
    belt = s.belt_value, belt_text = fixed3(belt) + " m/s (config)";
  } else if (s.belt_mode == "auto") {
    const auto hp = m.trajectory(roles.side(s.stance_side).heel);
    std::vector<double> v;
    for (const auto& w : plate_windows[s.stance_side]) {
      const double lo = w[0] + 0.25 * (w[1] - w[0]), hi = w[1] - 0.25 * (w[1] - w[0]);
      for (std::size_t i = 1; i + 1 < time.size(); ++i)
        if (time[i] >= lo && time[i] <= hi) v.push_back((hp[i + 1].x() - hp[i - 1].x()) / (time[i + 1] - time[i - 1]));
    }
    belt = median(v);
    if (!std::isfinite(belt)) cx.fail("trial.belt_speed", "auto: no heel-marker samples inside a complete stance window on the plates");
    belt_text = fixed3(belt) + " m/s (median " + side_name(s.stance_side) + " heel-marker velocity over the middle half of its stance windows on the plates)";
  }
  full.belt_speed.assign(full.time.size(), belt);
  // The other foot off the plates during a chosen stance: its force is not measured there.
  const std::string other = s.stance_side == "r" ? "l" : "r";
  for (const auto& w : chosen)
    for (const auto& mw : marker_windows[other]) {
      const double a0 = std::max(w[0], mw[0]), a1 = std::min(w[1], mw[1]);
      if (a1 > a0)
        N.push_back("the " + side_name(other) + " foot stands off the plates " + fixed3(mw[0]) + "-" + fixed3(mw[1]) + " s (markers), " +
                    fixed3(a0) + "-" + fixed3(a1) + " s of it inside the " + side_name(s.stance_side) +
                    " stance: its ground force there is not measured (zero in the trial's grf_y." + other + ")");
    }
  if (sum) {
    sum->files = {{"c3d", path}};
    sum->facts.push_back({"sampling", "markers " + fmt(f.point_rate) + " Hz (" + std::to_string(f.point_count()) + ", " + std::to_string(f.frames) +
                                          " frames, " + fixed3(time.front()) + "-" + fixed3(time.back()) + " s, units " + f.point_units + "), analog " +
                                          fmt(f.analog_rate) + " Hz, " + std::to_string(f.plates.size()) + " force plates"});
    sum->facts.push_back({"lab frame", "model x = lab " + axis_name(fwd) + " (" + fwd_from + "), model y = lab " + axis_name(up) + " (" + up_from +
                                           "), floor at " + fixed3(floor) + " m (" + floor_from + ")"});
    sum->facts.push_back({"belt speed", belt_text});
    std::string src;
    for (const auto& [k, v] : rep.source) src += (src.empty() ? "" : "; ") + k + ": " + v;
    sum->facts.push_back({"segment sources", src + (s.height > 0 ? "" : "; height from the leg markers (Winter's ratios): " + fixed3(H) + " m")});
    for (const auto& [side, mm] : s.moments) {
      double lo = 1e300, hi = -1e300;
      for (std::size_t i = 0; i < full.time.size(); ++i)
        for (const auto& w : plate_windows[side])
          if (full.time[i] >= w[0] && full.time[i] <= w[1] && std::isfinite(full.ankle_moment[side][i]))
            lo = std::min(lo, full.ankle_moment[side][i]), hi = std::max(hi, full.ankle_moment[side][i]);
      if (lo <= hi)
        sum->facts.push_back({"ankle moment " + side, "gaitid planar inverse dynamics (" + fmt(io_opt.cutoff_hz) +
                                                          " Hz smoothing of the marker angles and plate forces): " + fmt(lo, 4) + " to " + fmt(hi, 4) +
                                                          " N.m over its stance on the plates (+ dorsiflexing)"});
    }
    for (const std::string side : {"r", "l"}) {
      Windows all = plate_windows[side];
      for (const auto& w : marker_windows[side]) all.push_back(w);
      std::sort(all.begin(), all.end());
      if (!all.empty()) sum->stance[side] = all;
      if (!marker_windows[side].empty())
        N.push_back(side_name(side) + " stance off the plates (heel and toe markers): " + windows_text(marker_windows[side]));
    }
    sum->stance_source = "force plates' vertical force (on " + fmt(s.events.on_threshold) + " N, off " + fmt(s.events.off_threshold) +
                         " N), each contact to the foot nearest its COP; steps off the plates from the " + marker_events_text(s);
    for (const auto& e : f.events)
      if (e.label == "RTO" || e.label == "LTO" || e.label == "Foot Off")
        N.push_back("event in the file: " + (e.context.empty() ? "" : e.context + " ") + e.label + " " + fixed3(e.time) + " s");
    describe_subject(a, sum);
  }
  return cut_windows(cx, s, full, chosen);
}

std::vector<identify::Trial> load(const SpecContext& cx, const TrialSpec& s, TrialSummary* sum) { return load_c3d(cx, s, sum); }
}  // namespace

TrialFormat c3d_format() {
  TrialFormat f;
  f.name = "c3d";
  f.description = "a lab's C3D file: markers (roles per side) and force plates (types 1-4); angles, segments and feet from the markers, ankle moments from gaitid's inverse dynamics";
  f.roles = {"c3d"};
  f.defaults = defaults;
  f.check = check;
  f.load = load;
  return f;
}

}  // namespace gaitid::lab
