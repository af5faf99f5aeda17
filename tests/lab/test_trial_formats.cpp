// The trial formats (tools/lab trial_formats: one loader per format) on small hand-written files with
// known values: an OpenSim IK/ID/GRF set, a Moore 2015 data and event file, a gaitid trial CSV.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "gaitid/lab/gaitid_csv_trial.hpp"
#include "gaitid/lab/trial_formats.hpp"
#include "gaitid/test/expect_error.hpp"
#include "gaitid/test/temp_dir.hpp"

using namespace gaitid;
using namespace gaitid::lab;
using gaitid::test::TempDir;

namespace {
constexpr double kDeg = M_PI / 180.0;

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
/// An OpenSim storage file: `columns` after time, rows from row(t) at t = 0, 0.01, ..., 1.
std::string storage(const std::string& title, bool degrees, const std::vector<std::string>& columns,
                    const std::function<std::vector<double>(double)>& row) {
  std::ostringstream o;
  o << title << "\nversion=1\nnRows=101\nnColumns=" << columns.size() + 1 << "\ninDegrees=" << (degrees ? "yes" : "no")
    << "\nendheader\ntime";
  for (const auto& c : columns) o << "\t" << c;
  o << "\n";
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.01 * i;
    o << num(t);
    for (double v : row(t)) o << "\t" << num(v);
    o << "\n";
  }
  return o.str();
}

TrialSpec opensim_spec(const TempDir& d) {
  // The IK: pelvis moving forward at 1.2 m/s at 0.95 m, the right hip at 10 deg, the rest 0.
  d.write("ik.mot", storage("ik", true,
                            {"pelvis_tilt", "pelvis_tx", "pelvis_ty", "lumbar_extension", "hip_flexion_r", "knee_angle_r",
                             "ankle_angle_r", "hip_flexion_l", "knee_angle_l", "ankle_angle_l"},
                            [](double t) { return std::vector<double>{0, 1.2 * t, 0.95, 0, 10, 0, 0, 0, 0, 0}; }));
  d.write("id.sto", storage("id", false, {"ankle_angle_r_moment", "ankle_angle_l_moment"},
                            [](double t) { return std::vector<double>{-50 * t, 0}; }));
  // The right foot loaded 0.20-0.69 s; the left one at the start and from 0.60 s (incomplete windows).
  d.write("grf.mot", storage("grf", false, {"ground_force_vy", "1_ground_force_vy"}, [](double t) {
            const int i = static_cast<int>(std::lround(t * 100));
            return std::vector<double>{i >= 20 && i < 70 ? 600.0 : 0.0, i < 10 || i >= 60 ? 600.0 : 0.0};
          }));
  TrialSpec s;
  s.config_path = d.file("c.yaml");
  s.config_dir = d.path().string();
  s.format = "opensim";
  s.name = "walk";
  find_trial_format("opensim")->defaults(s);
  s.files = {{"coordinates", d.file("ik.mot")}, {"moments", d.file("id.sto")}, {"grf", d.file("grf.mot")}};
  s.mass = 70;
  s.height = 1.75;
  s.pad_s = 0.1;
  s.has_pelvis_offset = true;
  s.pelvis_origin_to_hip = {-0.07, -0.08};
  return s;
}
}  // namespace

TEST(TrialFormats, OneTableOfFormats) {
  EXPECT_EQ(trial_format_names(), (std::vector<std::string>{"gaitid_csv", "opensim", "moore2015", "gatk2d", "c3d"}));
  EXPECT_EQ(find_trial_format("opensim")->roles, (std::vector<std::string>{"coordinates", "moments", "grf", "markers", "model"}));
  EXPECT_EQ(find_trial_format("moore2015")->roles, (std::vector<std::string>{"data", "events"}));
  EXPECT_EQ(find_trial_format("c3d")->roles, (std::vector<std::string>{"c3d"}));
  EXPECT_EQ(find_trial_format("vicon"), nullptr);
  for (const auto& f : trial_formats()) EXPECT_NE(f.load, nullptr) << f.name;
}

