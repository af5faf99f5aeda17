#include "gaitid/lab/lab_compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "gaitid/io/error.hpp"
#include "gaitid/io/events.hpp"
#include "gaitid/io/gatk2d.hpp"
#include "gaitid/io/mat5.hpp"
#include "gaitid/io/opensim.hpp"
#include "gaitid/io/osim.hpp"
#include "gaitid/io/table.hpp"
#include "gaitid/lab/gatk2d_data.hpp"
#include "gaitid/lab/smoothing.hpp"

namespace gaitid::lab {

using identify::Trial;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = 180.0 / M_PI;

std::vector<double> scaled(const std::vector<double>& v, double s, double offset = 0.0) {
  std::vector<double> o(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) o[i] = s * v[i] + offset;
  return o;
}

/// Keeps samples inside any of the windows, NaN elsewhere.
std::vector<double> masked(const std::vector<double>& t, const std::vector<double>& v,
                           const std::vector<std::pair<double, double>>& windows) {
  std::vector<double> o(v.size(), kNaN);
  for (std::size_t i = 0; i < v.size(); ++i)
    for (const auto& w : windows)
      if (t[i] >= w.first && t[i] <= w.second) o[i] = v[i];
  return o;
}

JointRow make_row(const std::string& joint, const std::vector<double>& t, const std::vector<double>& ours,
                  const std::vector<double>& ref, const std::vector<std::pair<double, double>>& windows) {
  JointRow r;
  r.joint = joint;
  const auto a = masked(t, ours, windows), b = masked(t, ref, windows);
  r.a = agreement(a, b);
  for (std::size_t i = 0; i < b.size(); ++i)
    if (std::isfinite(b[i]) && std::isfinite(a[i])) r.ref_peak = std::max(r.ref_peak, std::abs(b[i]));
  return r;
}

std::string window_text(const std::vector<std::pair<double, double>>& w) {
  std::string s;
  char buf[64];
  for (const auto& p : w) {
    std::snprintf(buf, sizeof buf, "%s%.2f-%.2f", s.empty() ? "" : ", ", p.first, p.second);
    s += buf;
  }
  return s + " s";
}

}  // namespace

const JointRow& Comparison::row(const std::string& joint) const {
  for (const auto& r : rows)
    if (r.joint == joint) return r;
  throw std::invalid_argument("comparison '" + trial + "': no joint " + joint);
}

std::string format_comparison(const Comparison& c) {
  std::ostringstream o;
  o << c.trial << " vs " << c.reference << ", " << c.unit << ", window " << c.t0 << "-" << c.t1 << " s\n";
  char buf[200];
  std::snprintf(buf, sizeof buf, "  %-6s %10s %12s %10s %8s\n", "joint", "RMSE", "correlation", "|ref|max", "samples");
  o << buf;
  for (const auto& r : c.rows) {
    std::snprintf(buf, sizeof buf, "  %-6s %10.4f %12.4f %10.4f %8zu\n", r.joint.c_str(), r.a.rmse, r.a.correlation,
                  r.ref_peak, r.a.samples);
    o << buf;
  }
  return o.str();
}

