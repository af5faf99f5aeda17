// The stance-geometry calibrations (tools/lab stance_geometry, foot_geometry) on poses whose answer
// is known by hand: a straight standing leg (its foot's sole lies thigh + shank + ankle height below
// the hip), a pelvis tilt error added to a symmetric double-support pose, a sole tilted by a known
// ankle angle, toes pressed into the floor by a known depth.
#include <gtest/gtest.h>

#include <cmath>

#include "gaitid/core/kinematics.hpp"
#include "gaitid/core/workspace.hpp"
#include "gaitid/lab/foot_geometry.hpp"
#include "gaitid/lab/stance_geometry.hpp"
#include "gaitid/test/expect_error.hpp"

using namespace gaitid;
using namespace gaitid::lab;

namespace {
constexpr double H = 1.8;
core::Anthropometry subject() {
  core::Anthropometry a;
  a.mass = 70;
  a.height = H;
  a.foot_r = a.foot_l = anthropometric_foot(H);
  return a;
}
/// n samples of one pose (all coordinates 0 unless set), 0.01 s apart.
Coordinates pose(std::size_t n, const std::map<std::string, double>& set) {
  Coordinates C;
  for (const char* c : core::gait::kCoordinateNames) C[c].assign(n, set.count(c) ? set.at(c) : 0.0);
  return C;
}
std::vector<double> times(std::size_t n) {
  std::vector<double> t;
  for (std::size_t i = 0; i < n; ++i) t.push_back(0.01 * static_cast<double>(i));
  return t;
}
/// Winter's default segment lengths (build_gait_model): thigh 0.245 H, shank 0.246 H; the
/// anthropometric foot's sole 0.039 H below the ankle.
constexpr double kLegToSole = (0.245 + 0.246 + 0.039) * H;
}  // namespace

TEST(StanceGeometry, AnthropometricFootFollowsWintersRatios) {
  const core::FootGeometry g = anthropometric_foot(H);
  const double L = 0.152 * H;
  EXPECT_DOUBLE_EQ(g.heel.x(), -0.19 * L);
  EXPECT_DOUBLE_EQ(g.heel.y(), -0.039 * H);
  EXPECT_DOUBLE_EQ(g.metatarsal.x(), 0.54 * L);
  EXPECT_DOUBLE_EQ(g.toe_length, 0.27 * L);
}

TEST(StanceGeometry, PelvisOriginToHip) {
  // The pelvis columns at the OpenSim origin, the hip (0.1, -0.05) from it in the pelvis frame, the
  // pelvis rotated by 90 deg: the hip lies (+0.05, +0.1) from the origin in the world.
  TrialSpec s;
  s.pelvis_reference = "origin";
  s.pelvis_origin_to_hip = {0.1, -0.05};
  Coordinates C = pose(3, {{"pelvis_tx", 1.0}, {"pelvis_ty", 0.9}, {"pelvis_rot", M_PI / 2}});
  pelvis_to_hip(s, subject(), C);
  EXPECT_NEAR(C["pelvis_tx"][1], 1.05, 1e-12);
  EXPECT_NEAR(C["pelvis_ty"][1], 1.0, 1e-12);
  s.pelvis_reference = "hip";
  Coordinates D = pose(3, {{"pelvis_tx", 1.0}});
  pelvis_to_hip(s, subject(), D);
  EXPECT_EQ(D["pelvis_tx"][0], 1.0) << "hip: unchanged";
}

TEST(StanceGeometry, LoadedFootIsPutOnTheFloor) {
  // Standing straight with the hip 1 m high, the soles are 1 - kLegToSole above the floor; with the
  // right foot loaded, stance_foot lowers the pelvis until its lowest sphere touches: hip at kLegToSole.
  const std::size_t n = 50;
  Coordinates C = pose(n, {{"pelvis_ty", 1.0}});
  EXPECT_NEAR(lowest_sphere(subject(), C, n, "r")[0], 1.0 - kLegToSole, 1e-12);
  const std::map<std::string, std::vector<double>> grf{{"r", std::vector<double>(n, 600.0)}, {"l", std::vector<double>(n, 0.0)}};
  TrialSummary sum;
  pelvis_on_stance_foot(SpecContext{"c.yaml"}, subject(), C, times(n), grf, &sum, "", {});
  for (double y : C["pelvis_ty"]) EXPECT_NEAR(y, kLegToSole, 1e-12);
  ASSERT_FALSE(sum.facts.empty());
  EXPECT_EQ(sum.facts.back().first, "pelvis height");
  const std::map<std::string, std::vector<double>> right_only{{"r", std::vector<double>(n, 600.0)}};
  EXPECT_ERROR_WITH(pelvis_on_stance_foot(SpecContext{"c.yaml"}, subject(), C, times(n), right_only, nullptr, "", {}),
                    std::runtime_error, "c.yaml: trial.pelvis_height: stance_foot needs the vertical force of both feet");
}

