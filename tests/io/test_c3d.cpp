#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>

#include "gaitid/io/c3d.hpp"
#include "gaitid/io/events.hpp"
#include "test_helpers.hpp"

using namespace gaitid::io;
using gaitid::io::test::C3DParam;
using gaitid::io::test::C3DWriter;
using gaitid::io::test::TempDir;

namespace {

// Synthetic trial: 2 markers, 5 frames at 100 Hz, 7 analog channels (6 plate + 1 extra) at 1 kHz,
// one AMTI-like plate (z down) whose channels carry the action on the plate, a known GRF, COP and
// free moment; 3 events.
struct Synthetic {
  C3DWriter w;
  Eigen::Vector3d grf{50, 20, 700}, cop{1.1, 0.45, 0.0};
  double free_moment = 3.0;  // N m about lab +z, on the subject
  std::vector<double> extra;  // expected scaled extra channel
};

Synthetic make_synthetic(int proc, bool floats) {
  Synthetic s;
  C3DWriter& w = s.w;
  w.proc = proc;
  w.floats = floats;
  w.point_scale = 0.1;
  w.rate = 100;
  w.spf = 10;
  w.frames = 5;
  w.npoints = 2;
  w.nchan = 7;
  for (std::size_t f = 0; f < w.frames; ++f) {
    std::vector<double> p = {1000.0 + f, 200.5, 950.0, 1.5,  // marker A (mm), residual 1.5 mm
                             -300.0, 400.0 + 2.0 * f, 10.0, (f == 2 ? -1.0 : 0.5)};  // B invalid in frame 2
    w.points.push_back(p);
  }
  // plate geometry: centre (1000, 500, 0) mm; plate x = lab x, plate y = -lab y, z = -lab z
  const double a = 250, b = 300;
  const Eigen::Vector3d C(1.0, 0.5, 0.0);
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // columns: plate axes in lab
  auto lab = [&](double px, double py) { return Eigen::Vector3d(C * 1000 + R * Eigen::Vector3d(px, py, 0)); };
  std::vector<Eigen::Vector3d> corners = {lab(a, b), lab(-a, b), lab(-a, -b), lab(a, -b)};
  // transducer 40 mm below the surface; ORIGIN stored AMTI-style (0,0,+40) in plate axes
  const Eigen::Vector3d O = C - Eigen::Vector3d(0, 0, 0.040);
  const Eigen::Vector3d A = -s.grf;                            // action on the plate, lab
  const Eigen::Vector3d Tfree = -Eigen::Vector3d(0, 0, s.free_moment);
  const Eigen::Vector3d MO = (s.cop - O).cross(A) + Tfree;       // about O, lab
  const Eigen::Vector3d Fp = R.transpose() * A, Mp = R.transpose() * MO * 1000.0;  // N, N mm
  const double scale[7] = {0.1, 0.1, 0.5, 10, 10, 5, 0.01};
  const double offset[7] = {100, -50, 0, 20, 0, 0, 2048};
  const double gen = 2.0;
  const double value[6] = {Fp.x(), Fp.y(), Fp.z(), Mp.x(), Mp.y(), Mp.z()};
  const std::size_t ns = w.frames * w.spf;
  w.analog.assign(7, std::vector<double>(ns));
  for (std::size_t k = 0; k < ns; ++k) {
    for (int c = 0; c < 6; ++c) {
      double raw = value[c] / (scale[c] * gen) + offset[c];
      w.analog[c][k] = floats ? raw : std::round(raw);
    }
    double e = std::sin(0.1 * k);                  // extra channel, volts
    double raw = e / (scale[6] * gen) + offset[6];
    w.analog[6][k] = floats ? raw : std::round(raw);
    s.extra.push_back((w.analog[6][k] - offset[6]) * scale[6] * gen);
  }
  w.add({"POINT", "USED", 2, {}, {2}, {}});
  w.add({"POINT", "SCALE", 4, {}, {floats ? -0.1 : 0.1}, {}});
  w.add({"POINT", "RATE", 4, {}, {100}, {}});
  w.add({"POINT", "FRAMES", 2, {}, {5}, {}});
  w.add({"POINT", "UNITS", -1, {2}, {}, {"mm"}});
  w.add({"POINT", "LABELS", -1, {4, 2}, {}, {"A", "B"}});
  w.add({"ANALOG", "USED", 2, {}, {7}, {}});
  w.add({"ANALOG", "RATE", 4, {}, {1000}, {}});
  w.add({"ANALOG", "GEN_SCALE", 4, {}, {gen}, {}});
  w.add({"ANALOG", "SCALE", 4, {7}, std::vector<double>(scale, scale + 7), {}});
  w.add({"ANALOG", "OFFSET", 2, {7}, std::vector<double>(offset, offset + 7), {}});
  w.add({"ANALOG", "LABELS", -1, {4, 7}, {}, {"Fx1", "Fy1", "Fz1", "Mx1", "My1", "Mz1", "EMG"}});
  w.add({"ANALOG", "UNITS", -1, {3, 7}, {}, {"N", "N", "N", "Nmm", "Nmm", "Nmm", "V"}});
  w.add({"FORCE_PLATFORM", "USED", 2, {}, {1}, {}});
  w.add({"FORCE_PLATFORM", "TYPE", 2, {1}, {2}, {}});
  w.add({"FORCE_PLATFORM", "CHANNEL", 2, {6, 1}, {1, 2, 3, 4, 5, 6}, {}});
  std::vector<double> cv;
  for (auto& c : corners) cv.insert(cv.end(), {c.x(), c.y(), c.z()});
  w.add({"FORCE_PLATFORM", "CORNERS", 4, {3, 4, 1}, cv, {}});
  w.add({"FORCE_PLATFORM", "ORIGIN", 4, {3, 1}, {0, 0, 40}, {}});
  w.add({"EVENT", "USED", 2, {}, {3}, {}});
  w.add({"EVENT", "CONTEXTS", -1, {5, 3}, {}, {"Right", "Left", "Right"}});
  w.add({"EVENT", "LABELS", -1, {11, 3}, {}, {"Foot Off", "Foot Strike", "Foot Strike"}});
  w.add({"EVENT", "TIMES", 4, {2, 3}, {0, 0.03, 0, 0.01, 1, 0.5}, {}});
  // a 3-d byte array and a 2-d char array of another group, to exercise the parameter reader
  w.groups.push_back("MISC");
  w.add({"MISC", "CUBE", 1, {2, 2, 2}, {1, 2, 3, 4, 5, 6, 7, 250}, {}});
  w.add({"MISC", "GRID", -1, {3, 2, 2}, {}, {"ab", "cde", "f", ""}});
  return s;
}

void check_synthetic(const C3DFile& f, const Synthetic& s, int proc, bool floats) {
  SCOPED_TRACE("processor " + std::to_string(proc) + (floats ? " float" : " int"));
  EXPECT_EQ(f.processor, proc);
  EXPECT_EQ(f.float_data, floats);
  EXPECT_EQ(f.frames, 5u);
  EXPECT_DOUBLE_EQ(f.point_rate, 100.0);
  ASSERT_EQ(f.point_count(), 2u);
  EXPECT_EQ(f.point_labels[0], "A");
  EXPECT_EQ(f.point_labels[1], "B");
  const double tol = floats ? 1e-6 : 1e-4 + 0.05e-3;
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_NEAR(f.point(k, 0).x(), (1000.0 + k) * 1e-3, tol);
    EXPECT_NEAR(f.point(k, 0).y(), 0.2005, tol);
    EXPECT_NEAR(f.point(k, 0).z(), 0.950, tol);
    EXPECT_NEAR(f.residuals[k * 2], 1.5, 0.11);
    if (k == 2) {
      EXPECT_TRUE(std::isnan(f.point(k, 1).x()));
      EXPECT_LT(f.residuals[k * 2 + 1], 0);
    } else {
      EXPECT_NEAR(f.point(k, 1).y(), (400.0 + 2.0 * k) * 1e-3, tol);
    }
  }
  ASSERT_EQ(f.analog_count(), 7u);
  EXPECT_DOUBLE_EQ(f.analog_rate, 1000.0);
  ASSERT_EQ(f.analog_samples(), 50u);
  for (std::size_t k = 0; k < 50; ++k) EXPECT_NEAR(f.analog[6][k], s.extra[k], 1e-5);
  EXPECT_EQ(f.analog_labels[6], "EMG");
  EXPECT_EQ(f.analog_units[3], "Nmm");
  // plate
  ASSERT_EQ(f.plates.size(), 1u);
  const auto& pl = f.plates[0];
  ASSERT_TRUE(pl.supported);
  EXPECT_NEAR(pl.centre.x(), 1.0, 1e-9);
  EXPECT_NEAR(pl.axes.col(2).z(), -1.0, 1e-12);
  EXPECT_EQ(pl.sign, -1.0);  // channels carried the action on the plate
  const double ftol = floats ? 1e-3 : 0.25, ctol = floats ? 1e-5 : 2e-3;
  for (std::size_t k = 0; k < 50; k += 7) {
    EXPECT_NEAR(pl.force[k].x(), s.grf.x(), ftol);
    EXPECT_NEAR(pl.force[k].y(), s.grf.y(), ftol);
    EXPECT_NEAR(pl.force[k].z(), s.grf.z(), ftol);
    EXPECT_NEAR(pl.cop[k].x(), s.cop.x(), ctol);
    EXPECT_NEAR(pl.cop[k].y(), s.cop.y(), ctol);
    EXPECT_NEAR(pl.cop[k].z(), 0.0, 1e-9);
    EXPECT_NEAR(pl.moment[k].z(), s.free_moment, floats ? 1e-4 : 0.2);
    EXPECT_NEAR(pl.moment[k].x(), 0.0, 1e-9);
  }
  // events (sorted)
  ASSERT_EQ(f.events.size(), 3u);
  EXPECT_EQ(f.events[0].context, "Left");
  EXPECT_EQ(f.events[0].label, "Foot Strike");
  EXPECT_NEAR(f.events[0].time, 0.01, 1e-6);
  EXPECT_EQ(f.events[1].label, "Foot Off");
  EXPECT_NEAR(f.events[2].time, 60.5, 1e-5);
  // generic parameters
  const auto& cube = f.get("misc", "cube");
  ASSERT_EQ(cube.dims, (std::vector<int>{2, 2, 2}));
  EXPECT_EQ(cube.values.back(), 250);
  const auto& grid = f.get("MISC", "GRID");
  ASSERT_EQ(grid.strings.size(), 4u);
  EXPECT_EQ(grid.strings[0], "ab");
  EXPECT_EQ(grid.strings[1], "cde");
  EXPECT_EQ(grid.strings[3], "");
  EXPECT_EQ(f.find("MISC", "NOPE"), nullptr);
  EXPECT_THROW(f.get("MISC", "NOPE"), ReadError);
  // tables
  Table mt = f.marker_table();
  EXPECT_EQ(mt.cols(), 6u);
  EXPECT_NEAR(mt["A.z"][0], 0.95, tol);
  Table at = f.analog_table();
  EXPECT_EQ(at.column("EMG"), 6);
}

}  // namespace

