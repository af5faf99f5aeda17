// Stance from foot-marker kinematics (io::detect_stance_markers) against events found independently:
// subject01's vertical GRF (the dataset README: right stance 0.618-1.410 s, left 1.247-2.018 s) and
// Qualisys.c3d's own EVENT group (the lab's heel strikes and toe offs); a synthetic foot with known
// contact times; bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "gaitid/io/c3d.hpp"
#include "gaitid/io/events.hpp"
#include "gaitid/io/opensim.hpp"
#include "test_helpers.hpp"

using namespace gaitid::io;

namespace {
std::vector<double> col(const Table& t, const std::string& n) { return t[n]; }
}  // namespace

// A foot that swings forward along a raised arc and stands still on a belt moving at -1 m/s from
// t = 0.3 to 0.9 s: heel and toe 1 cm high while down, 8 cm in swing. Known contact times.
TEST(MarkerEvents, SyntheticFootOnABelt) {
  std::vector<double> t, hx, hy, tx, ty;
  const double belt = -1.0, hs = 0.3, to = 0.9;
  double x = 0;
  for (int i = 0; i <= 150; ++i) {
    const double ti = i * 0.01;
    t.push_back(ti);
    const bool down = ti >= hs && ti <= to;
    const double s = down ? 0.0 : std::sin(M_PI * std::fmod(ti < hs ? ti - hs + 0.6 : ti - to, 0.6) / 0.6);
    x += 0.01 * (down ? belt : 2.5);
    hx.push_back(x), hy.push_back(0.01 + 0.07 * s);
    tx.push_back(x + 0.2), ty.push_back(0.01 + 0.07 * s);
  }
  MarkerStanceOptions o;
  o.belt_speed = NAN;  // estimated from the low heel
  double belt_used = 0;
  const auto w = detect_stance_markers(t, hx, hy, tx, ty, o, &belt_used);
  EXPECT_NEAR(belt_used, belt, 1e-9);
  ASSERT_FALSE(w.empty());
  const StanceWindow* c = nullptr;
  for (const auto& x : w) if (x.complete()) c = &x;
  ASSERT_NE(c, nullptr);
  EXPECT_NEAR(c->start, hs, 0.011);
  EXPECT_NEAR(c->end, to, 0.011);
}

TEST(MarkerEvents, Subject01AgainstTheForcePlates) {
  GAITID_REQUIRE_DATA(trc_path, "opensim_subject01/subject01_walk.trc");
  GAITID_REQUIRE_DATA(grf_path, "opensim_subject01/subject01_walk_grf.mot");
  const TrcData trc = read_trc(trc_path);
  const StorageData grf = read_storage(grf_path);
  StanceOptions fo;
  fo.on_threshold = fo.off_threshold = 20.0;  // the README's rule
  fo.interpolate = true;
  for (const std::string side : {"R", "L"}) {
    const auto& T = trc.table;
    MarkerStanceOptions o;
    o.belt_speed = NAN;
    double belt = 0;
    const auto mk = detect_stance_markers(T.time, col(T, side + ".Heel.x"), col(T, side + ".Heel.y"),
                                          col(T, side + ".Toe.Tip.x"), col(T, side + ".Toe.Tip.y"), o, &belt);
    const auto fz = detect_stance(grf.table.time, col(grf.table, side == "R" ? "ground_force_vy" : "1_ground_force_vy"), fo);
    EXPECT_NEAR(belt, -1.13, 0.03) << side;  // README / PROBE.md: about -1.13 m/s
    int matched = 0;
    for (const auto& f : fz) {
      if (!f.complete()) continue;
      for (const auto& m : mk) {
        if (!m.complete() || std::abs(m.start - f.start) > 0.1) continue;
        ++matched;
        std::cout << "[ subject01 " << side << " ] markers " << m.start << "-" << m.end << " s, force " << f.start << "-"
                  << f.end << " s: heel strike " << 1e3 * (m.start - f.start) << " ms, toe off "
                  << 1e3 * (m.end - f.end) << " ms\n";
        EXPECT_NEAR(m.start, f.start, 0.035) << side;  // two 60 Hz frames; measured -18 / -28 ms
        EXPECT_NEAR(m.end, f.end, 0.035) << side;  // measured +19 / +25 ms
      }
    }
    EXPECT_EQ(matched, 1) << side << ": one complete force stance per foot in this recording";
  }
}

