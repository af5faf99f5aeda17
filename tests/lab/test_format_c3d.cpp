// trial.format c3d on Qualisys.c3d (read in place from the shared datasets): the right stance on
// plate 2 against a hand calculation from the raw markers and plate channels of the same file
// (io::read_c3d: marker positions and plate force/COP, tested on their own in tests/io), and the
// loader's errors and warnings.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <cstring>
#include <fstream>
#include <iterator>

#include "gaitid/io/c3d.hpp"
#include "gaitid/lab/trial_formats.hpp"
#include "gaitid/test/c3d_writer.hpp"
#include "gaitid/test/data.hpp"
#include "gaitid/test/expect_error.hpp"
#include "gaitid/test/temp_dir.hpp"

using namespace gaitid;
using namespace gaitid::lab;
using gaitid::test::TempDir;

namespace {
TrialSpec qualisys_spec(const std::string& path) {
  TrialSpec s;
  s.config_path = "q.yaml";
  s.config_dir = ".";
  s.format = "c3d";
  s.name = "qualisys";
  find_trial_format("c3d")->defaults(s);
  s.files = {{"c3d", path}};
  s.mass = 67;
  s.stance_side = "r";
  s.strides = {0};
  s.pad_s = -1;
  s.markers = {{"hip_r", "R_FTC"},         {"knee_r", "R_FLE+R_FME"}, {"ankle_r", "R_FAL+R_TAM"}, {"heel_r", "R_FCC"},
               {"met_r", "R_FM1+R_FM5"},   {"hip_l", "L_FTC"},        {"knee_l", "L_FLE+L_FME"}, {"ankle_l", "L_FAL+L_TAM"},
               {"heel_l", "L_FCC"},        {"met_l", "L_FM1+L_FM5"},  {"shoulders", "L_SAJ+R_SAJ"}};
  s.columns["mtp_r"] = ColumnMap{};
  s.columns["mtp_r"].from_floor = true;
  return s;
}

// Sagittal (lab x forward, z up: the file's own axes, which the loader finds) position of a role.
Eigen::Vector2d at(const io::C3DFile& f, std::size_t k, std::initializer_list<const char*> names) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (const char* n : names) p += f.point(k, static_cast<std::size_t>(f.point_index(n)));
  p /= static_cast<double>(names.size());
  return {p.x(), p.z()};
}
double from_down(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return std::atan2(b.x() - a.x(), -(b.y() - a.y())); }
double from_horizontal(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return std::atan2(b.y() - a.y(), b.x() - a.x()); }
std::size_t index_of(const std::vector<double>& t, double v) {
  std::size_t best = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (std::fabs(t[i] - v) < std::fabs(t[best] - v)) best = i;
  return best;
}
}  // namespace

TEST(FormatC3D, QualisysAnglesAndAnkleMomentAgainstAHandCalculation) {
  GAITID_REQUIRE_DATA(path, "c3d/Qualisys.c3d");
  TrialSpec s = qualisys_spec(path);
  s.smoothing_hz = 0;  // interpolating: the trial's angles pass through the markers' own
  TrialSummary sum;
  const auto trials = load_trials(s, &sum);
  ASSERT_EQ(trials.size(), 1u);
  const identify::Trial& T = trials[0];
  // stance on plate 2 (the file's EVENT group: RHS 4.050, RTO 4.650)
  EXPECT_NEAR(T.stance_start, 4.058, 0.003);
  EXPECT_NEAR(T.stance_end, 4.643, 0.003);
  const io::C3DFile f = io::read_c3d(path);
  double ankle_ref = 0, ankle_ref_hand = 0;
  bool first = true;
  for (double t : {4.10, 4.25, 4.40, 4.55}) {
    const std::size_t k = index_of(T.time, t);
    const std::size_t fr = static_cast<std::size_t>(std::lround((T.time[k] - f.frame_time(0)) * f.point_rate));
    ASSERT_NEAR(f.frame_time(fr), T.time[k], 1e-9);
    const auto hip = at(f, fr, {"R_FTC"}), knee = at(f, fr, {"R_FLE", "R_FME"}), ankle = at(f, fr, {"R_FAL", "R_TAM"});
    const auto heel = at(f, fr, {"R_FCC"}), met = at(f, fr, {"R_FM1", "R_FM5"});
    const double thigh = from_down(hip, knee), shank = from_down(knee, ankle), foot = from_horizontal(heel, met);
    EXPECT_NEAR(T.coordinates.at("hip_r")[k], thigh, 1e-6) << "t " << t;
    EXPECT_NEAR(T.coordinates.at("knee_r")[k], shank - thigh, 1e-6) << "t " << t;
    // the ankle angle up to the foot line's constant offset (the model's heel-metatarsal line)
    if (first) ankle_ref = T.coordinates.at("ankle_r")[k], ankle_ref_hand = foot - shank, first = false;
    EXPECT_NEAR(T.coordinates.at("ankle_r")[k] - ankle_ref, (foot - shank) - ankle_ref_hand, 1e-6) << "t " << t;
    // Ankle moment, quasi-static: the plate's force at its COP about the malleoli's mid-point, the
    // muscles holding it (+ dorsiflexing), plus the foot's weight (mass from the trial's subject) acting
    // at the heel-metatarsal mid-point; the foot's inertia is neglected in mid-stance.
    const auto& pl = f.plates[1];
    Eigen::Vector3d F = Eigen::Vector3d::Zero(), C = Eigen::Vector3d::Zero();
    int n = 0;
    for (std::size_t i = fr * f.analog_per_frame - f.analog_per_frame / 2; i < fr * f.analog_per_frame + f.analog_per_frame / 2; ++i)
      F += pl.force[i], C += pl.cop[i], ++n;
    F /= n, C /= n;
    const double dx = C.x() - ankle.x(), dy = C.z() - ankle.y();
    const double m_grf = dx * F.z() - dy * F.x();
    const double foot_mass = T.subject.foot.mass * T.subject.mass, gx = 0.5 * (heel.x() + met.x()) - ankle.x();
    const double hand = -(m_grf - gx * foot_mass * 9.81);
    std::printf("t %.3f  hip %.2f knee %.2f deg; ankle moment gaitid %.1f N.m, hand %.1f N.m (F %.0f N)\n", T.time[k],
                thigh * 180 / M_PI, (shank - thigh) * 180 / M_PI, T.ankle_moment.at("r")[k], hand, F.z());
    if (t > 4.2) EXPECT_NEAR(T.ankle_moment.at("r")[k], hand, 0.1 * std::fabs(hand) + 3.0) << "t " << t;
  }
}