TEST(TrialFormats, OpenSimFilesGiveTheTrialTheyHold) {
  TempDir d;
  TrialSummary sum;
  const std::vector<identify::Trial> trials = load_trials(opensim_spec(d), &sum);
  ASSERT_EQ(trials.size(), 1u);
  const identify::Trial& t = trials[0];
  EXPECT_EQ(t.name, "walk");
  // The right stance from the force: the first sample at or above 20 N to the first below 10 N.
  EXPECT_NEAR(t.stance_start, 0.20, 1e-12);
  EXPECT_NEAR(t.stance_end, 0.70, 1e-12);
  EXPECT_NEAR(t.time.front(), 0.10, 1e-12) << "pad_s before heel strike";
  EXPECT_NEAR(t.time.back(), 0.80, 1e-12);
  ASSERT_EQ(sum.stance.at("r").size(), 1u);
  EXPECT_TRUE(sum.stance.at("l").empty()) << "the left foot's windows touch the recording's ends";
  // Degrees -> rad; the pelvis columns at the origin -> the hip (-0.07, -0.08) from it, pelvis level.
  const std::size_t k = 40;  // t = 0.50 s
  EXPECT_NEAR(t.time[k], 0.50, 1e-12);
  EXPECT_NEAR(t.coordinates.at("hip_r")[k], 10 * kDeg, 1e-12);
  EXPECT_NEAR(t.coordinates.at("pelvis_tx")[k], 1.2 * 0.5 - 0.07, 1e-12);
  EXPECT_NEAR(t.coordinates.at("pelvis_ty")[k], 0.95 - 0.08, 1e-12);
  EXPECT_EQ(t.coordinates.at("mtp_r")[k], 0.0) << "opensim's default: toes held at 0";
  EXPECT_NEAR(t.ankle_moment.at("r")[k], -25.0, 1e-9);
  EXPECT_NEAR(t.grf_y.at("r")[k], 600.0, 1e-12);
  EXPECT_EQ(t.subject.mass, 70);
  EXPECT_NEAR(t.subject.foot_r.heel.y(), -0.039 * 1.75, 1e-12) << "no markers: the anthropometric foot";
}

TEST(TrialFormats, OpenSimErrorsNameTheKeyAndTheFile) {
  TempDir d;
  TrialSpec s = opensim_spec(d);
  s.strides = {1};
  EXPECT_ERROR_WITH(load_trials(s), std::runtime_error, "c.yaml: trial.strides: stride 1 does not exist", "grf.mot has 1 complete right");
  s = opensim_spec(d);
  s.columns["hip_r"].column = "hip_flex_r";
  EXPECT_ERROR_WITH(load_trials(s), std::runtime_error, "trial.columns.hip_r: column 'hip_flex_r' is not in", "ik.mot (the file has: pelvis_tilt");
  s = opensim_spec(d);
  s.files["moments"] = d.file("none.sto");
  EXPECT_ERROR_WITH(load_trials(s), std::runtime_error, "trial.files.moments: '" + d.file("none.sto") + "' does not exist");
  s = opensim_spec(d);
  s.has_pelvis_offset = false;
  EXPECT_ERROR_WITH(load_trials(s), std::runtime_error, "trial.pelvis_origin_to_hip: the pelvis columns give the OpenSim pelvis origin");
}