TEST(C3D, DecFloatConversion) {
  std::uint8_t one[4] = {0x80, 0x40, 0x00, 0x00};  // VAX F-float 1.0
  EXPECT_FLOAT_EQ(dec_to_float(one), 1.0f);
  for (float v : {1.0f, -2.5f, 0.001f, 123456.75f, -0.0762323f, 3.0e20f}) {
    std::uint8_t b[4];
    float_to_dec(v, b);
    EXPECT_FLOAT_EQ(dec_to_float(b), v);
  }
  std::uint8_t zero[4] = {0, 0, 0, 0};
  EXPECT_EQ(dec_to_float(zero), 0.0f);
}

TEST(C3D, SyntheticAllProcessorsAndFormats) {
  TempDir tmp;
  for (int proc : {84, 85, 86})
    for (bool floats : {true, false}) {
      Synthetic s = make_synthetic(proc, floats);
      auto bytes = s.w.build();
      const std::string path =
          tmp.write("syn_" + std::to_string(proc) + (floats ? "f" : "i") + ".c3d", bytes);
      C3DFile f = read_c3d(path);
      check_synthetic(f, s, proc, floats);
    }
}

TEST(C3D, UnsignedAnalogFormat) {
  Synthetic s = make_synthetic(84, false);
  s.w.analog[6].assign(50, 40000);  // above int16 range: only valid as unsigned
  s.w.add({"ANALOG", "FORMAT", -1, {8}, {}, {"UNSIGNED"}});
  TempDir tmp;
  C3DFile f = read_c3d(tmp.write("u.c3d", s.w.build()));
  EXPECT_NEAR(f.analog[6][0], (40000 - 2048) * 0.01 * 2.0, 1e-4);  // SCALE is a float
}