TEST(StanceGeometry, PelvisTiltThatLetsBothFeetTouchIsRecovered) {
  // Legs spread symmetrically (hips +-0.2 rad, ankles -+0.2 so the soles lie flat): both feet equally
  // high. A pelvis tilt error of +0.05 rad rotates both thighs and lifts one foot; the calibration must
  // find -0.05 rad (lumbar +0.05, so the trunk keeps its angle).
  const std::size_t n = 20;
  Coordinates C = pose(n, {{"pelvis_ty", kLegToSole}, {"pelvis_rot", 0.05}, {"lumbar", 0.1}, {"hip_r", 0.2}, {"ankle_r", -0.2},
                           {"hip_l", -0.2}, {"ankle_l", 0.2}});
  const std::map<std::string, std::vector<double>> grf{{"r", std::vector<double>(n, 400.0)}, {"l", std::vector<double>(n, 400.0)}};
  pelvis_tilt_double_support(SpecContext{"c.yaml"}, subject(), C, times(n), grf, nullptr);
  EXPECT_NEAR(C["pelvis_rot"][0], 0.0, 1e-6);
  EXPECT_NEAR(C["lumbar"][0], 0.15, 1e-6);
  const std::map<std::string, std::vector<double>> unloaded{{"r", std::vector<double>(n, 400.0)}, {"l", std::vector<double>(n, 50.0)}};
  EXPECT_ERROR_WITH(pelvis_tilt_double_support(SpecContext{"c.yaml"}, subject(), C, times(n), unloaded, nullptr), std::runtime_error,
                    "trial.pelvis_tilt: double_support: fewer than 5 samples with both feet loaded (>= 100 N)");
}

TEST(StanceGeometry, MidStanceSoleIsLaidFlat) {
  // The measured ankle reads theta of dorsiflexion while the shank is vertical: the foot is turned by
  // theta. foot_flat_mid_stance subtracts the angle of the line through the heel and metatarsal spheres'
  // lowest points. With the sole points h, m in the foot frame and radii r_h, r_m, that line runs along
  // R(theta) (m - h) + R(theta) (0, r_m - r_h) - (0, r_m - r_h), so the correction is
  //   -atan2(a sin(theta) + b (cos(theta) - 1), a cos(theta) - b sin(theta)),  a = m_x - h_x, b = r_m - r_h,
  // which is -theta for equal radii (and here, with 5 mm between them, a few 1e-5 rad less).
  const std::size_t n = 101;
  Coordinates C = pose(n, {{"pelvis_ty", 1.0}, {"ankle_r", 0.08}, {"ankle_l", -0.03}});
  foot_flat_mid_stance(subject(), C, times(n), {{"r", {{0.1, 0.9}}}, {"l", {{0.2, 0.8}}}}, nullptr);
  const core::FootGeometry& g = subject().foot_r;
  const double a = g.metatarsal.x() - g.heel.x(), b = g.metatarsal_radius - g.heel_radius;
  auto line = [&](double th) { return std::atan2(a * std::sin(th) + b * (std::cos(th) - 1.0), a * std::cos(th) - b * std::sin(th)); };
  EXPECT_NEAR(C["ankle_r"][50], 0.08 - line(0.08), 1e-12);
  EXPECT_NEAR(C["ankle_l"][0], -0.03 - line(-0.03), 1e-12);
  EXPECT_LT(std::abs(C["ankle_r"][50]), 1e-4) << "nearly level";
}

TEST(StanceGeometry, ToesPressedIntoTheFloorAreExtendedOntoIt) {
  // Standing straight 5 mm too low, the toe sphere dips 5 mm into the floor. The toe extension psi that
  // lifts it back satisfies, about the metatarsal joint j (r_m above the sole):
  //   j_y + L sin(psi) + (r_t - r_m) cos(psi) = r_t,   with j_y = r_m - 0.005,
  // solved here by bisection; clear of the floor, the toes stay at 0.
  const std::size_t n = 2;
  const core::Anthropometry a = subject();
  const core::FootGeometry& g = a.foot_r;
  Coordinates C = pose(n, {{"pelvis_ty", kLegToSole - 0.005}});
  mtp_from_floor(a, C, n, "r", nullptr);
  auto f = [&](double psi) { return (g.metatarsal_radius - 0.005) + g.toe_length * std::sin(psi) +
                                    (g.toe_radius - g.metatarsal_radius) * std::cos(psi) - g.toe_radius; };
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 80; ++i) (f(0.5 * (lo + hi)) < 0 ? lo : hi) = 0.5 * (lo + hi);
  EXPECT_NEAR(C["mtp_r"][0], 0.5 * (lo + hi), 1e-9);
  EXPECT_GT(C["mtp_r"][0], 0.05);
  Coordinates D = pose(n, {{"pelvis_ty", kLegToSole + 0.01}});
  mtp_from_floor(a, D, n, "r", nullptr);
  EXPECT_EQ(D["mtp_r"][0], 0.0);
}