TEST(MarkerEvents, QualisysAgainstItsEventGroup) {
  GAITID_REQUIRE_DATA(path, "c3d/Qualisys.c3d");
  const C3DFile f = read_c3d(path);
  for (const std::string side : {"R", "L"}) {
    const int heel = f.point_index(side + "_FCC"), m1 = f.point_index(side + "_FM1"), m5 = f.point_index(side + "_FM5");
    std::vector<double> t, hx, hy, tx, ty;
    for (std::size_t k = 0; k < f.frames; ++k) {
      t.push_back(f.frame_time(k));
      const Eigen::Vector3d h = f.point(k, static_cast<std::size_t>(heel));
      const Eigen::Vector3d m = 0.5 * (f.point(k, static_cast<std::size_t>(m1)) + f.point(k, static_cast<std::size_t>(m5)));
      hx.push_back(h.x()), hy.push_back(h.z()), tx.push_back(m.x()), ty.push_back(m.z());  // z up, x along the walkway
    }
    MarkerStanceOptions o;  // overground: the floor does not move (belt_speed 0)
    // No toe-tip marker: the metatarsal heads lift while the toes still push, so a higher toe
    // threshold; overground the heel lands without the belt's drag, so a lower heel threshold.
    o.heel_height = 0.015;
    o.toe_height = 0.04;
    const auto w = detect_stance_markers(t, hx, hy, tx, ty, o);
    std::vector<double> hs, to;
    for (const auto& e : f.events) {
      if (e.label == side + "HS") hs.push_back(e.time);
      if (e.label == side + "TO") to.push_back(e.time);
    }
    int checked = 0;
    for (const auto& x : w) {
      for (double e : hs)
        if (!x.starts_in_contact && std::abs(x.start - e) < 0.1) {
          std::cout << "[ Qualisys " << side << " ] heel strike " << x.start << " s vs EVENT " << e << " s: "
                    << 1e3 * (x.start - e) << " ms\n";
          EXPECT_NEAR(x.start, e, 0.035);  // measured: -5 to -30 ms
          ++checked;
        }
      for (double e : to)
        if (!x.ends_in_contact && std::abs(x.end - e) < 0.1) {
          std::cout << "[ Qualisys " << side << " ] toe off " << x.end << " s vs EVENT " << e << " s: "
                    << 1e3 * (x.end - e) << " ms\n";
          EXPECT_NEAR(x.end, e, 0.035);  // measured: -14 to +8 ms
          ++checked;
        }
    }
    // every event inside the recording's contacts is found
    int inside = 0;
    for (double e : hs) inside += e > t.front() + 0.02 && e < t.back() - 0.02;
    for (double e : to) inside += e > t.front() + 0.02 && e < t.back() - 0.02;
    EXPECT_EQ(checked, inside) << side;
  }
}

TEST(MarkerEvents, BadInput) {
  const std::vector<double> t{0, 0.01, 0.02}, y{0, 0, 0}, two{0, 0};
  EXPECT_THROW(detect_stance_markers(t, y, y, y, two), std::invalid_argument);
  EXPECT_THROW(detect_stance_markers({0, 0.01, 0.01}, y, y, y, y), std::invalid_argument);
  EXPECT_THROW(detect_stance_markers(two, two, two, two, two), std::invalid_argument);
  MarkerStanceOptions o;
  o.heel_height = 0;
  EXPECT_THROW(detect_stance_markers(t, y, y, y, y, o), std::invalid_argument);
  const std::vector<double> nan(3, NAN);
  EXPECT_TRUE(detect_stance_markers(t, nan, nan, nan, nan).empty());
}