// ---------------------------------------------------------------- gatk_2d
Gatk2dResult compare_gatk2d(const std::string& dir, const CompareOptions& opt) {
  const std::string raw_path = dir + "/rawdata.txt", ref_path = dir + "/refresults.mat";
  const io::Table raw = io::read_gatk2d(raw_path);
  const io::Mat5File mat = io::read_mat5(ref_path);
  const io::MatArray& ref = mat.get("refresults");
  if (ref.rows() != raw.rows() || ref.cols() != 15)
    throw io::ReadError(ref_path, "variable 'refresults'", std::to_string(raw.rows()) + " x 15 (one row per rawdata sample)",
                        std::to_string(ref.rows()) + " x " + std::to_string(ref.cols()));
  const double mass = 67.2;  // subject 7 of the HBM paper, as the toolkit's own test uses
  SagittalMarkers m;
  m.time = raw.time;
  for (const char* name : {"RSHO", "RGTRO", "RLEK", "RLM", "RHEE", "RMT5"})
    if (!add_gatk2d_marker(raw, name, 0.0, m)) throw io::ReadError(raw_path, "marker " + std::string(name), "columns .PosX and .PosY", "none");
  const MarkerRoles roles = MarkerRoles::gatk_2d();
  // No stature is given: estimate it from the leg (Winter's 0.245 H thigh, 0.246 H shank); it is
  // used only for the parts markers cannot give (the toes).
  const double H = height_from_leg(m, "RGTRO", "RLEK", "RLM");
  AnthropometryReport rep = anthropometry_from_markers(m, roles, mass, H);
  Gatk2dResult out;
  out.subject = rep.anthropometry;
  out.subject_source = rep.source;
  // Angles with the model's offsets (lumbar pin) for dynamics; the HAT line from the hip marker for
  // the reference's hip angle (thigh against the trunk line RSHO-RGTRO).
  const MarkerAngles ang = joint_angles(m, roles, AngleOptions::for_model(out.subject));
  const MarkerAngles ang0 = joint_angles(m, roles, AngleOptions{});
  Trial& tr = out.trial;
  tr.name = "gatk_2d";
  tr.provenance = raw_path;
  tr.subject = out.subject;
  tr.time = raw.time;
  tr.coordinates = ang.coordinates;
  const Gatk2dPlate fp = gatk2d_plate(raw, "FP2", 0.0);  // the same reading as the gatk2d trial loader, floor at y = 0
  const auto& fy = fp.fy;
  tr.grf_x["r"] = fp.fx, tr.grf_y["r"] = fp.fy, tr.cop_x["r"] = fp.cop_x;
  for (const auto& w : io::detect_stance(raw.time, fy))
    if (w.complete()) out.stance.emplace_back(w.start, w.end);
  tr.stance_side = "r";
  if (!out.stance.empty()) tr.stance_start = out.stance[0].first, tr.stance_end = out.stance[0].second;

  const core::Model model = core::build_gait_model(out.subject, core::ContactParams{}, core::ContactParams{});
  InverseDynamicsOptions io_opt;
  io_opt.cutoff_hz = opt.cutoff_hz;
  io_opt.grf_cutoff_hz = opt.grf_cutoff_hz;
  const InverseDynamicsResult id = inverse_dynamics(model, tr, io_opt);

  const auto& t = raw.time;
  const double lo = t.front() + opt.edge_s, hi = t.back() - opt.edge_s;
  const std::vector<std::pair<double, double>> whole{{lo, hi}};
  std::vector<std::pair<double, double>> stance;
  for (const auto& w : out.stance) {
    const double a = std::max(w.first, lo), b = std::min(w.second, hi);
    if (b > a) stance.emplace_back(a, b);
  }
  // Reference conventions (leg2d.m): hip = thigh against the trunk line, flexion +; knee flexion +;
  // ankle = -(foot line - shank line) - 90 deg, plantarflexion +; moments with the same signs.
  const auto lumbar0 = smooth_series(t, ang0.coordinates.at("lumbar"), opt.cutoff_hz).x;
  std::vector<double> hip_vs_trunk(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) hip_vs_trunk[i] = id.q.at("hip_r")[i] - lumbar0[i];
  const std::vector<double> ours_ang[3] = {scaled(hip_vs_trunk, kDeg), scaled(id.q.at("knee_r"), -kDeg),
                                           scaled(id.q.at("ankle_r"), -kDeg, -90.0)};
  const std::vector<double> ours_mom[3] = {scaled(id.tau.at("hip_r"), 1.0 / mass), scaled(id.tau.at("knee_r"), -1.0 / mass),
                                           scaled(id.tau.at("ankle_r"), -1.0 / mass)};
  const char* joints[3] = {"hip", "knee", "ankle"};
  for (int pass = 0; pass < 2; ++pass) {
    const auto& w = pass == 0 ? whole : stance;
    Comparison ca{"gatk_2d (" + std::string(pass == 0 ? "trial" : "right stance") + ", " + window_text(w) + ")",
                  "refresults.mat angles", "deg", w.front().first, w.back().second, {}};
    Comparison cm{"gatk_2d (" + std::string(pass == 0 ? "trial" : "right stance") + ", " + window_text(w) + ")",
                  "refresults.mat moments", "N m/kg", w.front().first, w.back().second, {}};
    for (int j = 0; j < 3; ++j) {
      ca.rows.push_back(make_row(joints[j], t, ours_ang[j], scaled(ref.column(static_cast<std::size_t>(j)), kDeg), w));
      cm.rows.push_back(make_row(joints[j], t, ours_mom[j], ref.column(static_cast<std::size_t>(6 + j)), w));
    }
    out.angles.push_back(ca);
    out.moments.push_back(cm);
  }
  return out;
}

