// The stance forward model (identify/forward_model.hpp): what the parameters do to the model built
// and to the simulated heel-strike state, checked by their exact, hand-known effect.
#include <gtest/gtest.h>

#include <cmath>

#include "gaitid/core/kinematics.hpp"
#include "gaitid/core/workspace.hpp"
#include "gaitid/identify/forward_model.hpp"
#include "gaitid/test/synthetic.hpp"

using namespace gaitid;
using namespace gaitid::identify;
using gaitid::test::base_options;

TEST(InitialState, OffsetsMoveTheSimulatedHeelStrikeState) {
  // The first output sample is the initial state: initial.ankle shifts it by exactly its value, and
  // initial.ankle_velocity shifts the first reported angular velocity by exactly its value.
  ModelOptions truth = base_options();
  Trial trial = synthesize_trial(gait_pattern_for(truth), truth, 0.0, 1, "test");
  StanceModel model(trial, base_options());
  const StanceSimulation a = model.simulate({}, {});
  const StanceSimulation b = model.simulate({"initial.ankle", "initial.ankle_velocity"}, {0.02, -0.3});
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_NEAR(b.ankle[0] - a.ankle[0], 0.02, 1e-12);
  EXPECT_NEAR(b.ankle_velocity[0] - a.ankle_velocity[0], -0.3, 1e-9);
  EXPECT_GT(std::abs(b.ankle[10] - a.ankle[10]), 1e-4) << "the stance after heel strike depends on the initial state";
}

TEST(StanceSpheres, TheOtherFootLeftOutWhereItMovesNothingFreeChangesNoStanceOutput) {
  // With the pelvis and the other leg driven, the other foot's spheres move no free coordinate and the
  // simulation leaves them out. Against a run that keeps the other toes' sphere (mtp_l free: its
  // force moves that joint, so it stays in, with the other toes' state and events), the stance
  // outputs must agree to the integrator's tolerance; the stance spheres are found on either side.
  ModelOptions o = base_options();
  o.integrator.rtol = 1e-10;
  o.integrator.atol = 1e-10;
  Trial trial = synthesize_trial(gait_pattern_for(o), o, 0.0, 1, "test");
  for (const std::string side : {"r", "l"}) {
    Trial t = trial;
    if (side == "l") {
      t.stance_side = "l";
      t.ankle_moment["l"] = t.ankle_moment.at("r");
    }
    const std::string other = side == "r" ? "l" : "r";
    ModelOptions pruned = o;
    pruned.free_coordinates = {"ankle_*", "mtp_" + side};
    ModelOptions kept = pruned;
    kept.free_coordinates.push_back("mtp_" + other);
    const StanceSimulation a = StanceModel(t, pruned).simulate(pruned), b = StanceModel(t, kept).simulate(kept);
    ASSERT_TRUE(a.ok() && b.ok()) << a.message << " / " << b.message;
    EXPECT_EQ(a.sphere_names, (std::vector<std::string>{"heel_" + side, "metatarsal_" + side, "toe_" + side}));
    EXPECT_EQ(b.sphere_names, a.sphere_names);
    ASSERT_EQ(a.ankle.size(), b.ankle.size());
    for (std::size_t k = 0; k < a.ankle.size(); ++k)
      EXPECT_NEAR(a.grf_y[k], a.sphere_fn[0][k] + a.sphere_fn[1][k] + a.sphere_fn[2][k], 1e-9 * (1.0 + std::abs(a.grf_y[k])));
    // The trial is a right stance: there the stance foot carries the body and the other toes leave the
    // floor (an event the pruned run does not have). As a left stance its swing foot is slammed into
    // the floor at 20 kN, where 1e-10 tolerances part by 1e-7 rad: the spheres' names alone are checked.
    if (side != "r") continue;
    double fmax = 0.0;
    for (std::size_t k = 0; k < a.ankle.size(); ++k) {
      EXPECT_NEAR(a.ankle[k], b.ankle[k], 1e-8) << "t " << a.t[k];
      EXPECT_NEAR(a.grf_y[k], b.grf_y[k], 1e-5) << "t " << a.t[k];
      fmax = std::max(fmax, a.grf_y[k]);
    }
    EXPECT_GT(fmax, 500.0) << "the stance foot carries the body";
    EXPECT_LT(a.stats.reinits, b.stats.reinits) << "the other toes' events are gone";
  }
}

