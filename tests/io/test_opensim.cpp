#include <gtest/gtest.h>

#include <cmath>

#include "gaitid/io/events.hpp"
#include "gaitid/io/opensim.hpp"
#include "test_helpers.hpp"

using namespace gaitid::io;

TEST(OpenSim, TrcSubject01) {
  GAITID_REQUIRE_DATA(path, "opensim_subject01/subject01_walk.trc");
  TrcData d = read_trc(path);
  EXPECT_EQ(d.markers.size(), 41u);
  EXPECT_EQ(d.table.rows(), 151u);
  EXPECT_EQ(d.table.cols(), 123u);
  EXPECT_DOUBLE_EQ(d.data_rate, 60.0);
  EXPECT_EQ(d.file_units, "mm");
  EXPECT_NEAR(d.table.time.front(), 0.0, 1e-12);
  EXPECT_NEAR(d.table.time.back(), 2.5, 1e-9);
  EXPECT_EQ(d.frames.front(), 1);
  // first marker R.ASIS, frame 1: 617.24762 mm -> metres
  EXPECT_EQ(d.table.names[0], "R.ASIS.x");
  EXPECT_NEAR(d.table["R.ASIS.x"][0], 0.61724762, 1e-9);
  EXPECT_NEAR(d.table["R.ASIS.y"][0], 1.05527502, 1e-9);
  EXPECT_TRUE(d.table.has("R.Heel.y"));
  EXPECT_TRUE(d.table.has("L.Toe.Tip.z"));
  // Y up: heel height between 0 and 0.3 m
  for (double y : d.table["R.Heel.y"]) {
    EXPECT_GT(y, -0.01);
    EXPECT_LT(y, 0.4);
  }
}

TEST(OpenSim, GrfMotSubject01) {
  GAITID_REQUIRE_DATA(path, "opensim_subject01/subject01_walk_grf.mot");
  StorageData d = read_storage(path);
  EXPECT_EQ(d.table.rows(), 1501u);
  EXPECT_EQ(d.table.cols(), 18u);
  EXPECT_TRUE(d.in_degrees);
  EXPECT_NEAR(d.table.mean_dt(), 1.0 / 600.0, 1e-5);
  const auto& vy = d.table["ground_force_vy"];
  const auto& lvy = d.table["1_ground_force_vy"];
  // single stance of the right leg: left unloaded while the right carries the body
  const double bw = 72.6 * 9.81;
  double sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < vy.size(); ++k)
    if (d.table.time[k] > 0.0 && lvy[k] < 1.0 && vy[k] > 20) sum += vy[k], ++n;
  ASSERT_GT(n, 100);
  const double mean = sum / n;
  EXPECT_NEAR(mean, bw, 0.15 * bw) << "mean single-stance vertical GRF " << mean;
  double peak = 0;
  for (double v : vy) peak = std::max(peak, v);
  EXPECT_GT(peak, bw);
  EXPECT_LT(peak, 1.6 * bw);
}

TEST(OpenSim, StanceFromSubject01Grf) {
  GAITID_REQUIRE_DATA(path, "opensim_subject01/subject01_walk_grf.mot");
  StorageData d = read_storage(path);
  const double frame = 1.0 / 600.0;
  // The README's events use a plain 20 N threshold: on = off = 20 N.
  StanceOptions o;
  o.off_threshold = 20.0;
  auto right = detect_stance(d.table.time, d.table["ground_force_vy"], o);
  auto left = detect_stance(d.table.time, d.table["1_ground_force_vy"], o);
  std::vector<StanceWindow> rc, lc;
  for (auto& w : right)
    if (w.complete()) rc.push_back(w);
  for (auto& w : left)
    if (w.complete()) lc.push_back(w);
  ASSERT_EQ(rc.size(), 1u);
  ASSERT_EQ(lc.size(), 1u);
  EXPECT_NEAR(rc[0].start, 0.618, frame);
  EXPECT_NEAR(rc[0].end, 1.410, frame);
  EXPECT_NEAR(lc[0].start, 1.247, frame);
  EXPECT_NEAR(lc[0].end, 2.018, frame);
  // the right heel strikes again at 1.853 s (window running to the end of the trial)
  ASSERT_FALSE(right.empty());
  EXPECT_TRUE(right.back().ends_in_contact);
  EXPECT_NEAR(right.back().start, 1.853, frame);
  EXPECT_TRUE(right.front().starts_in_contact);
  // Default hysteresis (on 20 N, off 10 N): the same windows within one marker frame (1/60 s).
  auto rh = detect_stance(d.table.time, d.table["ground_force_vy"]);
  auto lh = detect_stance(d.table.time, d.table["1_ground_force_vy"]);
  ASSERT_EQ(rh.size(), right.size());
  ASSERT_EQ(lh.size(), left.size());
  for (std::size_t k = 0; k < rh.size(); ++k) {
    EXPECT_NEAR(rh[k].start, right[k].start, 1e-9);
    EXPECT_NEAR(rh[k].end, right[k].end, 1.0 / 60.0);
    EXPECT_GE(rh[k].end, right[k].end);
  }
  for (std::size_t k = 0; k < lh.size(); ++k) EXPECT_NEAR(lh[k].end, left[k].end, 1.0 / 60.0);
}

TEST(OpenSim, IkAndIdSubject01) {
  GAITID_REQUIRE_DATA(ik_path, "opensim_subject01/subject01_walk_IK.mot");
  GAITID_REQUIRE_DATA(id_path, "opensim_subject01/subject01_walk_ID.sto");
  StorageData ik = read_storage(ik_path);
  EXPECT_TRUE(ik.in_degrees);
  EXPECT_EQ(ik.title, "Coordinates");
  EXPECT_EQ(ik.table.rows(), 151u);
  EXPECT_NEAR(ik.table["pelvis_tilt"][0], 10.32995988, 1e-9);
  EXPECT_NEAR(ik.table["pelvis_tx"][0], 0.61213494, 1e-9);
  for (const char* c : {"pelvis_ty", "hip_flexion_r", "hip_flexion_l", "knee_angle_r", "knee_angle_l",
                        "ankle_angle_r", "ankle_angle_l", "lumbar_extension"})
    EXPECT_TRUE(ik.table.has(c)) << c;
  StorageData id = read_storage(id_path);
  EXPECT_FALSE(id.in_degrees);
  double amin = 0;
  for (double v : id.table["ankle_angle_r_moment"]) amin = std::min(amin, v);
  EXPECT_NEAR(amin, -130.0, 15.0);
}