TEST(FormatC3D, ErrorsNameTheKeyTheMarkerAndTheFilesLabels) {
  GAITID_REQUIRE_DATA(path, "c3d/Qualisys.c3d");
  // a stance-leg role missing: the error lists the file's labels so a lab can map its own names
  TrialSpec s = qualisys_spec(path);
  s.markers.erase("heel_r");
  EXPECT_ERROR_WITH(load_trials(s), std::runtime_error, "q.yaml: trial.markers.heel_r: missing", "has: L_IAS, L_IPS, R_IPS");
  s = qualisys_spec(path);
  s.markers["knee_r"] = "R_FLE+R_KNEE";
  EXPECT_ERROR_WITH(load_trials(s), std::runtime_error, "trial.markers.knee_r: marker 'R_KNEE' is not in", "(the file has: L_IAS");
  // R_FCC (the right heel) invalid in every frame (residual word -1, the C3D convention): no sample in the window
  {
    std::ifstream in(path, std::ios::binary);
    std::vector<char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const io::C3DFile f = io::read_c3d(path);
    const std::size_t heel = static_cast<std::size_t>(f.point_index("R_FCC"));
    const std::size_t per_frame = (f.point_count() * 4 + f.analog_count() * f.analog_per_frame) * 4;  // float file
    const float minus_one = -1.0f;
    for (std::size_t k = 0; k < f.frames; ++k) std::memcpy(&b[f.data_offset + k * per_frame + (heel * 4 + 3) * 4], &minus_one, 4);
    TempDir d;
    const std::string nan_path = d.file("heel_nan.c3d");
    std::ofstream(nan_path, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
    ASSERT_FALSE(io::read_c3d(nan_path).point(100, heel).allFinite());
    s = qualisys_spec(nan_path);
    s.c3d_plates = {{"r", {2}}, {"l", {1}}};  // the heel cannot assign plate 2 now
    EXPECT_ERROR_WITH(load_trials(s), std::runtime_error, "trial.markers.heel_r: marker 'R_FCC' of", "has no valid sample in the right stance window 4.058-4.643 s",
                      "all missing");
  }
}

namespace {
// A hand-written treadmill C3D: lab -y forward, z up; the pelvis stays at y = -0.5 while the right foot
// stands on the belt (one level type-2 plate, 700 N over 0.10-0.45 s) and moves backwards (+y) at
// 1.2 m/s; the left leg swings. 60 frames at 100 Hz, 11 markers in metres.
std::string treadmill_c3d(const TempDir& d) {
  test::C3DWriter w;
  w.rate = 100, w.spf = 2, w.frames = 60, w.npoints = 11, w.nchan = 6;
  const char* names[11] = {"R_HIP", "R_KNE", "R_ANK", "R_HEE", "R_MET", "L_HIP", "L_KNE", "L_ANK", "L_HEE", "L_MET", "C_SHO"};
  for (std::size_t k = 0; k < w.frames; ++k) {
    const double t = 0.01 * static_cast<double>(k), b = 1.2 * t, sw = 0.3 * std::sin(6.0 * t);
    std::vector<double> p;
    auto put = [&](double fwd, double side, double up) { p.insert(p.end(), {side, -fwd, up, 0.0}); };  // lab x = side, y = -forward
    put(0.5, -0.1, 0.9), put(0.45 - 0.3 * b, -0.1, 0.5), put(0.4 - b, -0.1, 0.09), put(0.34 - b, -0.1, 0.04), put(0.56 - b, -0.1, 0.03);
    put(0.5, 0.1, 0.9), put(0.6 + sw, 0.1, 0.5), put(0.7 + sw, 0.1, 0.15), put(0.64 + sw, 0.1, 0.12), put(0.85 + sw, 0.1, 0.1);
    put(0.52, 0.0, 1.45);
    w.points.push_back(p);
  }
  w.analog.assign(6, std::vector<double>(w.frames * w.spf, 0.0));
  for (std::size_t i = 0; i < w.frames * w.spf; ++i) {
    const double t = 0.005 * static_cast<double>(i);
    if (t > 0.1 && t < 0.45) w.analog[2][i] = 700.0;
  }
  w.add({"POINT", "USED", 2, {}, {11}, {}});
  w.add({"POINT", "UNITS", -1, {2}, {}, {"m"}});
  w.add({"POINT", "LABELS", -1, {5, 11}, {}, {names, names + 11}});
  w.add({"POINT", "RATE", 4, {}, {100}, {}});
  w.add({"POINT", "FRAMES", 2, {}, {60}, {}});
  w.add({"POINT", "SCALE", 4, {}, {-1}, {}});
  w.add({"ANALOG", "USED", 2, {}, {6}, {}});
  w.add({"ANALOG", "RATE", 4, {}, {200}, {}});
  w.add({"ANALOG", "GEN_SCALE", 4, {}, {1}, {}});
  w.add({"ANALOG", "SCALE", 4, {6}, {1, 1, 1, 1, 1, 1}, {}});
  w.add({"ANALOG", "OFFSET", 2, {6}, {0, 0, 0, 0, 0, 0}, {}});
  w.add({"ANALOG", "LABELS", -1, {2, 6}, {}, {"FX", "FY", "FZ", "MX", "MY", "MZ"}});
  w.add({"ANALOG", "UNITS", -1, {2, 6}, {}, {"N", "N", "N", "Nm", "Nm", "Nm"}});
  w.add({"FORCE_PLATFORM", "USED", 2, {}, {1}, {}});
  w.add({"FORCE_PLATFORM", "TYPE", 2, {1}, {2}, {}});
  w.add({"FORCE_PLATFORM", "CHANNEL", 2, {6, 1}, {1, 2, 3, 4, 5, 6}, {}});
  // the belt under the right foot: x -0.3..0.1, y -1.0..0.0, z = 0 (z up)
  w.add({"FORCE_PLATFORM", "CORNERS", 4, {3, 4, 1}, {0.1, 0.0, 0, -0.3, 0.0, 0, -0.3, -1.0, 0, 0.1, -1.0, 0}, {}});
  w.add({"FORCE_PLATFORM", "ORIGIN", 4, {3, 1}, {0, 0, -0.04}, {}});
  return d.write("treadmill.c3d", w.build());
}
}  // namespace

TEST(FormatC3D, TreadmillForwardFromTheFeetAndBeltFromTheHeel) {
  TempDir d;
  TrialSpec s;
  s.config_path = "t.yaml";
  s.config_dir = ".";
  s.format = "c3d";
  s.name = "treadmill";
  find_trial_format("c3d")->defaults(s);
  s.files = {{"c3d", treadmill_c3d(d)}};
  s.mass = 70, s.height = 1.75, s.stance_side = "r", s.strides = {0}, s.pad_s = -1, s.belt_mode = "auto";
  s.markers = {{"hip_r", "R_HIP"}, {"knee_r", "R_KNE"}, {"ankle_r", "R_ANK"}, {"heel_r", "R_HEE"}, {"met_r", "R_MET"},
               {"hip_l", "L_HIP"}, {"knee_l", "L_KNE"}, {"ankle_l", "L_ANK"}, {"heel_l", "L_HEE"}, {"met_l", "L_MET"}, {"shoulders", "C_SHO"}};
  TrialSummary sum;
  const auto trials = load_trials(s, &sum);
  ASSERT_EQ(trials.size(), 1u);
  std::string frame, belt;
  for (const auto& [k, v] : sum.facts) {
    if (k == "lab frame") frame = v;
    if (k == "belt speed") belt = v;
  }
  // the pelvis does not travel: forward is the heel -> metatarsal direction, lab -y; up the plate's normal
  EXPECT_NE(frame.find("model x = lab -y (the heel -> metatarsal marker direction"), std::string::npos) << frame;
  EXPECT_NE(frame.find("model y = lab +z (the plates' normal)"), std::string::npos) << frame;
  EXPECT_NEAR(trials[0].stance_start, 0.105, 0.006);
  EXPECT_NEAR(trials[0].stance_end, 0.45, 0.006);
  // the belt: the heel moves backwards at 1.2 m/s in the model's x
  ASSERT_FALSE(trials[0].belt_speed.empty());
  EXPECT_NEAR(trials[0].belt_speed[0], -1.2, 1e-6) << belt;
}