TEST(FootGeometry, OffsetsMoveTheStanceFootsSpheresAndJoint) {
  // foot.heel.dx / foot.metatarsal.dx move the stance foot's spheres along the sole by exactly their
  // value (the metatarsal joint with its sphere); foot.toe.dlength lengthens the toes; the other foot
  // keeps the trial's geometry.
  ModelOptions o = base_options();
  Trial trial = synthesize_trial(gait_pattern_for(o), o, 0.0, 1, "test");
  StanceModel model(trial, o);
  const core::Model a = model.build_model(o);
  ModelOptions moved = o;
  apply_parameter(moved, "foot.heel.dx", -0.01);
  apply_parameter(moved, "foot.metatarsal.dx", 0.02);
  apply_parameter(moved, "foot.toe.dlength", 0.015);
  const core::Model b = model.build_model(moved);
  using namespace core::gait;
  const int heel = trial.stance_side == "r" ? kHeelR : kHeelL, other = trial.stance_side == "r" ? kHeelL : kHeelR;
  EXPECT_NEAR(b.contacts[heel].center.x() - a.contacts[heel].center.x(), -0.01, 1e-15);
  EXPECT_NEAR(b.contacts[heel + 1].center.x() - a.contacts[heel + 1].center.x(), 0.02, 1e-15);
  EXPECT_NEAR(b.contacts[heel + 2].center.x() - a.contacts[heel + 2].center.x(), 0.015, 1e-15) << "toe tip in the toes' frame";
  const int toes = b.contacts[heel + 2].body;
  EXPECT_NEAR(b.bodies[toes].p_PJ.x() - a.bodies[toes].p_PJ.x(), 0.02, 1e-15) << "the metatarsal joint moves with its sphere";
  for (int c = other; c < other + 3; ++c) EXPECT_EQ(b.contacts[c].center, a.contacts[c].center);
  // The midfoot sphere (extension midfoot_contact) stays halfway between the moved heel and metatarsal.
  apply_parameter(moved, "midfoot.cN", 1e6);
  const core::Model mid = model.build_model(moved);
  const core::Vec2 want = 0.5 * (mid.contacts[heel].center + mid.contacts[heel + 1].center);
  EXPECT_NEAR(mid.contacts.back().center.x(), want.x(), 1e-12);
  // The same offsets on a left-stance trial move the left foot and leave the right one.
  Trial left = trial;
  left.stance_side = "l";
  left.ankle_moment["l"] = left.ankle_moment.at("r");
  StanceModel lmodel(left, o);
  const core::Model la = lmodel.build_model(o), lb = lmodel.build_model(moved);
  EXPECT_NEAR(lb.contacts[kHeelL + 1].center.x() - la.contacts[kHeelL + 1].center.x(), 0.02, 1e-15);
  for (int c = kHeelR; c < kHeelR + 3; ++c) EXPECT_EQ(lb.contacts[c].center, la.contacts[c].center);
  ModelOptions bad = o;
  apply_parameter(bad, "foot.toe.dlength", -1.0);
  EXPECT_FALSE(model.simulate(bad).ok()) << "a toe length <= 0 is a rejected point";
}

namespace {
/// A hand-made trial: every coordinate constant at a standing pose (knees straight, feet flat), no
/// moments, the right stance window 0.1-0.6 s, the left foot's measured force constant.
Trial standing_trial(double left_fy, double left_fx, double pelvis_height = 1.2) {
  Trial t;
  t.name = "standing";
  t.synthetic = true;
  t.subject.mass = 70.0;
  t.subject.height = 1.75;
  for (int i = 0; i <= 100; ++i) t.time.push_back(0.01 * i);
  const std::size_t n = t.time.size();
  for (const char* c : core::gait::kCoordinateNames) t.coordinates[c].assign(n, 0.0);
  t.coordinates["pelvis_ty"].assign(n, pelvis_height);  // feet above the floor: no contact
  t.ankle_moment["r"].assign(n, 0.0);
  t.ankle_moment["l"].assign(n, 0.0);
  t.grf_y["r"].assign(n, 0.0);
  t.grf_x["r"].assign(n, 0.0);
  t.grf_y["l"].assign(n, left_fy);
  t.grf_x["l"].assign(n, left_fx);
  t.stance_side = "r";
  t.stance_start = 0.1;
  t.stance_end = 0.6;
  return t;
}
}  // namespace

