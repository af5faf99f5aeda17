// Angles, segment lengths and foot geometry from markers: (1) markers placed by core's forward
// kinematics from known coordinates must give the coordinates back; (2) gatk_2d/rawdata.txt's markers
// against the angles of the toolkit's own analysis (refresults.mat). Also the smoothing helper's
// frequency response against its analytic value.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <filesystem>
#include <string>

#include "gaitid/core/gait_model.hpp"
#include "gaitid/core/kinematics.hpp"
#include "gaitid/core/workspace.hpp"
#include "gaitid/lab/markers.hpp"
#include "gaitid/lab/smoothing.hpp"
#include "gaitid/io/data_dir.hpp"
#include "gaitid/test/data.hpp"
#include "gaitid/io/gatk2d.hpp"
#include "gaitid/lab/lab_compare.hpp"

using namespace gaitid;
using namespace gaitid::identify;
using namespace gaitid::lab;
using Eigen::Vector2d;

namespace {

core::Anthropometry test_subject() {
  core::Anthropometry a = anthropometry_from_height(70.0, 1.75);
  for (core::FootGeometry* f : {&a.foot_r, &a.foot_l}) {
    f->heel = {-0.05, -0.06};
    f->metatarsal = {0.14, -0.065};
    f->toe_length = 0.055;
    f->heel_radius = 0.03;
    f->metatarsal_radius = 0.02;
    f->toe_radius = 0.012;
  }
  a.foot_l.metatarsal = {0.15, -0.06};  // the two feet differ
  return a;
}

/// Coordinates at time t (pelvis_rot = 0: the source's convention).
Eigen::VectorXd coords(double t) {
  using namespace core::gait;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(kNumCoords);
  const double w = 2.0 * M_PI;
  q(kPelvisTx) = 0.6 + 0.2 * t;
  q(kLumbar) = -0.08 + 0.06 * std::sin(w * t);
  q(kHipR) = 0.45 * std::sin(w * t);
  q(kKneeR) = -0.6 * (1.0 - std::cos(w * t)) / 2.0 - 0.05;
  q(kAnkleR) = 0.3 * std::sin(2.0 * w * t + 0.4);
  q(kMtpR) = 0.5 * std::sin(3.0 * w * t + 1.0);
  q(kHipL) = -0.3 * std::sin(w * t);
  q(kKneeL) = -0.9 * (1.0 + std::cos(w * t)) / 2.0 - 0.02;
  q(kAnkleL) = -0.25 * std::cos(2.0 * w * t);
  q(kMtpL) = 0.3 * std::cos(3.0 * w * t);
  return q;
}

}  // namespace

