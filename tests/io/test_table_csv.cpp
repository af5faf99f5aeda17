#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "gaitid/io/events.hpp"
#include "gaitid/io/gaitid_csv.hpp"
#include "gaitid/io/table.hpp"
#include "test_helpers.hpp"

using namespace gaitid::io;
using gaitid::io::test::TempDir;

namespace {
Table small_table() {
  Table t;
  t.source = "mem";
  t.time = {0.0, 0.1, 0.25, 0.3, 0.5};
  t.add_column("a", "m", {0.0, 1.0, 2.5, 3.0, 5.0});
  t.add_column("b", "N", {1.0, 1.0, 1.0, 1.0, 1.0});
  return t;
}
}  // namespace

TEST(Table, ColumnLookupErrorListsColumns) {
  Table t = small_table();
  EXPECT_EQ(t.column("b"), 1);
  EXPECT_READ_ERROR(t.column("zzz"), "mem", "zzz", "a, b");
}

TEST(Table, ResampleIrregular) {
  Table t = small_table();
  Table r = resample_uniform(t, 10.0);
  ASSERT_EQ(r.rows(), 6u);
  for (std::size_t k = 0; k < r.rows(); ++k) {
    EXPECT_NEAR(r.time[k], 0.1 * k, 1e-12);
    EXPECT_NEAR(r["a"][k], 10.0 * r.time[k], 1e-12);  // a = 10 t exactly
    EXPECT_DOUBLE_EQ(r["b"][k], 1.0);
  }
  t.time[2] = 0.1;
  EXPECT_READ_ERROR(resample_uniform(t, 10.0), "non-increasing");
}

TEST(Table, FillGapsShortAndLong) {
  Table t;
  t.source = "gappy.csv";
  for (int k = 0; k < 20; ++k) t.time.push_back(0.01 * k);
  std::vector<double> v(20);
  for (int k = 0; k < 20; ++k) v[k] = 2.0 * k;
  v[3] = v[4] = std::nan("");
  t.add_column("x", "m", v);
  auto gaps = fill_gaps(t, 0.05);
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_EQ(gaps[0].column, "x");
  EXPECT_EQ(gaps[0].first, 3u);
  EXPECT_EQ(gaps[0].count, 2u);
  EXPECT_NEAR(gaps[0].span, 0.03, 1e-12);
  EXPECT_NEAR(t["x"][3], 6.0, 1e-12);
  EXPECT_NEAR(t["x"][4], 8.0, 1e-12);
  // a long gap: 10 samples at 0.05..0.14 s
  for (int k = 5; k < 15; ++k) t["x"][k] = std::nan("");
  EXPECT_READ_ERROR(fill_gaps(t, 0.05), "gappy.csv", "'x'", "0.05-0.14 s", "10 missing");
  // a gap at the start cannot be interpolated
  Table e = small_table();
  e["a"][0] = std::nan("");
  EXPECT_READ_ERROR(fill_gaps(e, 1.0), "'a'", "start");
}

TEST(Table, UnitPlausibility) {
  Table t = small_table();
  EXPECT_NO_THROW(check_units(t));
  t["a"] = {617, 618, 620, 621, 640};
  EXPECT_READ_ERROR(check_units(t), "mem", "'a' [m]", "looks like millimetres");
  Table r = small_table();
  r.units[0] = "rad";
  r["a"] = {10, 30, 45, 60, 90};
  EXPECT_READ_ERROR(check_units(r), "looks like degrees");
  Table mm = small_table();
  mm.units[0] = "mm";
  mm["a"] = {0.5, 0.6, 0.61, 0.62, 0.64};
  EXPECT_READ_ERROR(check_units(mm), "looks like metres");
}

TEST(GaitidCsv, RoundTrip) {
  TempDir tmp;
  Trial tr;
  tr.table.time = {0.0, 0.01, 0.02, 0.03};
  tr.table.add_column("hip_flexion_r", "rad", {0.1, 1.0 / 3.0, -0.2, 1e-17});
  tr.table.add_column("grf_y", "N", {700.125, 701.0, std::nan(""), 702.0});
  tr.table.add_column("flag", "", {0, 1, 0, 1});
  tr.metadata = {{"subject", "synthetic-01"}, {"note", "orthosis trial is synthetic: yes"}};
  const std::string path = tmp.file("trial.csv");
  write_gaitid_csv(path, tr);
  // no temp files left beside it
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(tmp.path())) (void)e, ++files;
  EXPECT_EQ(files, 1);
  Trial back = read_gaitid_csv(path);
  EXPECT_EQ(back.table.source, path);
  EXPECT_EQ(back.metadata, tr.metadata);
  EXPECT_EQ(back.meta("subject"), "synthetic-01");
  EXPECT_EQ(back.meta("absent", "x"), "x");
  EXPECT_EQ(back.table.names, tr.table.names);
  EXPECT_EQ(back.table.units, tr.table.units);
  EXPECT_EQ(back.table.time, tr.table.time);
  for (std::size_t c = 0; c < tr.table.cols(); ++c)
    for (std::size_t r = 0; r < tr.table.rows(); ++r) {
      const double a = tr.table.columns[c][r], b = back.table.columns[c][r];
      if (std::isnan(a)) EXPECT_TRUE(std::isnan(b));
      else EXPECT_EQ(a, b);  // bit-exact
    }
  // overwrite atomically
  tr.table.columns[0][0] = 0.5;
  write_gaitid_csv(path, tr);
  EXPECT_EQ(read_gaitid_csv(path).table.columns[0][0], 0.5);
  // writing into a missing folder fails with a ReadError naming the file
  EXPECT_READ_ERROR(write_gaitid_csv(tmp.file("no/such/dir/t.csv"), tr), "t.csv");
}

TEST(GaitidCsv, FormatIsDocumentedLayout) {
  Trial tr;
  tr.table.time = {0.0, 0.5};
  tr.table.add_column("x", "m", {1.0, 2.0});
  tr.metadata = {{"rate_hz", "2"}};
  EXPECT_EQ(format_gaitid_csv(tr), "# gaitid trial v1\n# rate_hz: 2\ntime[s],x[m]\n0,1\n0.5,2\n");
  tr.table.names[0] = "bad,name";
  EXPECT_THROW(format_gaitid_csv(tr), ReadError);
}

TEST(Events, HysteresisAndMinimumDuration) {
  std::vector<double> t, f;
  for (int k = 0; k < 1000; ++k) {
    const double tk = 0.001 * k;
    t.push_back(tk);
    double v = 0;
    if (tk >= 0.1 && tk < 0.5) v = 600;
    if (tk >= 0.5 && tk < 0.51) v = 15;   // between off and on: still in contact
    if (tk >= 0.7 && tk < 0.72) v = 300;  // 20 ms spike: dropped by min duration
    f.push_back(v);
  }
  auto w = detect_stance(t, f);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NEAR(w[0].start, 0.1, 1e-9);  // first loaded sample
  EXPECT_NEAR(w[0].end, 0.51, 1e-9);   // first unloaded sample
  StanceOptions interp;
  interp.interpolate = true;
  w = detect_stance(t, f, interp);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NEAR(w[0].start, 0.1 - 0.001 + 0.001 * 20.0 / 600.0, 1e-9);
  EXPECT_NEAR(w[0].end, 0.51 - 0.001 + 0.001 * (15.0 - 10.0) / 15.0, 1e-9);
  EXPECT_TRUE(w[0].complete());
  EXPECT_EQ(heel_strikes(w).size(), 1u);
  EXPECT_THROW(detect_stance({0.0}, {1.0, 2.0}), std::invalid_argument);
}