TEST(OtherFoot, MeasuredRemovesItsSpheresAndItsForceMovesTheBodyAsNewtonSays) {
  // The left foot's measured force on a body whose only free coordinates are the pelvis translations
  // (every joint held, the feet in the air): the body's acceleration is (F - M g) / M vertically and
  // F_x / M fore-aft, so after T seconds from rest it has moved by a T^2 / 2 exactly.
  const double M = 70.0, g = 9.81, Fy = 0.5 * M * g, Fx = 35.0;
  // The pelvis starts 2.5 m up so that the feet (about 0.9 m below it) stay clear of the floor while the
  // body falls at g / 2 (1.25 m at most in free fall over the 0.5 s window).
  const double h = 2.5;
  const Trial trial = standing_trial(Fy, Fx, h);
  ModelOptions o;
  o.free_coordinates = {"pelvis_tx", "pelvis_ty"};
  o.other_foot = "measured";
  o.integrator.rtol = 1e-10;
  o.integrator.atol = 1e-10;
  const StanceModel m(trial, o);
  const core::Model built = m.build_model(o);
  ASSERT_EQ(built.contacts.size(), 3u) << "the left foot's three spheres are gone";
  for (const auto& c : built.contacts) EXPECT_EQ(c.name.back(), 'r') << c.name;
  const StanceSimulation s = m.simulate(o);
  ASSERT_TRUE(s.ok()) << s.message;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    const double T = s.t[k] - s.t.front();
    EXPECT_NEAR(s.pelvis_ty[k] - h, 0.5 * (Fy - M * g) / M * T * T, 1e-6) << "t " << s.t[k];
    EXPECT_NEAR(s.pelvis_tx[k], 0.5 * Fx / M * T * T, 1e-6) << "t " << s.t[k];
    EXPECT_EQ(s.grf_y[k], 0.0);
  }
  // With the spheres kept (the default) and no contact, the measured force is not applied: free fall.
  ModelOptions c = o;
  c.other_foot = "contact";
  const StanceSimulation f = StanceModel(trial, c).simulate(c);
  ASSERT_TRUE(f.ok());
  const double T = f.t.back() - f.t.front();
  EXPECT_NEAR(f.pelvis_ty.back() - h, -0.5 * g * T * T, 1e-6);
}

TEST(OtherFoot, MeasuredNeedsTheOtherFootsForces) {
  Trial trial = standing_trial(100.0, 0.0);
  trial.grf_x.erase("l");
  ModelOptions o;
  o.free_coordinates = {"pelvis_tx", "pelvis_ty"};
  o.other_foot = "measured";
  try {
    StanceModel m(trial, o);
    FAIL() << "expected an error naming the missing force";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("measured grf_y and grf_x (side l)"), std::string::npos) << e.what();
  }
}

TEST(InitialHeight, StanceContactPutsTheStanceFootsLowestSphereOnTheFloor) {
  // The standing trial's feet are 1.2 m up; stance_contact moves the free pelvis down so that the right
  // foot's lowest sphere just touches: its depth at the first sample is 0 (and no other sphere is deeper).
  const Trial trial = standing_trial(0.0, 0.0);
  ModelOptions o;
  o.free_coordinates = {"pelvis_tx", "pelvis_ty", "ankle_r"};
  o.other_foot = "measured";
  o.initial_height = "stance_contact";
  const StanceModel m(trial, o);
  const StanceSimulation s = m.simulate(o);
  ASSERT_FALSE(s.sphere_depth.empty());
  double deepest = -1e9;
  for (const auto& d : s.sphere_depth) deepest = std::max(deepest, d.front());
  EXPECT_NEAR(deepest, 0.0, 1e-12);
  EXPECT_LT(s.pelvis_ty.front(), 1.1) << "the body was moved down onto the foot";
}