// ---------------------------------------------------------------- subject01
Subject01Result compare_subject01(const std::string& dir, const CompareOptions& opt) {
  const std::string ik_path = dir + "/subject01_walk_IK.mot", grf_path = dir + "/subject01_walk_grf.mot",
                    id_path = dir + "/subject01_walk_ID.sto", osim_path = dir + "/subject01.osim";
  const io::StorageData ik = io::read_storage(ik_path);
  const io::StorageData grf = io::read_storage(grf_path);
  const io::StorageData sto = io::read_storage(id_path);
  Subject01Result out;
  const io::OsimModel osim = io::read_osim(osim_path);
  out.leg = osim.r;
  out.osim_mass = osim.total_mass;
  const double mass = 72.6, height = 1.803;
  const double deg = ik.in_degrees ? M_PI / 180.0 : 1.0;
  const auto& t = ik.table.time;
  auto col = [&](const char* name) { return ik.table[name]; };
  // Right stance from the right vertical force.
  for (const auto& w : io::detect_stance(grf.table.time, grf.table["ground_force_vy"]))
    if (w.complete()) {
      out.stance_start = w.start, out.stance_end = w.end;
      break;
    }
  if (!(out.stance_end > out.stance_start))
    throw io::ReadError(grf_path, "column ground_force_vy", "a complete right stance (> 20 N)", "none");
  // Thigh: the femur-to-tibia offset at the mean stance knee angle (the OpenSim knee centre slides
  // by a few mm with flexion; gaitid's thigh is rigid); its small tilt from the femur's y axis goes
  // into the hip angle (and out of the knee angle) so that the shank keeps its orientation.
  double qk = 0.0;
  int nk = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= out.stance_start && t[i] <= out.stance_end) qk += col("knee_angle_r")[i] * deg, ++nk;
  qk /= std::max(1, nk);
  const core::Vec2 knee(out.leg.knee_tx(qk), out.leg.knee_ty(qk));
  const double tilt = std::atan2(knee.x(), -knee.y());
  out.subject = anthropometry_from_height(mass, height);
  out.subject.thigh_length = knee.norm();
  out.subject.shank_length = -out.leg.ankle_y;
  Trial& tr = out.trial;
  tr.name = "subject01";
  tr.provenance = ik_path;
  tr.subject = out.subject;
  tr.time = t;
  const auto& tilt_p = col("pelvis_tilt");
  std::vector<double> px(t.size()), py(t.size()), rot(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    rot[i] = tilt_p[i] * deg;
    const double c = std::cos(rot[i]), s = std::sin(rot[i]);
    const core::Vec2 h(out.leg.hip_x, out.leg.hip_y);
    px[i] = col("pelvis_tx")[i] + c * h.x() - s * h.y();  // gaitid's pelvis origin is the hip centre
    py[i] = col("pelvis_ty")[i] + s * h.x() + c * h.y();
  }
  tr.coordinates["pelvis_tx"] = px;
  tr.coordinates["pelvis_ty"] = py;
  tr.coordinates["pelvis_rot"] = rot;
  tr.coordinates["lumbar"] = scaled(col("lumbar_extension"), deg);
  for (const std::string s : {"r", "l"}) {
    tr.coordinates["hip_" + s] = scaled(col(("hip_flexion_" + s).c_str()), deg, tilt);
    tr.coordinates["knee_" + s] = scaled(col(("knee_angle_" + s).c_str()), deg, -tilt);
    tr.coordinates["ankle_" + s] = scaled(col(("ankle_angle_" + s).c_str()), deg);  // + dorsiflexion in both
    const std::string pre = s == "r" ? "" : "1_";
    std::vector<double> fx(t.size()), fy(t.size()), cx(t.size()), cy(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
      fx[i] = io::interpolate(grf.table.time, grf.table[pre + "ground_force_vx"], t[i]);
      fy[i] = io::interpolate(grf.table.time, grf.table[pre + "ground_force_vy"], t[i]);
      cx[i] = io::interpolate(grf.table.time, grf.table[pre + "ground_force_px"], t[i]);
      cy[i] = io::interpolate(grf.table.time, grf.table[pre + "ground_force_py"], t[i]);
    }
    tr.grf_x[s] = fx, tr.grf_y[s] = fy, tr.cop_x[s] = cx, tr.cop_y[s] = cy;
  }
  tr.stance_side = "r";
  tr.stance_start = out.stance_start, tr.stance_end = out.stance_end;
  const core::Model model = core::build_gait_model(out.subject, core::ContactParams{}, core::ContactParams{});
  InverseDynamicsOptions io_opt;
  io_opt.cutoff_hz = opt.cutoff_hz;
  io_opt.grf_cutoff_hz = opt.opensim_grf_cutoff_hz;
  const InverseDynamicsResult id = inverse_dynamics(model, tr, io_opt);
  const std::vector<std::pair<double, double>> w{{out.stance_start, out.stance_end}};
  Comparison c{"subject01 right leg (right stance, " + window_text(w) + ")", "subject01_walk_ID.sto", "N m/kg",
               out.stance_start, out.stance_end, {}};
  const std::pair<const char*, const char*> joints[3] = {
      {"hip", "hip_flexion_r_moment"}, {"knee", "knee_angle_r_moment"}, {"ankle", "ankle_angle_r_moment"}};
  const char* coords[3] = {"hip_r", "knee_r", "ankle_r"};
  for (int j = 0; j < 3; ++j) {
    std::vector<double> ref(t.size());
    for (std::size_t i = 0; i < t.size(); ++i)
      ref[i] = io::interpolate(sto.table.time, sto.table[joints[j].second], t[i]) / mass;
    c.rows.push_back(make_row(joints[j].first, t, scaled(id.tau.at(coords[j]), 1.0 / mass), ref, w));
  }
  out.moments = c;
  return out;
}

}  // namespace gaitid::lab