TEST(Markers, AnglesFromForwardKinematicsAreRecovered) {
  using namespace core::gait;
  const core::Anthropometry a = test_subject();
  const core::Model model = core::build_gait_model(a, core::ContactParams{}, core::ContactParams{});
  core::Workspace ws(model);
  SagittalMarkers m;
  std::vector<Eigen::VectorXd> truth;
  const int N = 400;
  for (int k = 0; k < N; ++k) {
    const double t = 0.005 * k;
    Eigen::VectorXd q = coords(t);
    core::forward_kinematics(model, ws, q);
    // Lower the pelvis so that the right foot's lowest sphere just touches the floor y = 0.
    double lowest = 1e9;
    for (int s = kHeelR; s <= kToeR; ++s) {
      const auto& c = model.contacts[static_cast<std::size_t>(s)];
      lowest = std::min(lowest, core::point_position(ws, c.body, c.center).y() - c.radius);
    }
    q(kPelvisTy) = -lowest;
    core::forward_kinematics(model, ws, q);
    truth.push_back(q);
    m.time.push_back(t);
    auto put = [&](const std::string& name, int body, const Vector2d& p) {
      m.points[name].push_back(core::point_position(ws, body, p));
    };
    put("HIP", model.body("pelvis"), Vector2d::Zero());
    put("SHO", model.body("hat"), Vector2d(0.0, a.hat_length - a.lumbar_height));
    for (const std::string s : {"r", "l"}) {
      put("KNEE_" + s, model.body("shank_" + s), Vector2d::Zero());
      put("ANK_" + s, model.body("foot_" + s), Vector2d::Zero());
      for (const std::string c : {"heel", "metatarsal", "toe"}) {
        const auto& sp = model.contacts[static_cast<std::size_t>(
            std::find_if(model.contacts.begin(), model.contacts.end(),
                         [&](const core::ContactSphere& x) { return x.name == c + "_" + s; }) -
            model.contacts.begin())];
        put(c + "_" + s, sp.body, sp.center);
      }
    }
  }
  MarkerRoles roles;
  roles.right = {"HIP", "KNEE_r", "ANK_r", "heel_r", "metatarsal_r", "toe_r"};
  roles.left = {"HIP", "KNEE_l", "ANK_l", "heel_l", "metatarsal_l", "toe_l"};
  roles.shoulders = "SHO";
  const MarkerAngles ang = joint_angles(m, roles, AngleOptions::for_model(a));
  EXPECT_TRUE(ang.not_computed.empty());
  for (int j = 0; j < kNumCoords; ++j) {
    const auto& v = ang.coordinates.at(kCoordinateNames[j]);
    double err = 0.0;
    for (int k = 0; k < N; ++k) err = std::max(err, std::abs(v[k] - truth[k](j)));
    EXPECT_LT(err, 1e-9) << kCoordinateNames[j];
  }
  // The source's own definition (no offsets) differs by exactly the constant marker-line angles.
  const MarkerAngles src = joint_angles(m, roles, AngleOptions{});
  const AngleOptions off = AngleOptions::for_model(a);
  EXPECT_NEAR(src.coordinates.at("ankle_r")[7] - ang.coordinates.at("ankle_r")[7], off.right.foot_line_angle, 1e-12);
  EXPECT_GT(std::abs(off.right.foot_line_angle - off.left.foot_line_angle), 1e-3);

  // Segment lengths: the rigid model's distances are constant.
  EXPECT_NEAR(mean_distance(m, "HIP", "KNEE_r"), model.bodies[model.body("shank_r")].p_PJ.norm(), 1e-12);
  EXPECT_NEAR(mean_distance(m, "KNEE_l", "ANK_l"), model.bodies[model.body("foot_l")].p_PJ.norm(), 1e-12);
  // Foot geometry: the right foot's lowest sphere touched the floor in every frame, so each radius is
  // the lowest height its centre reached, provided every sphere was the lowest somewhere.
  const FootFromMarkers f = foot_geometry(m, roles.right, core::FootGeometry{});
  ASSERT_TRUE(f.heel && f.metatarsal && f.toe);
  EXPECT_EQ(f.frames, static_cast<std::size_t>(N));
  EXPECT_NEAR(f.foot.heel_radius, a.foot_r.heel_radius, 1e-9);
  EXPECT_NEAR(f.foot.metatarsal_radius, a.foot_r.metatarsal_radius, 1e-9);
  EXPECT_NEAR(f.foot.toe_radius, a.foot_r.toe_radius, 1e-9);
  EXPECT_NEAR(f.foot.toe_length, a.foot_r.toe_length, 1e-9);
  // The marker-line foot frame is the model's foot frame rotated by the line angle.
  const double g = off.right.foot_line_angle;
  auto rot = [&](const Vector2d& p) {
    return Vector2d(std::cos(g) * p.x() + std::sin(g) * p.y(), -std::sin(g) * p.x() + std::cos(g) * p.y());
  };
  const Vector2d heel_c = rot(a.foot_r.heel + Vector2d(0, a.foot_r.heel_radius));
  const Vector2d met_c = rot(a.foot_r.metatarsal + Vector2d(0, a.foot_r.metatarsal_radius));
  EXPECT_NEAR((f.foot.heel + Vector2d(0, f.foot.heel_radius) - heel_c).norm(), 0.0, 1e-9);
  EXPECT_NEAR((f.foot.metatarsal + Vector2d(0, f.foot.metatarsal_radius) - met_c).norm(), 0.0, 1e-9);

  // Anthropometry: lengths from markers; the HAT length is the hip-shoulder distance, which equals
  // the model's only while the trunk is upright (lumbar pin above the hip): within 1 mm here.
  const AnthropometryReport rep = anthropometry_from_markers(m, roles, 70.0, 1.75);
  EXPECT_NEAR(rep.anthropometry.thigh_length, a.thigh_length, 1e-12);
  EXPECT_NEAR(rep.anthropometry.shank_length, a.shank_length, 1e-12);
  EXPECT_NEAR(rep.anthropometry.hat_length, a.hat_length, 1e-3);
  EXPECT_EQ(rep.source.at("thigh_length"), "markers (mean of r, l)");
}