TEST(SegmentLengths, OffsetsLengthenBothLegsByExactlyTheirValue) {
  const Trial trial = standing_trial(0.0, 0.0);
  ModelOptions o;
  o.free_coordinates = {"ankle_r"};
  const StanceModel m(trial, o);
  const core::Model a = m.build_model(o);
  ModelOptions p = o;
  p.thigh_dlength = 0.02;
  p.shank_dlength = -0.01;
  const core::Model b = m.build_model(p);
  for (const char* side : {"_r", "_l"}) {
    const int shank = a.body(std::string("shank") + side), foot = a.body(std::string("foot") + side);
    // The knee sits thigh_length below the hip, the ankle shank_length below the knee (gait_model.hpp).
    EXPECT_NEAR(b.bodies[static_cast<std::size_t>(shank)].p_PJ.y() - a.bodies[static_cast<std::size_t>(shank)].p_PJ.y(), -0.02, 1e-15);
    EXPECT_NEAR(b.bodies[static_cast<std::size_t>(foot)].p_PJ.y() - a.bodies[static_cast<std::size_t>(foot)].p_PJ.y(), 0.01, 1e-15);
    EXPECT_NEAR(-a.bodies[static_cast<std::size_t>(shank)].p_PJ.y(), 0.245 * 1.75, 1e-12) << "Winter's 0.245 H without a measured length";
  }
}

TEST(KinematicCorrection, ADrivenKneeBentInTheAirMovesThePelvisButNotTheCentreOfMass) {
  // A body in the air (pelvis translations free, every force but gravity absent) whose right knee is
  // driven at 0 plus the correction c0 + c1 sin(pi s) + c2 sin(2 pi s) over the window (s from 0 to 1):
  // the whole-body centre of mass falls freely (its horizontal position linear in time, its height's
  // second difference -g dt^2) while the pelvis moves to keep it so. The corrected knee angle is
  // rebuilt here from the formula, not from gaitid.
  const double h = 2.5, g = 9.81;
  const Trial trial = standing_trial(0.0, 0.0, h);
  ModelOptions o;
  o.free_coordinates = {"pelvis_tx", "pelvis_ty"};
  o.other_foot = "measured";
  o.integrator.rtol = 1e-10;
  o.integrator.atol = 1e-10;
  const double c0 = 0.1, c1 = 0.6, c2 = -0.3;
  using namespace core::gait;
  o.kinematic_correction[kKneeR] = {c0, c1, c2};
  const StanceModel m(trial, o);
  const core::Model model = m.build_model(o);
  const StanceSimulation s = m.simulate(o);
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_GT(s.t.size(), 10u);
  const double a = s.t.front(), w = s.t.back() - s.t.front(), dt = s.t[1] - s.t[0];
  core::Workspace ws(model);
  std::vector<core::Vec2> com;
  double pelvis_dd = 0.0;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(kNumCoords);
    q(kPelvisTx) = s.pelvis_tx[k];
    q(kPelvisTy) = s.pelvis_ty[k];
    const double u = (s.t[k] - a) / w;
    q(kKneeR) = c0 + c1 * std::sin(M_PI * u) + c2 * std::sin(2.0 * M_PI * u);
    core::forward_kinematics(model, ws, q);
    com.push_back(core::center_of_mass(model, ws));
  }
  for (std::size_t k = 1; k + 1 < com.size(); ++k) {
    EXPECT_NEAR(com[k + 1].x() - 2.0 * com[k].x() + com[k - 1].x(), 0.0, 1e-7) << "t " << s.t[k];
    EXPECT_NEAR(com[k + 1].y() - 2.0 * com[k].y() + com[k - 1].y(), -g * dt * dt, 1e-7) << "t " << s.t[k];
    pelvis_dd = std::max(pelvis_dd, std::abs(s.pelvis_tx[k + 1] - 2.0 * s.pelvis_tx[k] + s.pelvis_tx[k - 1]));
  }
  EXPECT_GT(pelvis_dd, 1e-5) << "the pelvis moves to keep the centre of mass on its path";
  // The registry names the corrections.
  ModelOptions p;
  apply_parameter(p, "kinematics.knee_r.c1", 0.25);
  apply_parameter(p, "kinematics.pelvis_rot.c0", -0.05);
  EXPECT_EQ(p.kinematic_correction[kKneeR][1], 0.25);
  EXPECT_EQ(p.kinematic_correction[kPelvisRot][0], -0.05);
}

