// The column mapping (tools/lab column_map): measured columns -> model quantities in SI with the
// model's signs, on hand-built tables with known values.
#include <gtest/gtest.h>

#include <cmath>

#include "gaitid/lab/column_map.hpp"
#include "gaitid/test/expect_error.hpp"

using namespace gaitid;
using namespace gaitid::lab;

namespace {
constexpr double kDeg = M_PI / 180.0;
io::Table table() {
  io::Table t;
  t.source = "walk.mot";
  t.time = {0.0, 0.01, 0.02, 0.03, 0.04};
  t.add_column("hip", "", {10, 20, std::nan(""), 40, 50});
  t.add_column("px", "mm", {900, 910, 920, 930, 940});
  t.add_column("big", "", {100, 200, 300, 400, 500});
  return t;
}
}  // namespace

TEST(ColumnMap, SignOffsetAndTheFilesUnitGiveSI) {
  const io::Table t = table();
  const SpecContext cx{"c.yaml"};
  std::vector<std::string> gaps;
  // OpenSim's inDegrees=yes: hip in deg; model = -(value in rad) + 0.1; the NaN sample bridged linearly.
  ColumnMap m = col("hip", -1, 0.1);
  const std::vector<double> hip = read_series(cx, SeriesSource{&t, true, false}, m, "trial.columns.hip_r", SeriesKind::Angle, 0.1, &gaps);
  ASSERT_EQ(hip.size(), 5u);
  EXPECT_DOUBLE_EQ(hip[0], -10 * kDeg + 0.1);
  EXPECT_DOUBLE_EQ(hip[2], -30 * kDeg + 0.1) << "the one-sample gap is filled halfway";
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_NE(gaps[0].find("walk.mot: hip: 1 samples 0.020-0.020 s filled linearly"), std::string::npos) << gaps[0];
  // A length column declared in mm by the file -> m.
  const std::vector<double> px = read_series(cx, SeriesSource{&t, false, true}, col("px"), "trial.columns.pelvis_tx", SeriesKind::Length, 0.1, nullptr);
  EXPECT_DOUBLE_EQ(px[1], 0.910);
  // A constant, whatever the table holds.
  const std::vector<double> c = read_series(cx, SeriesSource{&t, true, false}, constant(0.25), "trial.columns.mtp_r", SeriesKind::Angle, 0.1, nullptr);
  EXPECT_EQ(c, std::vector<double>(5, 0.25));
  EXPECT_EQ(coordinate_kind("pelvis_ty"), SeriesKind::Length);
  EXPECT_EQ(coordinate_kind("knee_l"), SeriesKind::Angle);
  EXPECT_EQ(on_time({0.0, 1.0}, {0.0, 10.0}, {0.25, 0.5}), (std::vector<double>{2.5, 5.0}));
}

TEST(ColumnMap, AMissingColumnOrAWrongUnitIsNamed) {
  const io::Table t = table();
  const SpecContext cx{"c.yaml"};
  EXPECT_ERROR_WITH(read_series(cx, SeriesSource{&t, true, false}, col("hip_flex"), "trial.columns.hip_r", SeriesKind::Angle, 0.1, nullptr),
                    std::runtime_error, "c.yaml: trial.columns.hip_r: column 'hip_flex' is not in walk.mot (the file has: hip, px, big)");
  ColumnMap rad = col("hip");
  rad.unit = "rad";
  EXPECT_ERROR_WITH(read_series(cx, SeriesSource{&t, true, false}, rad, "trial.columns.hip_r", SeriesKind::Angle, 0.1, nullptr),
                    std::runtime_error, "trial.columns.hip_r.unit: says rad but walk.mot stores hip in deg (inDegrees=yes)");
  EXPECT_ERROR_WITH(read_series(cx, SeriesSource{&t, false, false}, col("big"), "trial.columns.knee_r", SeriesKind::Angle, 0.1, nullptr),
                    std::runtime_error, "column big of walk.mot reaches 500: that looks like degrees, not radians");
  ColumnMap metres = col("big");
  metres.unit = "m";
  EXPECT_ERROR_WITH(read_series(cx, SeriesSource{&t, false, false}, metres, "trial.columns.pelvis_ty", SeriesKind::Length, 0.1, nullptr),
                    std::runtime_error, "has a median of 300: that looks like millimetres, not metres");
  io::Table gap = table();
  gap.columns[0] = {10, std::nan(""), std::nan(""), std::nan(""), 50};
  EXPECT_ERROR_WITH(read_series(cx, SeriesSource{&gap, true, false}, col("hip"), "trial.columns.hip_r", SeriesKind::Angle, 0.02, nullptr),
                    std::runtime_error, "c.yaml: trial.columns.hip_r: ");
}