TEST(C3D, QualisysRealFile) {
  GAITID_REQUIRE_DATA(path, "c3d/Qualisys.c3d");
  C3DFile f = read_c3d(path);
  EXPECT_EQ(f.processor, 84);
  EXPECT_TRUE(f.float_data);
  EXPECT_EQ(f.point_count(), 55u);
  EXPECT_DOUBLE_EQ(f.point_rate, 200.0);
  EXPECT_EQ(f.frames, 340u);
  EXPECT_EQ(f.analog_count(), 69u);
  EXPECT_DOUBLE_EQ(f.analog_rate, 2000.0);
  EXPECT_EQ(f.analog_samples(), 3400u);
  EXPECT_EQ(f.point_units, "mm");
  ASSERT_EQ(f.plates.size(), 2u);
  // marker positions in metres and plausible (lab volume of a few metres)
  const int heel = f.point_index("L_FCC");
  int valid = 0;
  for (std::size_t k = 0; k < f.frames; ++k) {
    auto p = f.point(k, heel);
    if (std::isnan(p.x())) continue;
    ++valid;
    EXPECT_LT(p.norm(), 5.0);
    EXPECT_GT(p.z(), -0.02);
    EXPECT_LT(p.z(), 0.4);
  }
  EXPECT_GT(valid, 100);
  // events
  ASSERT_EQ(f.events.size(), 7u);
  std::vector<std::string> labels;
  for (auto& e : f.events) labels.push_back(e.label);
  EXPECT_EQ(labels, (std::vector<std::string>{"LHS", "RTO", "RHS", "LTO", "LHS", "RTO", "RHS"}));
  EXPECT_NEAR(f.events[0].time, 3.59, 1e-4);
  // force onsets on the plates against the events (left on plate 1, right on plate 2)
  std::vector<double> t(f.analog_samples());
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = f.analog_time(k);
  double bw_single[2];
  for (int p = 0; p < 2; ++p) {
    const auto& pl = f.plates[p];
    ASSERT_TRUE(pl.supported);
    EXPECT_EQ(pl.up_axis, 2);
    std::vector<double> fz(t.size());
    for (std::size_t k = 0; k < t.size(); ++k) fz[k] = pl.force[k].z();
    auto w = detect_stance(t, fz);
    ASSERT_EQ(w.size(), 1u) << "plate " << p + 1;
    const double hs = p == 0 ? f.events[0].time : f.events[2].time;   // LHS / RHS
    const double to = p == 0 ? f.events[3].time : f.events[5].time;   // LTO / RTO
    std::cout << "[ Qualisys ] plate " << p + 1 << " contact " << w[0].start << "-" << w[0].end
              << " s; events " << hs << "-" << to << " s\n";
    EXPECT_NEAR(w[0].start, hs, 0.02);
    EXPECT_NEAR(w[0].end, to, 0.02);
    // single support of this foot: between the other foot's toe-off and heel strike
    const double ss0 = p == 0 ? f.events[1].time : f.events[3].time;  // RTO / LTO
    const double ss1 = p == 0 ? f.events[2].time : f.events[4].time;  // RHS / LHS
    double sum = 0;
    int n = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] > ss0 && t[k] < ss1) sum += fz[k], ++n;
    ASSERT_GT(n, 100);
    bw_single[p] = sum / n;
    EXPECT_GT(bw_single[p], 500.0);
    EXPECT_LT(bw_single[p], 1000.0);
    // COP inside the plate while loaded
    const double xmin = std::min({pl.corners[0].x(), pl.corners[2].x()}) - 0.01;
    const double xmax = std::max({pl.corners[0].x(), pl.corners[2].x()}) + 0.01;
    const double ymin = std::min({pl.corners[0].y(), pl.corners[2].y()}) - 0.01;
    const double ymax = std::max({pl.corners[0].y(), pl.corners[2].y()}) + 0.01;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (fz[k] > 100) {
        EXPECT_GT(pl.cop[k].x(), xmin);
        EXPECT_LT(pl.cop[k].x(), xmax);
        EXPECT_GT(pl.cop[k].y(), ymin);
        EXPECT_LT(pl.cop[k].y(), ymax);
      }
  }
  // Body weight from one step, left mid-single-support to right mid-single-support: all the
  // load is on the two plates and the vertical COM velocity is about the same at both ends.
  const double ta = 0.5 * (f.events[1].time + f.events[2].time);
  const double tb = 0.5 * (f.events[3].time + f.events[4].time);
  double sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= ta && t[k] <= tb) sum += f.plates[0].force[k].z() + f.plates[1].force[k].z(), ++n;
  const double bw = sum / n;
  std::cout << "[ Qualisys ] mean vertical GRF in single support: left " << bw_single[0]
            << " N, right " << bw_single[1] << " N; step-averaged " << bw << " N = "
            << bw / 9.81 << " kg\n";
  EXPECT_GT(bw / 9.81, 50.0);
  EXPECT_LT(bw / 9.81, 100.0);
}

