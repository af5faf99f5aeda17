// Every reader reports bad input as a ReadError naming the file, the place, what was expected
// and what was found. Broken files are generated here in a temp dir.
#include <gtest/gtest.h>

#include <cstring>

#include "gaitid/io/c3d.hpp"
#include "gaitid/io/gaitid_csv.hpp"
#include "gaitid/io/moore2015.hpp"
#include "gaitid/io/opensim.hpp"
#include "test_helpers.hpp"

using namespace gaitid::io;
using gaitid::io::test::C3DParam;
using gaitid::io::test::C3DWriter;
using gaitid::io::test::TempDir;

namespace {
C3DWriter tiny_c3d() {
  C3DWriter w;
  w.frames = 4;
  w.npoints = 1;
  w.nchan = 1;
  w.spf = 2;
  for (int f = 0; f < 4; ++f) w.points.push_back({1.0, 2.0, 3.0, 0.5});
  w.analog.assign(1, std::vector<double>(8, 1.0));
  w.add({"POINT", "LABELS", -1, {2, 1}, {}, {"M1"}});
  w.add({"POINT", "UNITS", -1, {2}, {}, {"mm"}});
  w.add({"ANALOG", "USED", 2, {}, {1}, {}});
  return w;
}
const std::string kTrc =
    "PathFileType\t4\t(X/Y/Z)\tt.trc\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
    "100\t100\t3\t1\tUNITS\t100\t1\t3\n"
    "Frame#\tTime\tM1\t\t\n"
    "\t\tX1\tY1\tZ1\n"
    "\n";
}  // namespace

TEST(BadInput, MissingFiles) {
  EXPECT_READ_ERROR(read_c3d("/nonexistent/x.c3d"), "/nonexistent/x.c3d", "missing");
  EXPECT_READ_ERROR(read_trc("/nonexistent/x.trc"), "/nonexistent/x.trc", "missing");
  EXPECT_READ_ERROR(read_storage("/nonexistent/x.mot"), "x.mot");
  EXPECT_READ_ERROR(read_moore2015("/nonexistent/d.csv"), "d.csv");
  EXPECT_READ_ERROR(read_moore2015_events("/nonexistent/e.csv"), "e.csv");
  EXPECT_READ_ERROR(read_gaitid_csv("/nonexistent/g.csv"), "g.csv");
}

TEST(BadInput, C3DTruncatedUnreadableAndLying) {
  TempDir tmp;
  auto good = tiny_c3d().build();
  ASSERT_NO_THROW(read_c3d(tmp.write("good.c3d", good)));
  // shorter than a header
  std::vector<std::uint8_t> cut(good.begin(), good.begin() + 100);
  EXPECT_READ_ERROR(read_c3d(tmp.write("short.c3d", cut)), "short.c3d", "byte offset 0", "512-byte",
                    "truncated");
  // cut inside the parameter section
  std::vector<std::uint8_t> cutp(good.begin(), good.begin() + 530);
  EXPECT_READ_ERROR(read_c3d(tmp.write("cutp.c3d", cutp)), "cutp.c3d", "byte offset", "truncated");
  // not a C3D at all
  std::vector<std::uint8_t> junk(2048, 'x');
  EXPECT_READ_ERROR(read_c3d(tmp.write("junk.c3d", junk)), "junk.c3d", "byte offset 1", "0x50",
                    "not a C3D");
  // unknown processor
  auto proc = good;
  proc[512 + 3] = 99;
  EXPECT_READ_ERROR(read_c3d(tmp.write("proc.c3d", proc)), "byte offset 515", "processor type", "99");
  // header lies: last frame 4 -> 30000, data beyond EOF
  auto lie = good;
  lie[8] = 30000 & 0xff;
  lie[9] = 30000 >> 8;
  C3DOptions strict;
  strict.strict = true;
  EXPECT_READ_ERROR(read_c3d(tmp.write("lie.c3d", lie), strict), "lie.c3d", "30000 frames",
                    "beyond the end of the file", "holding 4 complete frames", "strict");
  // ... read up to its end by default (a truncated export), with a warning (the zero padding of the
  // last 512-byte block is not read as frames)
  const C3DFile lf = read_c3d(tmp.file("lie.c3d"));
  EXPECT_EQ(lf.frames, 4u);
  EXPECT_EQ(lf.declared_frames, 30000u);
  ASSERT_EQ(lf.warnings.size(), 1u);
  EXPECT_NE(lf.warnings[0].find("declare 30000 frames"), std::string::npos) << lf.warnings[0];
  EXPECT_NE(lf.warnings[0].find("holds 4 complete frames"), std::string::npos) << lf.warnings[0];
  // bad parameter type
  C3DWriter w = tiny_c3d();
  w.add({"POINT", "WEIRD", 2, {}, {1}, {}});
  auto bt = w.build();
  // find "WEIRD" and corrupt the type byte after name + offset
  auto it = std::search(bt.begin(), bt.end(), std::begin("WEIRD"), std::end("WEIRD") - 1);
  ASSERT_NE(it, bt.end());
  *(it + 5 + 2) = 7;
  EXPECT_READ_ERROR(read_c3d(tmp.write("type.c3d", bt)), "parameter WEIRD", "data type", "found 7");
  // analog header disagrees with ANALOG:USED
  C3DWriter u = tiny_c3d();
  u.params.back().numbers = {3};
  EXPECT_READ_ERROR(read_c3d(tmp.write("used.c3d", u.build())), "ANALOG:USED", "1 channels", "found 3");
  // bad unit
  C3DWriter un = tiny_c3d();
  un.params[1].strings = {"ft"};
  EXPECT_READ_ERROR(read_c3d(tmp.write("unit.c3d", un.build())), "POINT:UNITS", "'ft'");
}

