#include <gtest/gtest.h>

#include <cmath>

#include "gaitid/io/events.hpp"
#include "gaitid/io/moore2015.hpp"
#include "test_helpers.hpp"

using namespace gaitid::io;

TEST(Moore2015, DataResampled) {
  GAITID_REQUIRE_DATA(path, "moore2015_s15/UnpertPre_data.csv");
  Table raw = read_moore2015_raw(path);
  EXPECT_EQ(raw.rows(), 3001u);
  EXPECT_EQ(raw.cols(), 35u);
  Table t = read_moore2015(path);  // 100 Hz
  EXPECT_NEAR(t.time.back() - t.time.front(), 30.0, 0.05);
  EXPECT_NEAR(t.mean_dt(), 0.01, 1e-12);
  for (std::size_t k = 1; k < t.rows(); ++k) ASSERT_NEAR(t.time[k] - t.time[k - 1], 0.01, 1e-9);
  EXPECT_EQ(t.units[t.column("LeftGRF_y")], "N");
  EXPECT_EQ(t.units[t.column("RightKneeFlexionAngle")], "rad");
  EXPECT_EQ(t.units[t.column("LeftAnklePlantarFlexionMoment")], "N.m");
  // belt speed after the first second
  double belt = 0;
  int n = 0;
  for (std::size_t k = 0; k < t.rows(); ++k)
    if (t.time[k] > 2.0) belt += 0.5 * (t["LeftBeltSpeed"][k] + t["RightBeltSpeed"][k]), ++n;
  EXPECT_NEAR(belt / n, 0.8, 0.05);
  // vertical GRF in single stance near body weight
  const double bw = 79.4 * 9.81;
  const auto& l = t["LeftGRF_y"];
  const auto& r = t["RightGRF_y"];
  double s = 0;
  n = 0;
  for (std::size_t k = 0; k < t.rows(); ++k)
    if (r[k] < 5.0 && l[k] > 100.0) s += l[k], ++n;
    else if (l[k] < 5.0 && r[k] > 100.0) s += r[k], ++n;
  ASSERT_GT(n, 500);
  EXPECT_NEAR(s / n, bw, 0.15 * bw);
  // a resampled value equals linear interpolation of the raw series
  const double tq = t.time[1234];
  EXPECT_NEAR(t["COM_y"][1234], interpolate(raw.time, raw["COM_y"], tq), 1e-12);
}

TEST(Moore2015, Events) {
  GAITID_REQUIRE_DATA(path, "moore2015_s15/UnpertPre_event.csv");
  GAITID_REQUIRE_DATA(data, "moore2015_s15/UnpertPre_data.csv");
  Moore2015Events ev = read_moore2015_events(path);
  EXPECT_EQ(ev.lhs.size(), 21u);
  EXPECT_EQ(ev.rhs.size(), 21u);
  EXPECT_EQ(ev.lto.size(), 21u);
  EXPECT_EQ(ev.rto.size(), 21u);
  EXPECT_NEAR(ev.lto[0], 1.260003, 1e-6);
  EXPECT_NEAR(ev.rhs[0], 2.439947, 1e-6);
  // the stance windows from the GRF agree with the event file (within 2 samples)
  Table t = read_moore2015(data);
  auto w = detect_stance(t.time, t["LeftGRF_y"]);
  int matched = 0;
  for (double hs : ev.lhs)
    for (auto& s : w)
      if (!s.starts_in_contact && std::fabs(s.start - hs) < 0.03) ++matched;
  EXPECT_GE(matched, 19);
}

// The authors' full trials end with a row whose later events are NaN (the recording stopped
// mid-stride): that row's NaN events are left out with a note; NaN anywhere else is still an error.
TEST(Moore2015, EventsLastRowNaNAsPublished) {
  const std::string text = "lto,rto,lhs,rhs\n1.0,1.5,1.2,1.7\n2.0,2.5,2.2,2.7\n3.0,NaN,3.2,NaN\n";
  const Moore2015Events ev = parse_moore2015_events(text, "s15_event.csv");
  EXPECT_EQ(ev.lto, (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(ev.lhs, (std::vector<double>{1.2, 2.2, 3.2}));
  EXPECT_EQ(ev.rto, (std::vector<double>{1.5, 2.5}));
  EXPECT_EQ(ev.rhs, (std::vector<double>{1.7, 2.7}));
  EXPECT_EQ(ev.incomplete, (std::vector<std::string>{"rto", "rhs"}));
  ASSERT_EQ(ev.notes.size(), 1u);
  EXPECT_NE(ev.notes[0].find("s15_event.csv: line 4, the last row, has NaN for rto, rhs"), std::string::npos) << ev.notes[0];
  EXPECT_NE(ev.notes[0].find("incomplete stride skipped"), std::string::npos) << ev.notes[0];
  const std::string middle = "lto,rto,lhs,rhs\n1.0,1.5,1.2,1.7\n2.0,NaN,2.2,2.7\n3.0,3.5,3.2,3.7\n";
  EXPECT_READ_ERROR(parse_moore2015_events(middle, "m_event.csv"), "m_event.csv", "line 3", "a finite time for rto",
                    "NaN is read in the last row only");
}