TEST(Markers, MissingMarkersAreNaNAndMissingRolesAreListed) {
  SagittalMarkers m;
  const double nan = std::nan("");
  m.time = {0, 0.01, 0.02};
  m.points["H"] = {{0, 1}, {0, 1}, {0, 1}};
  m.points["K"] = {{0.1, 0.6}, {nan, nan}, {0.1, 0.6}};
  m.points["A"] = {{0.1, 0.2}, {0.1, 0.2}, {0.1, 0.2}};
  MarkerRoles roles;
  roles.right = {"H", "K", "A", "", "", ""};
  const MarkerAngles a = joint_angles(m, roles);
  EXPECT_NEAR(a.coordinates.at("hip_r")[0], std::atan2(0.1, 0.4), 1e-15);  // thigh forward: flexion +
  EXPECT_NEAR(a.coordinates.at("knee_r")[0], -std::atan2(0.1, 0.4), 1e-15);  // shank vertical: knee flexed (-)
  EXPECT_TRUE(std::isnan(a.coordinates.at("hip_r")[1]));
  EXPECT_TRUE(std::isnan(a.coordinates.at("knee_r")[1]));
  for (const char* c : {"ankle_r", "mtp_r", "lumbar", "hip_l", "knee_l", "ankle_l", "mtp_l"})
    EXPECT_NE(std::find(a.not_computed.begin(), a.not_computed.end(), c), a.not_computed.end()) << c;
  roles.right.heel = "HEEL";
  roles.right.metatarsal = "MT";
  EXPECT_NO_THROW(joint_angles(m, roles));  // roles naming absent markers: not computed
  try {
    (void)m.trajectory("K+NOPE");
    ADD_FAILURE() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'NOPE' is missing"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("A, H, K"), std::string::npos) << e.what();
  }
}

TEST(Markers, AnthropometryFromHeightUsesPublishedRatios) {
  const core::Anthropometry a = anthropometry_from_height(79.4, 1.832);  // Moore 2015 subject 15
  EXPECT_NEAR(a.thigh_length, 0.245 * 1.832, 1e-12);
  EXPECT_NEAR(a.shank_length, 0.246 * 1.832, 1e-12);
  EXPECT_NEAR(a.hat_length, 0.288 * 1.832, 1e-12);
  EXPECT_NEAR(a.foot_r.heel.y(), -0.039 * 1.832, 1e-12);
  EXPECT_NEAR(a.foot_r.metatarsal.x() - a.foot_r.heel.x() + a.foot_r.toe_length, 0.152 * 1.832, 1e-12);
  EXPECT_NO_THROW(core::build_gait_model(a, core::ContactParams{}, core::ContactParams{}));
  EXPECT_THROW(anthropometry_from_height(-1, 1.8), std::invalid_argument);
}