TEST(BadInput, TrcErrors) {
  TempDir tmp;
  std::string units = kTrc;
  units.replace(units.find("UNITS"), 5, "m");
  // declared metres, values in the hundreds
  std::string mm_as_m = units + "1\t0.00\t617.2\t1055.3\t170.8\n2\t0.01\t618.0\t1053.2\t168.5\n3\t0.02\t619\t1050\t160\n";
  EXPECT_READ_ERROR(read_trc(tmp.write("a.trc", mm_as_m)), "a.trc", "M1.x", "looks like millimetres");
  std::string mm = kTrc;
  mm.replace(mm.find("UNITS"), 5, "mm");
  std::string nonincr = mm + "1\t0.00\t1\t2\t3\n2\t0.01\t1\t2\t3\n3\t0.01\t1\t2\t3\n";
  EXPECT_READ_ERROR(read_trc(tmp.write("b.trc", nonincr)), "b.trc", "line 9", "non-increasing");
  std::string bad = mm + "1\t0.00\t1\t2\t3\n2\t0.01\t1\tabc\t3\n3\t0.02\t1\t2\t3\n";
  EXPECT_READ_ERROR(read_trc(tmp.write("c.trc", bad)), "c.trc", "line 8", "a number", "'abc'");
  std::string few = mm + "1\t0.00\t1\t2\t3\n";
  EXPECT_READ_ERROR(read_trc(tmp.write("d.trc", few)), "d.trc", "3 frames", "1 rows");
  std::string uk = kTrc;
  uk.replace(uk.find("UNITS"), 5, "furlong");
  EXPECT_READ_ERROR(read_trc(tmp.write("e.trc", uk)), "line 3", "Units mm, cm or m", "furlong");
  // missing marker samples become NaN
  std::string gaps = mm + "1\t0.00\t100\t200\t300\n2\t0.01\t\t\t\n3\t0.02\t100\t200\t300\n";
  TrcData d = read_trc(tmp.write("f.trc", gaps));
  EXPECT_TRUE(std::isnan(d.table["M1.y"][1]));
  auto filled = fill_gaps(d.table, 0.05);
  EXPECT_EQ(filled.size(), 3u);
  EXPECT_NEAR(d.table["M1.y"][1], 0.2, 1e-12);
}

