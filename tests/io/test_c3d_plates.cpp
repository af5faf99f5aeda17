// Force plates of TYPE 1 and 3 on the published reader-test files, and ZERO / TYPE 4 on hand-written
// files: the expected force, COP and free moment are computed here, per sample, from the raw analog
// channels with the C3D user guide's (types 1, 4, ZERO) and Kistler's (type 3) formulas, written out
// below independently of tools/io/src/c3d.cpp's plate code. Only the analog scaling
// ((raw - OFFSET) x SCALE x GEN_SCALE, checked against ezc3d's expectations in test_c3d.cpp) is shared.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "gaitid/io/c3d.hpp"
#include "test_helpers.hpp"

using namespace gaitid::io;
using gaitid::io::test::C3DParam;
using gaitid::io::test::C3DWriter;
using gaitid::io::test::TempDir;

namespace {

// The plate's axes in the lab (columns x, y, z) from CORNERS (C3D user guide: corner 1 in the +x+y
// quadrant, 2 in -x+y, 3 in -x-y, 4 in +x-y; z = x cross y), made orthonormal about x.
struct Plate {
  Eigen::Matrix3d R;
  Eigen::Vector3d centre;
};
Plate plate_frame(const C3DFile& f, int p, double to_m) {
  const auto& c = f.get("FORCE_PLATFORM", "CORNERS").values;
  Eigen::Vector3d k[4];
  for (int i = 0; i < 4; ++i) k[i] = Eigen::Vector3d(c[(p * 4 + i) * 3], c[(p * 4 + i) * 3 + 1], c[(p * 4 + i) * 3 + 2]) * to_m;
  const Eigen::Vector3d ex = (k[0] - k[1]).normalized();
  const Eigen::Vector3d ez = ex.cross(k[0] - k[3]).normalized();
  Plate out;
  out.R.col(0) = ex, out.R.col(1) = ez.cross(ex), out.R.col(2) = ez;
  out.centre = (k[0] + k[1] + k[2] + k[3]) / 4.0;
  return out;
}

double channel(const C3DFile& f, int p, int j, std::size_t i, int rows) {
  const int ch = static_cast<int>(f.get("FORCE_PLATFORM", "CHANNEL").values[p * rows + j]) - 1;  // 1-based in the file
  return f.analog[ch][i];
}

void expect_vec(const Eigen::Vector3d& got, const Eigen::Vector3d& want, double tol, const std::string& what) {
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(got[j], want[j], tol) << what << " component " << j;
}
}  // namespace