TEST(C3D, ViconStandardRealFile) {
  GAITID_REQUIRE_DATA(path, "c3d/C3D_standard.c3d");
  C3DFile f = read_c3d(path);
  EXPECT_EQ(f.processor, 84);
  EXPECT_EQ(f.point_count(), 33u);
  EXPECT_DOUBLE_EQ(f.point_rate, 100.0);
  EXPECT_EQ(f.frames, 2234u);
  EXPECT_EQ(f.analog_count(), 12u);
  EXPECT_DOUBLE_EQ(f.analog_rate, 1000.0);
  EXPECT_EQ(f.analog_samples(), 22340u);
  ASSERT_EQ(f.plates.size(), 2u);
  EXPECT_EQ(f.get("SUBJECTS", "NAMES").text(), "ABI_37_V3");
  EXPECT_EQ(f.analog_units[3], "Nmm");
  EXPECT_DOUBLE_EQ(f.plates[0].moment_scale, 1e-3);
  // Treadmill: over the whole trial the mean total vertical force is the body weight.
  double sum = 0;
  for (std::size_t k = 0; k < f.analog_samples(); ++k)
    sum += f.plates[0].force[k].z() + f.plates[1].force[k].z();
  const double bw = sum / f.analog_samples();
  double p0 = 0;
  for (std::size_t k = 0; k < f.analog_samples(); ++k) p0 += f.plates[0].force[k].z();
  p0 /= f.analog_samples();
  std::cout << "[ C3D_standard ] mean vertical: plate1 " << p0 << " N, both " << bw << " N = "
            << bw / 9.81 << " kg\n";
  EXPECT_GT(p0, 500.0);
  EXPECT_LT(p0, 1000.0);
}