TEST(Smoothing, GainAtCutoffMatchesDualPassButterworth) {
  // A sine at the cutoff keeps 1/sqrt(2) of its amplitude (dual-pass Butterworth: 1/(1+(f/fp)^4),
  // fp = fc/0.802); a sine at fc/3 keeps ~99.5 %, one at 3 fc about 0.5 %.
  const double fc = 6.0, dt = 0.001;
  std::vector<double> t;
  for (int i = 0; i <= 3000; ++i) t.push_back(i * dt);
  for (double f : {fc / 3.0, fc, 3.0 * fc}) {
    std::vector<double> x;
    for (double ti : t) x.push_back(std::sin(2 * M_PI * f * ti));
    const SmoothedSeries s = smooth_series(t, x, fc);
    double num = 0, den = 0;
    for (std::size_t i = 1000; i < 2000; ++i) num += s.x[i] * x[i], den += x[i] * x[i];
    const double gain = num / den;
    const double expected = 1.0 / (1.0 + std::pow(f * 0.802 / fc, 4));
    EXPECT_NEAR(gain, expected, 0.01) << f << " Hz";
    // The derivative of the smoothed sine is the smoothed derivative.
    double dnum = 0, dden = 0;
    for (std::size_t i = 1000; i < 2000; ++i) {
      const double d = 2 * M_PI * f * std::cos(2 * M_PI * f * t[i]);
      dnum += s.xd[i] * d, dden += d * d;
    }
    EXPECT_NEAR(dnum / dden, expected, 0.01) << f << " Hz (derivative)";
  }
  // NaN samples are bridged inside and not extrapolated outside.
  std::vector<double> x(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) x[i] = (i < 5 || (i > 100 && i < 120)) ? std::nan("") : t[i] * t[i];
  const SmoothedSeries s = smooth_series(t, x, 0.0);
  EXPECT_TRUE(std::isnan(s.x[2]));
  EXPECT_NEAR(s.x[110], t[110] * t[110], 1e-9);
  EXPECT_NEAR(s.xdd[110], 2.0, 1e-6);
}

TEST(Markers, Gatk2dAnglesAgreeWithTheToolkitsOwn) {
  GAITID_REQUIRE_DATA_DIR(dir, "gatk_2d");
  const lab::Gatk2dResult g = lab::compare_gatk2d(dir);
  // Stance windows from the force plate (README: 7.21-7.99 and 8.41-9.18 s).
  ASSERT_EQ(g.stance.size(), 2u);
  EXPECT_NEAR(g.stance[0].first, 7.21, 0.02);
  EXPECT_NEAR(g.stance[1].second, 9.18, 0.02);
  for (const auto& c : g.angles) {
    std::cout << lab::format_comparison(c);
    // Measured: RMSE 0.13-0.73 deg, correlation >= 0.997. A sign error makes the correlation
    // negative; a missing -90 deg ankle offset or radians for degrees gives RMSE >> 10 deg.
    EXPECT_LT(c.row("hip").a.rmse, 0.6);
    EXPECT_LT(c.row("knee").a.rmse, 1.2);
    EXPECT_LT(c.row("ankle").a.rmse, 1.5);
    for (const auto& r : c.rows) {
      EXPECT_GT(r.a.correlation, 0.99) << r.joint;
      EXPECT_GT(r.a.samples, 140u) << r.joint;
    }
  }
  // Segment lengths and foot from markers.
  EXPECT_EQ(g.subject_source.at("thigh_length"), "markers (r)");
  EXPECT_EQ(g.subject_source.at("hat_length"), "markers");
  // The heel sphere's radius is the heel marker's lowest height in the file (floor y = 0).
  const io::Table raw = io::read_gatk2d(dir + "/rawdata.txt");
  double lowest = 1e9;
  for (double y : raw["RHEE.PosY"])
    if (std::isfinite(y)) lowest = std::min(lowest, y);
  EXPECT_DOUBLE_EQ(g.subject.foot_r.heel_radius, lowest);
  EXPECT_GT(lowest, 0.02);
}