TEST(TrialFormats, Moore2015ColumnsFollowTheirConventions) {
  // Moore's angles in rad (by column name), ankle = -(value) - 90 deg, knee = -(value), moment sign
  // flipped, belt speed = -RightBeltSpeed; strides from the event file (heel strike to the next toe off).
  TempDir d;
  std::ostringstream data;
  data << "time,COM_x,COM_y,RightHipFlexionAngle,RightKneeFlexionAngle,RightAnklePlantarFlexionAngle,LeftHipFlexionAngle,"
          "LeftKneeFlexionAngle,LeftAnklePlantarFlexionAngle,RightAnklePlantarFlexionMoment,LeftAnklePlantarFlexionMoment,"
          "RightGRF_y,LeftGRF_y,RightBeltSpeed,RightCOP_x\n";
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.01 * i;
    data << num(t) << ",0.1,0.95,0.2,0.3,-1.4,0,0,-1.5," << num(20 * t) << ",0,700,700,1.1," << num(0.5 - 0.2 * t) << "\n";
  }
  d.write("d.csv", data.str());
  d.write("e.csv", "lto,rto,lhs,rhs\n0.1,0.75,0.6,0.2\n1.1,1.75,1.6,1.2\n");
  TrialSpec s;
  s.config_path = d.file("c.yaml");
  s.format = "moore2015";
  s.name = "moore";
  find_trial_format("moore2015")->defaults(s);
  s.files = {{"data", d.file("d.csv")}, {"events", d.file("e.csv")}};
  s.mass = 80;
  s.height = 1.8;
  s.pelvis_reference = "hip";  // the COM columns as the hip, so the values are known by hand
  s.strides = {1};
  s.pad_s = 0.1;
  const std::vector<identify::Trial> trials = load_trials(s);
  ASSERT_EQ(trials.size(), 1u);
  const identify::Trial& t = trials[0];
  EXPECT_NEAR(t.stance_start, 1.2, 1e-9);
  EXPECT_NEAR(t.stance_end, 1.75, 1e-9);
  const std::size_t k = 40;  // t = 1.5 s
  EXPECT_NEAR(t.time[k], 1.5, 1e-9);
  EXPECT_NEAR(t.coordinates.at("hip_r")[k], 0.2, 1e-12);
  EXPECT_NEAR(t.coordinates.at("knee_r")[k], -0.3, 1e-12);
  EXPECT_NEAR(t.coordinates.at("ankle_r")[k], 1.4 - M_PI / 2, 1e-12);
  EXPECT_NEAR(t.coordinates.at("pelvis_ty")[k], 0.95, 1e-12);
  EXPECT_EQ(t.coordinates.at("pelvis_rot")[k], 0.0);
  EXPECT_NEAR(t.ankle_moment.at("r")[k], -30.0, 1e-9);
  EXPECT_NEAR(t.belt_speed[k], -1.1, 1e-12);
  EXPECT_TRUE(t.cop_x.empty()) << "the COP only where the config names its columns";
  // Named: read as given (m), RightCOP_x = 0.5 - 0.2 t.
  s.cop_x = {{"r", s.grf_x.at("r")}};
  s.cop_x.at("r").column = "RightCOP_x";
  s.cop_x_given = true;
  const identify::Trial tc = load_trials(s).at(0);
  ASSERT_EQ(tc.cop_x.count("r"), 1u);
  EXPECT_NEAR(tc.cop_x.at("r")[k], 0.5 - 0.2 * 1.5, 1e-9);
}

TEST(TrialFormats, GaitidCsvIsReadAsWritten) {
  TempDir d;
  std::ostringstream o;
  o << "# gaitid trial v1\n# name: hand\n# stance_side: r\n# stance_start: 0.02\n# stance_end: 0.08\n# subject_mass: 65\n"
       "# subject_height: 1.7\n# subject_foot_r: -0.05 -0.04 0.13 -0.04 0.06 0.021 0.016 0.011\n";
  o << "time[s]";
  for (const char* c : core::gait::kCoordinateNames) o << "," << c << "[" << (std::string(c).rfind("pelvis_t", 0) == 0 ? "m" : "rad") << "]";
  o << ",ankle_moment_r[N*m],grf_y_r[N]\n";
  for (int i = 0; i <= 10; ++i) {
    o << num(0.01 * i);
    for (int c = 0; c < core::gait::kNumCoords; ++c) o << "," << num(c == core::gait::kAnkleR ? 0.01 * i : 0.0);
    o << "," << num(-3.0 * i) << ",500\n";
  }
  TrialSpec s;
  s.config_path = d.file("c.yaml");
  s.csv_files = {d.write("t.csv", o.str())};
  const std::vector<identify::Trial> trials = load_trials(s);
  ASSERT_EQ(trials.size(), 1u);
  const identify::Trial& t = trials[0];
  EXPECT_EQ(t.name, "hand");
  EXPECT_EQ(t.stance_start, 0.02);
  EXPECT_EQ(t.subject.mass, 65);
  EXPECT_EQ(t.subject.foot_r.heel_radius, 0.021);
  EXPECT_EQ(t.subject.foot_r.metatarsal.x(), 0.13);
  EXPECT_EQ(t.coordinates.at("ankle_r")[5], 0.05);
  EXPECT_EQ(t.ankle_moment.at("r")[5], -15.0);
  s.csv_files = {d.file("missing.csv")};
  EXPECT_ERROR_WITH(load_trials(s), std::runtime_error, "c.yaml: trial.file: '" + d.file("missing.csv") + "' does not exist");
}