TEST(ContactState, FreeOffTheFloorSlideByTheFrictionLaw) {
  // Each sphere's state at each output time: free exactly where its normal force is 0; on the floor,
  // regularized friction slides where |slip velocity| >= v_t (its force has reached the Coulomb
  // level there, mu_sl F_N plus the Stribeck peak's tail) and creeps ("stick") below. Stick-slip's
  // state is the integrator's own (its contact events); both leave the foot sticking for part of stance.
  ModelOptions truth = base_options();
  Trial trial = synthesize_trial(gait_pattern_for(truth), truth, 0.0, 1, "test");
  for (bool regularized : {false, true}) {
    ModelOptions o = base_options();
    if (regularized) {
      o.heel.friction = o.forefoot.friction = core::FrictionLaw::Regularized;
      o.heel.v_t = o.forefoot.v_t = 0.01;
    }
    const StanceSimulation s = StanceModel(trial, o).simulate(o);
    ASSERT_TRUE(s.ok()) << s.message;
    ASSERT_EQ(s.sphere_contact.size(), s.sphere_names.size());
    int on = 0, slides = 0;
    for (std::size_t j = 0; j < s.sphere_names.size(); ++j) {
      ASSERT_EQ(s.sphere_contact[j].size(), s.t.size());
      for (std::size_t k = 0; k < s.t.size(); ++k) {
        const SphereContact c = s.sphere_contact[j][k];
        EXPECT_EQ(c == SphereContact::Free, !(s.sphere_fn[j][k] > 0.0)) << s.sphere_names[j] << " at " << s.t[k];
        if (c == SphereContact::Free) continue;
        ++on;
        slides += c == SphereContact::Slide;
        if (regularized) {
          EXPECT_EQ(c == SphereContact::Slide, std::abs(s.sphere_slip[j][k]) >= 0.01) << s.sphere_names[j] << " at " << s.t[k];
        }
      }
    }
    EXPECT_GT(on, static_cast<int>(s.t.size())) << "the foot is on the floor over stance";
    EXPECT_LT(slides, on) << "and does not slide all the time";
  }
}

TEST(ActivationLag, AppliedMomentIsTheDelayedMomentThroughAFirstOrderLag) {
  // activation_tau with moment_delay: the applied moment obeys tau dM_a/dt = alpha M(t - d) - M_a from
  // M_a(t0) = alpha M(t0 - d); reference: RK4 at 1e-5 s on the trial's moment samples splined.
  ModelOptions o = base_options();
  Trial trial = synthesize_trial(gait_pattern_for(o), o, 0.0, 1, "test");
  StanceModel model(trial, o);
  const double tau = 0.03, d = 0.012, alpha = 0.9;
  const StanceSimulation s = model.simulate({"activation_tau", "moment_delay", "alpha"}, {tau, d, alpha});
  ASSERT_TRUE(s.ok()) << s.message;
  const core::CubicSpline m(trial.time, trial.ankle_moment.at(trial.stance_side));
  auto u = [&](double t) { return alpha * m.value(t - d); };
  const double h = 1e-5;
  double t = s.t.front(), y = u(t), worst = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    const int steps = static_cast<int>(std::lround((s.t[k] - t) / h));
    for (int i = 0; i < steps; ++i) {
      auto f = [&](double tt, double yy) { return (u(tt) - yy) / tau; };
      const double k1 = f(t, y), k2 = f(t + h / 2, y + h / 2 * k1), k3 = f(t + h / 2, y + h / 2 * k2), k4 = f(t + h, y + h * k3);
      y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      t += h;
    }
    worst = std::max(worst, std::abs(s.applied_moment[k] - y));
    scale = std::max(scale, std::abs(y));
  }
  EXPECT_LT(worst, 1e-7 * scale) << "N m";
  const StanceSimulation plain = model.simulate({"moment_delay", "alpha"}, {d, alpha});
  ASSERT_TRUE(plain.ok());
  EXPECT_NEAR(plain.applied_moment[0], s.applied_moment[0], 1e-9) << "the lag starts at the input";
  EXPECT_GT(std::abs(plain.applied_moment[30] - s.applied_moment[30]), 1.0) << "and lags it";
}