TEST(C3DPlates, Type1StoredCopAndFreeMomentByHand) {
  GAITID_REQUIRE_DATA(path, "c3d/FP_Type1.c3d");
  C3DOptions opt;
  opt.cop_threshold = 1.0;  // the file's plate 1 carries a few newtons only
  const C3DFile f = read_c3d(path, opt);
  ASSERT_EQ(f.plates.size(), 4u);
  ASSERT_TRUE(f.plates[0].supported);
  // plates 2-4 hold uninitialised CORNERS (1e10 m and more): refused, with the reason
  for (int p = 1; p < 4; ++p) {
    EXPECT_FALSE(f.plates[p].supported);
    EXPECT_NE(f.plates[p].note.find("implausible FORCE_PLATFORM:CORNERS"), std::string::npos) << f.plates[p].note;
  }
  const Plate P = plate_frame(f, 0, 1.0);  // POINT:UNITS m
  // Type 1: Fx Fy Fz (N), COPx COPy (m, plate axes from the surface centre, ORIGIN(3) = 0 here), Tz (N m).
  // The plate never carries 200 N, so the file's polarity is kept.
  int checked = 0;
  for (std::size_t i : {0u, 5u, 101u, 640u, 1267u}) {
    ASSERT_LT(i, f.analog_samples());
    const Eigen::Vector3d Fp(channel(f, 0, 0, i, 6), channel(f, 0, 1, i, 6), channel(f, 0, 2, i, 6));
    const Eigen::Vector3d F = P.R * Fp;
    expect_vec(f.plates[0].force[i], F, 1e-6, "force at sample " + std::to_string(i));
    if (std::fabs(Fp.z()) < 1.0) continue;
    const Eigen::Vector3d cop = P.centre + P.R * Eigen::Vector3d(channel(f, 0, 3, i, 6), channel(f, 0, 4, i, 6), 0.0);
    const Eigen::Vector3d Tz = P.R.col(2) * channel(f, 0, 5, i, 6);
    expect_vec(f.plates[0].cop[i], cop, 1e-6, "COP at sample " + std::to_string(i));
    expect_vec(f.plates[0].moment[i], Tz, 1e-6, "free moment at sample " + std::to_string(i));
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST(C3DPlates, Type3KistlerEightChannelsByHand) {
  GAITID_REQUIRE_DATA(path, "c3d/FP_Type3.c3d");
  const C3DFile f = read_c3d(path);
  ASSERT_EQ(f.plates.size(), 2u);
  ASSERT_TRUE(f.plates[0].supported);
  const auto& origin = f.get("FORCE_PLATFORM", "ORIGIN").values;  // a, b, az0 (mm)
  const auto& poly = f.get("FORCE_PLATFORM", "FPCOPPOLY").values;  // Px1..Px6, Py1..Py6 per plate
  const Plate P = plate_frame(f, 0, 1e-3);
  const double a = origin[0], b = origin[1], az0 = origin[2];  // mm
  ASSERT_DOUBLE_EQ(a, 210.0);
  ASSERT_DOUBLE_EQ(b, 350.0);
  ASSERT_DOUBLE_EQ(az0, -53.0);
  for (std::size_t i = 0; i < f.analog_samples(); i += 3) {
    double c[8];
    for (int j = 0; j < 8; ++j) c[j] = channel(f, 0, j, i, 8);  // fx12 fx34 fy14 fy23 fz1 fz2 fz3 fz4 (N)
    // Kistler's formulae (Kistler, "Multicomponent force plate", type 9281/9287 manual), lengths in mm:
    const double Fx = c[0] + c[1], Fy = c[2] + c[3], Fz = c[4] + c[5] + c[6] + c[7];
    const double Mx = b * (c[4] + c[5] - c[6] - c[7]);
    const double My = a * (-c[4] + c[5] + c[6] - c[7]);
    const double Mz = b * (-c[0] + c[1]) + a * (c[2] - c[3]);
    double ax = (Fx * az0 - My) / Fz, ay = (Fy * az0 + Mx) / Fz;  // COP on the top surface, mm
    const double* px = &poly[0];
    const double* py = &poly[6];
    const double dax = (px[0] * std::pow(ay, 4) + px[1] * ay * ay + px[2]) * ax * ax * ax + (px[3] * std::pow(ay, 4) + px[4] * ay * ay + px[5]) * ax;
    const double day = (py[0] * std::pow(ax, 4) + py[1] * ax * ax + py[2]) * ay * ay * ay + (py[3] * std::pow(ax, 4) + py[4] * ax * ax + py[5]) * ay;
    ax -= dax, ay -= day;
    const double Tz = (Mz - Fy * ax + Fx * ay) * 1e-3;  // about the (corrected) COP, N m
    // The channels carry the reaction on the subject pointing up the lab here (z of the plate points down).
    const Eigen::Vector3d F = P.R * Eigen::Vector3d(Fx, Fy, Fz);
    ASSERT_GT(F.z(), 200.0);
    expect_vec(f.plates[0].force[i], F, 1e-6, "force at sample " + std::to_string(i));
    expect_vec(f.plates[0].cop[i], P.centre + P.R * Eigen::Vector3d(ax, ay, 0.0) * 1e-3, 1e-6, "COP at sample " + std::to_string(i));
    expect_vec(f.plates[0].moment[i], P.R.col(2) * Tz, 1e-6, "free moment at sample " + std::to_string(i));
    // the correction moves the COP by a fraction of a millimetre to a few millimetres, not more
    EXPECT_LT(std::hypot(dax, day), 5.0);
  }
}

namespace {
// One type-2 or type-4 plate, level (z up), centre at (1, 0.5, 0) m, 6 channels, 10 frames; the
// first 3 frames hold only a constant amplifier offset (the ZERO baseline), then a load.
C3DWriter plate_file(int type, const std::array<double, 6>& offset, const std::array<double, 6>& load, bool zero) {
  C3DWriter w;
  w.rate = 100, w.spf = 2, w.frames = 10, w.npoints = 1, w.nchan = 6;
  w.points.assign(w.frames, std::vector<double>{0, 0, 0, 0});
  w.analog.assign(6, std::vector<double>(w.frames * w.spf));
  for (int c = 0; c < 6; ++c)
    for (std::size_t i = 0; i < w.frames * w.spf; ++i) w.analog[c][i] = offset[c] + (i >= 6 ? load[c] : 0.0);
  w.add({"POINT", "USED", 2, {}, {1}, {}});
  w.add({"POINT", "UNITS", -1, {2}, {}, {"m"}});
  w.add({"POINT", "LABELS", -1, {4, 1}, {}, {"M1"}});
  w.add({"POINT", "RATE", 4, {}, {100}, {}});
  w.add({"POINT", "FRAMES", 2, {}, {10}, {}});
  w.add({"POINT", "SCALE", 4, {}, {-1}, {}});
  w.add({"ANALOG", "USED", 2, {}, {6}, {}});
  w.add({"ANALOG", "RATE", 4, {}, {200}, {}});
  w.add({"ANALOG", "GEN_SCALE", 4, {}, {1}, {}});
  w.add({"ANALOG", "SCALE", 4, {6}, {1, 1, 1, 1, 1, 1}, {}});
  w.add({"ANALOG", "OFFSET", 2, {6}, {0, 0, 0, 0, 0, 0}, {}});
  w.add({"ANALOG", "LABELS", -1, {3, 6}, {}, {"FX", "FY", "FZ", "MX", "MY", "MZ"}});
  w.add({"ANALOG", "UNITS", -1, {3, 6}, {}, {"N", "N", "N", "Nm", "Nm", "Nm"}});
  w.add({"FORCE_PLATFORM", "USED", 2, {}, {1}, {}});
  w.add({"FORCE_PLATFORM", "TYPE", 2, {1}, {static_cast<double>(type)}, {}});
  w.add({"FORCE_PLATFORM", "CHANNEL", 2, {6, 1}, {1, 2, 3, 4, 5, 6}, {}});
  // corners 1..4 at (+x+y), (-x+y), (-x-y), (+x-y) around (1, 0.5, 0): plate axes = lab axes
  w.add({"FORCE_PLATFORM", "CORNERS", 4, {3, 4, 1}, {1.2, 0.8, 0, 0.8, 0.8, 0, 0.8, 0.2, 0, 1.2, 0.2, 0}, {}});
  w.add({"FORCE_PLATFORM", "ORIGIN", 4, {3, 1}, {0, 0, -0.04}, {}});  // transducer 40 mm under the surface
  if (zero) w.add({"FORCE_PLATFORM", "ZERO", 2, {2}, {1, 3}, {}});
  return w;
}
}  // namespace

TEST(C3DPlates, ZeroBaselineAndCalMatrixByHand) {
  TempDir tmp;
  const std::array<double, 6> offset{3, -2, 15, 0.5, -0.25, 0.1};
  const std::array<double, 6> load{40, -30, 700, 35, -70, 2};  // plate axes, moments about the transducer (N m)
  // Type 2 with ZERO = [1, 3]: the mean of frames 1-3 (the offset) is removed from every channel.
  {
    const C3DFile f = read_c3d(tmp.write("zero.c3d", plate_file(2, offset, load, true).build()));
    ASSERT_EQ(f.plates.size(), 1u);
    const auto& pl = f.plates[0];
    ASSERT_TRUE(pl.supported) << pl.note;
    EXPECT_EQ(pl.zero_frames[0], 1);
    EXPECT_EQ(pl.zero_frames[1], 3);
    const std::size_t i = 10;
    expect_vec(pl.force[i], Eigen::Vector3d(40, -30, 700), 1e-4, "force");
    // COP on the surface, h = 0.04 m above the transducer: x = (h Fx - My) / Fz, y = (Mx + h Fy) / Fz
    const double h = 0.04, x = (h * 40 - (-70)) / 700, y = (35 + h * -30) / 700;
    expect_vec(pl.cop[i], Eigen::Vector3d(1 + x, 0.5 + y, 0), 1e-6, "COP");
    expect_vec(pl.moment[i], Eigen::Vector3d(0, 0, 2 - x * -30 + y * 40), 1e-5, "free moment");
    expect_vec(pl.force[1], Eigen::Vector3d::Zero(), 1e-5, "unloaded after the baseline");
    // without ZERO the offset stays in
    const C3DFile g = read_c3d(tmp.write("nozero.c3d", plate_file(2, offset, load, false).build()));
    EXPECT_EQ(g.plates[0].zero_frames[0], 0);
    expect_vec(g.plates[0].force[i], Eigen::Vector3d(43, -32, 715), 1e-4, "force with the offset");
  }
  // Type 4: the channels are CAL_MATRIX^-1 of the load; the reader multiplies them back.
  {
    Eigen::Matrix<double, 6, 6> C = Eigen::Matrix<double, 6, 6>::Identity();
    C(0, 1) = 0.02, C(1, 0) = -0.015, C(2, 3) = 0.5, C(5, 2) = 0.001, C(3, 3) = 1.1;
    Eigen::Matrix<double, 6, 1> L;
    for (int j = 0; j < 6; ++j) L[j] = load[j];
    const Eigen::Matrix<double, 6, 1> raw = C.inverse() * L;
    std::array<double, 6> r{};
    for (int j = 0; j < 6; ++j) r[j] = raw[j];
    C3DWriter w = plate_file(4, {0, 0, 0, 0, 0, 0}, r, false);
    std::vector<double> cm;  // column-major, as the parameter stores a [6,6] array
    for (int c = 0; c < 6; ++c)
      for (int rr = 0; rr < 6; ++rr) cm.push_back(C(rr, c));
    w.add({"FORCE_PLATFORM", "CAL_MATRIX", 4, {6, 6, 1}, cm, {}});
    const C3DFile f = read_c3d(tmp.write("type4.c3d", w.build()));
    ASSERT_TRUE(f.plates[0].supported) << f.plates[0].note;
    expect_vec(f.plates[0].force[10], Eigen::Vector3d(40, -30, 700), 1e-3, "type-4 force");
    const double h = 0.04, x = (h * 40 - (-70)) / 700;
    EXPECT_NEAR(f.plates[0].cop[10].x(), 1 + x, 1e-5);
    // without CAL_MATRIX a type-4 plate cannot be converted, and says so
    const C3DFile g = read_c3d(tmp.write("type4_nocal.c3d", plate_file(4, {0, 0, 0, 0, 0, 0}, r, false).build()));
    EXPECT_FALSE(g.plates[0].supported);
    EXPECT_NE(g.plates[0].note.find("CAL_MATRIX"), std::string::npos) << g.plates[0].note;
  }
}
