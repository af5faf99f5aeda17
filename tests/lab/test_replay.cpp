// Kinematic replay against cases whose penetration and slip are known by hand: a standing leg
// pressed into the floor by a prescribed depth, a foot carried exactly by the belt (no slip), a foot
// dragged over the belt at a known speed, a foot rolling on its heel sphere without slipping, and
// gaitid's own gait pattern, whose pelvis is placed so that the lowest sphere carries a known load.
#include <gtest/gtest.h>

#include <cmath>

#include "gaitid/lab/replay.hpp"
#include "gaitid/identify/synthetic.hpp"

using namespace gaitid;
using namespace gaitid::identify;
using namespace gaitid::lab;

namespace {
constexpr double kBelt = -1.1;

/// All joints straight (hip, knee, ankle, toes 0): thigh and shank vertical, sole horizontal. The hip
/// follows (x(t), y(t)) and the ankle angle a(t); everything else is 0.
template <class FX, class FY, class FA>
Trial standing(FX x, FY y, FA a, double T = 1.0, double rate = 100.0) {
  Trial tr;
  tr.name = "standing";
  tr.subject.mass = 72.6;
  tr.subject.height = 1.80;
  const int n = static_cast<int>(std::round(T * rate));
  for (int i = 0; i <= n; ++i) {
    const double t = i / rate;
    tr.time.push_back(t);
    for (const char* c : core::gait::kCoordinateNames) tr.coordinates[c].push_back(0.0);
    tr.coordinates["pelvis_tx"].back() = x(t);
    tr.coordinates["pelvis_ty"].back() = y(t);
    tr.coordinates["ankle_r"].back() = a(t);
    tr.belt_speed.push_back(kBelt);
    tr.ankle_moment["r"].push_back(0.0);
  }
  tr.stance_side = "r";
  tr.stance_start = 0.1;
  tr.stance_end = 0.9;
  return tr;
}
double leg_length(const core::Anthropometry& a) { return (0.245 + 0.246) * a.height; }  // defaults of build_gait_model
}  // namespace

TEST(Replay, PenetrationOfAPressedStraightLegIsTheDepthImposed) {
  const core::Anthropometry A;
  const double sole = A.foot_r.heel.y();  // heel, metatarsal and toe spheres all rest on this line
  const double d0 = 0.004;
  auto depth = [&](double t) { return d0 * std::sin(M_PI * t); };
  Trial tr = standing([](double t) { return kBelt * t; }, [&](double t) { return leg_length(A) - sole - depth(t); },
                      [](double) { return 0.0; });
  ReplayResult r = replay(tr);
  ASSERT_EQ(r.windows.size(), 1u);
  EXPECT_NEAR(r.windows[0].max_penetration_mm, 4.0, 0.01);
  EXPECT_NEAR(r.spheres[core::gait::kHeelR].max_penetration_mm, 4.0, 0.01);
  EXPECT_NEAR(r.spheres[core::gait::kHeelR].t_max_penetration, 0.5, 0.002);
  EXPECT_NEAR(r.spheres[core::gait::kToeR].max_penetration_mm, 4.0, 0.01);
  // The foot moves with the belt: nothing slides.
  EXPECT_LT(r.windows[0].max_slide_mm, 1e-3);
  EXPECT_DOUBLE_EQ(r.windows[0].contact_fraction, 1.0);
}

TEST(Replay, AFootDraggedOverTheBeltSlidesByRelativeSpeedTimesContactTime) {
  const core::Anthropometry A;
  const double sole = A.foot_r.heel.y();
  Trial tr = standing([](double t) { return (kBelt + 0.05) * t; },
                      [&](double t) { return leg_length(A) - sole - 0.002 - 0.002 * std::sin(M_PI * t); },
                      [](double) { return 0.0; });
  ReplayResult r = replay(tr);
  // In contact over the whole window [0.1, 0.9] s: 0.05 m/s * 0.8 s = 40 mm.
  EXPECT_NEAR(r.windows[0].max_slide_mm, 40.0, 0.1);
  EXPECT_NEAR(r.max_slide_mm, 40.0, 0.1);
}

TEST(Replay, AFootRollingOnItsHeelSphereWithoutSlippingDoesNotSlide) {
  const core::Anthropometry A;
  const core::FootGeometry& f = A.foot_r;
  const double r_h = f.heel_radius, d = 0.003;
  const core::Vec2 c_F = f.heel + core::Vec2(0, r_h);  // heel sphere centre in the foot frame
  // Always dorsiflexed (toes up), so the heel sphere is the only one touching.
  auto a = [](double t) { return 0.05 + 0.25 * std::pow(std::sin(M_PI * t), 2); };
  // Sphere centre: height r - d; forward speed such that its lowest material point moves with the
  // belt: v_c + omega r = belt, i.e. x_c = belt t - r a(t). The hip follows from the foot's pose.
  auto hip = [&](double t) {
    const double th = a(t);
    const core::Vec2 centre(kBelt * t - r_h * th, r_h - d);
    const core::Vec2 R_c(std::cos(th) * c_F.x() - std::sin(th) * c_F.y(), std::sin(th) * c_F.x() + std::cos(th) * c_F.y());
    return core::Vec2(centre - R_c + core::Vec2(0, leg_length(A)));
  };
  Trial tr = standing([&](double t) { return hip(t).x(); }, [&](double t) { return hip(t).y(); }, a, 1.0, 200.0);
  ReplayWindow w{"r", 0.1, 0.9};
  ReplayOptions o;
  o.windows = {w};
  ReplayResult r = replay(tr, o);
  EXPECT_NEAR(r.spheres[core::gait::kHeelR].max_penetration_mm, 3.0, 0.01);
  // Only the heel touches when the foot is tilted; while it touches it rolls: the slip stays near 0,
  // whereas the sphere centre itself runs r * |delta a| (up to 10 mm) off the belt.
  EXPECT_EQ(r.windows[0].sliding_sphere.rfind("heel_r", 0), 0u);
  EXPECT_LT(r.windows[0].max_slide_mm, 0.1);
}

TEST(Replay, GaitPatternPenetrationMatchesTheLoadItWasPlacedFor) {
  GaitPatternSpec sp;  // load_fraction 1: the lowest sphere carries body weight at mid-stance
  Trial tr = make_gait_pattern(sp);
  ReplayResult r = replay(tr);
  // (W / c_N)^(1/n), the same contact law for every sphere by default.
  const double expect_mm = 1e3 * std::pow(sp.mass * 9.81 / sp.heel.cN, 1.0 / sp.heel.n);
  EXPECT_NEAR(r.windows[0].max_penetration_mm, expect_mm, 0.5);
}

TEST(Replay, BadInputNamesTheProblem) {
  const core::Anthropometry A;
  Trial tr = standing([](double t) { return kBelt * t; }, [&](double) { return leg_length(A); }, [](double) { return 0.0; });
  ReplayOptions o;
  o.windows = {{"r", 0.5, 1.5}};
  try {
    replay(tr, o);
    FAIL() << "a window outside the trial was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("outside the trial's time"), std::string::npos) << e.what();
  }
  tr.coordinates.erase("lumbar");
  try {
    replay(tr);
    FAIL() << "a missing coordinate was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'lumbar'"), std::string::npos) << e.what();
  }
}