TEST(HeelPad, ExponentKeepsTheHeelsForceAtTheReferenceDepth) {
  using namespace core::gait;
  // contact.heel.pad_n = n: the heel spheres' law c_N' delta^n with c_N' d_ref^n = c_N d_ref^n_heel
  // (d_ref = model.contact.heel.pad_depth); the forefoot is untouched.
  ModelOptions o = base_options();
  Trial trial = synthesize_trial(gait_pattern_for(o), o, 0.0, 1, "test");
  StanceModel model(trial, o);
  const core::Model a = model.build_model(o);
  ModelOptions p = o;
  apply_parameter(p, "contact.heel.pad_n", 2.2);
  const core::Model b = model.build_model(p);
  const double dref = o.heel_pad_depth, n0 = o.heel.n;
  EXPECT_EQ(dref, 0.003);
  for (int c : {kHeelR, kHeelL}) {
    EXPECT_EQ(b.contacts[c].params.n, 2.2);
    EXPECT_NEAR(b.contacts[c].params.cN * std::pow(dref, 2.2), a.contacts[c].params.cN * std::pow(dref, n0), 1e-9 * o.heel.cN * std::pow(dref, n0));
    // At twice the reference depth the force is 2^(n - n_heel) times the old law's.
    EXPECT_NEAR(b.contacts[c].params.cN * std::pow(2 * dref, 2.2) / (a.contacts[c].params.cN * std::pow(2 * dref, n0)), std::pow(2.0, 2.2 - n0), 1e-12);
  }
  EXPECT_EQ(b.contacts[kHeelR + 1].params.cN, a.contacts[kHeelR + 1].params.cN);
  EXPECT_EQ(b.contacts[kHeelR + 1].params.n, a.contacts[kHeelR + 1].params.n);
  ModelOptions same = o;
  apply_parameter(same, "contact.heel.pad_n", n0);  // the off value: the law as it was
  EXPECT_EQ(model.build_model(same).contacts[kHeelR].params.cN, a.contacts[kHeelR].params.cN);
}

TEST(HeelDrop, LowersTheStanceHeelSphereOnly) {
  using namespace core::gait;
  // foot.heel_drop = h: the stance heel sphere's centre h lower in the foot frame; the metatarsal and
  // toe spheres and the other foot keep theirs.
  ModelOptions o = base_options();
  Trial trial = synthesize_trial(gait_pattern_for(o), o, 0.0, 1, "test");
  StanceModel model(trial, o);
  const core::Model a = model.build_model(o);
  ModelOptions p = o;
  apply_parameter(p, "foot.heel_drop", 0.004);
  const core::Model b = model.build_model(p);
  const int heel = trial.stance_side == "r" ? kHeelR : kHeelL, other = trial.stance_side == "r" ? kHeelL : kHeelR;
  EXPECT_NEAR(b.contacts[heel].center.y() - a.contacts[heel].center.y(), -0.004, 1e-15);
  EXPECT_EQ(b.contacts[heel].center.x(), a.contacts[heel].center.x());
  EXPECT_EQ(b.contacts[heel].radius, a.contacts[heel].radius);
  for (int c : {heel + 1, heel + 2, other, other + 1, other + 2}) EXPECT_EQ(b.contacts[c].center, a.contacts[c].center) << c;
}
