#include "gaitid/lab/stance_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "gaitid/core/kinematics.hpp"
#include "gaitid/core/workspace.hpp"
#include "lab_util.hpp"

namespace gaitid::lab {

using namespace detail;
using core::gait::kCoordinateNames;

core::Model kinematic_model(const core::Anthropometry& a) { return core::build_gait_model(a, {}, {}, 22.5); }

Eigen::VectorXd q_at(const std::map<std::string, std::vector<double>>& C, std::size_t i) {
  Eigen::VectorXd q(core::gait::kNumCoords);
  for (int j = 0; j < core::gait::kNumCoords; ++j) q(j) = C.at(kCoordinateNames[static_cast<std::size_t>(j)])[i];
  return q;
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
                          const std::vector<double>& time, const std::map<std::string, Windows>& stance,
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
void pelvis_tilt_double_support(const SpecContext& cx, const core::Anthropometry& a, std::map<std::string, std::vector<double>>& C,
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
void pelvis_on_stance_foot(const SpecContext& cx, const core::Anthropometry& a, std::map<std::string, std::vector<double>>& C,
                           const std::vector<double>& time, const std::map<std::string, std::vector<double>>& grf_y,
                           TrialSummary* sum, const std::string& side_only, const Windows& side_windows) {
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

}  // namespace gaitid::lab