TEST(BadInput, StorageErrors) {
  TempDir tmp;
  const std::string head = "grf\nversion=1\nnRows=3\nnColumns=2\ninDegrees=no\nendheader\ntime\tfy\n";
  EXPECT_NO_THROW(read_storage(tmp.write("ok.mot", head + "0\t1\n0.1\t2\n0.2\t3\n")));
  EXPECT_READ_ERROR(read_storage(tmp.write("a.mot", head + "0\t1\n0.1\t2\n0.1\t3\n")), "a.mot", "line 10",
                    "non-increasing");
  EXPECT_READ_ERROR(read_storage(tmp.write("b.mot", head + "0\t1\n0.1\t2\n")), "b.mot", "3 rows (nRows)",
                    "2 rows");
  EXPECT_READ_ERROR(read_storage(tmp.write("c.mot", "grf\nnRows=1\n")), "c.mot", "endheader", "end of file");
  EXPECT_READ_ERROR(read_storage(tmp.write("d.mot", head + "0\t1\n0.1\n0.2\t3\n")), "d.mot", "line 9",
                    "2 fields", "found 1");
  std::string deg = head;
  deg.replace(deg.find("inDegrees=no"), 12, "inDegrees=maybe");
  EXPECT_READ_ERROR(read_storage(tmp.write("e.mot", deg + "0\t1\n")), "inDegrees", "yes or no", "maybe");
}

TEST(BadInput, MooreAndGaitidCsvErrors) {
  TempDir tmp;
  EXPECT_READ_ERROR(read_moore2015_raw(tmp.write("m.csv", "time,LeftGRF_y\n0,1\n0.01,2\n0.005,3\n")),
                    "m.csv", "line 4", "non-increasing");
  EXPECT_READ_ERROR(read_moore2015_raw(tmp.write("n.csv", "time,LeftGRF_y\n0,1\n0.01\n")), "n.csv",
                    "line 3", "2 comma-separated fields");
  EXPECT_READ_ERROR(read_moore2015_events(tmp.write("e.csv", "lto,rto,lhs\n1,2,3\n")), "e.csv",
                    "line 1", "'rhs'");
  EXPECT_READ_ERROR(read_gaitid_csv(tmp.write("g1.csv", "time[s],x[m]\n0,1\n")), "g1.csv", "line 1",
                    "# gaitid trial v1");
  EXPECT_READ_ERROR(read_gaitid_csv(tmp.write("g2.csv", "# gaitid trial v1\ntime[s],x\n0,1\n")), "g2.csv",
                    "line 2", "name[unit]", "'x'");
  EXPECT_READ_ERROR(
      read_gaitid_csv(tmp.write("g3.csv", "# gaitid trial v1\n# a: b\ntime[s],x[m]\n0,1\n0,2\n")),
      "g3.csv", "line 5", "non-increasing");
  EXPECT_READ_ERROR(
      read_gaitid_csv(tmp.write("g4.csv", "# gaitid trial v1\ntime[s],heel.y[m]\n0,617\n0.01,618\n0.02,640\n")),
      "g4.csv", "heel.y", "looks like millimetres");
  EXPECT_READ_ERROR(read_gaitid_csv(tmp.write("g5.csv", "# gaitid trial v1\ntime[s],x[m]\n0,1\n0.1,zz\n")),
                    "g5.csv", "line 4", "a number for x", "'zz'");
  // NaN gaps read fine and are then filled or rejected by fill_gaps
  Trial t = read_gaitid_csv(
      tmp.write("g6.csv", "# gaitid trial v1\ntime[s],x[m]\n0,1\n0.1,nan\n0.2,3\n0.3,nan\n0.4,nan\n0.5,nan\n0.6,7\n"));
  EXPECT_READ_ERROR(fill_gaps(t.table, 0.2), "g6.csv", "'x'", "0.3-0.5 s");
  EXPECT_TRUE(std::isnan(t.table["x"][1]));  // unchanged after the throw
  auto gaps = fill_gaps(t.table, 0.5);
  EXPECT_EQ(gaps.size(), 2u);
  EXPECT_NEAR(t.table["x"][4], 5.0, 1e-12);
}

// Regressions for inputs found by fuzz_readers.
TEST(BadInput, FuzzRegressions) {
  TempDir tmp;
  // a parameter with 9 dimensions of 255: the element count overflowed size_t
  C3DWriter w = tiny_c3d();
  w.add({"POINT", "HUGE", 1, {255, 255, 255, 255, 255, 255, 255, 255, 255}, {}, {}});
  EXPECT_READ_ERROR(read_c3d(tmp.write("dims.c3d", w.build())), "parameter HUGE", "dimensions");
  // a float residual word far outside the range of an integer (undefined conversion before)
  C3DWriter r = tiny_c3d();
  r.points[1][3] = 1e30;
  C3DFile f;
  ASSERT_NO_THROW(f = read_c3d(tmp.write("res.c3d", r.build())));
  EXPECT_EQ(f.frames, 4u);
}
