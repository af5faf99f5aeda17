// The stance forward model (identify/forward_model.hpp): what the parameters do to the model built
// and to the simulated heel-strike state, checked by their exact, hand-known effect.
#include <gtest/gtest.h>

#include <cmath>

#include "gaitid/identify/forward_model.hpp"
#include "gaitid/test/synthetic.hpp"

using namespace gaitid;
using namespace gaitid::identify;
using gaitid::test::base_options;
using gaitid::test::pattern_for;

TEST(InitialState, OffsetsMoveTheSimulatedHeelStrikeState) {
  // The first output sample is the initial state: initial.ankle shifts it by exactly its value, and
  // initial.ankle_velocity shifts the first reported angular velocity by exactly its value.
  ModelOptions truth = base_options();
  Trial trial = synthesize_trial(pattern_for(truth), truth, 0.0, 1, "test");
  StanceModel model(trial, base_options());
  const StanceSimulation a = model.simulate({}, {});
  const StanceSimulation b = model.simulate({"initial.ankle", "initial.ankle_velocity"}, {0.02, -0.3});
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_NEAR(b.ankle[0] - a.ankle[0], 0.02, 1e-12);
  EXPECT_NEAR(b.ankle_velocity[0] - a.ankle_velocity[0], -0.3, 1e-9);
  EXPECT_GT(std::abs(b.ankle[10] - a.ankle[10]), 1e-4) << "the stance after heel strike depends on the initial state";
}

TEST(FootGeometry, OffsetsMoveTheStanceFootsSpheresAndJoint) {
  // foot.heel.dx / foot.metatarsal.dx move the stance foot's spheres along the sole by exactly their
  // value (the metatarsal joint with its sphere); foot.toe.dlength lengthens the toes; the other foot
  // keeps the trial's geometry.
  ModelOptions o = base_options();
  Trial trial = synthesize_trial(pattern_for(o), o, 0.0, 1, "test");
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

TEST(ContactState, FreeOffTheFloorSlideByTheFrictionLaw) {
  // Each sphere's state at each output time: free exactly where its normal force is 0; on the floor,
  // regularized friction slides where |slip velocity| >= v_t (its force has reached the Coulomb
  // level there, mu_sl F_N plus the Stribeck peak's tail) and creeps ("stick") below. Stick-slip's
  // state is the integrator's own (its contact events); both leave the foot sticking for part of stance.
  ModelOptions truth = base_options();
  Trial trial = synthesize_trial(pattern_for(truth), truth, 0.0, 1, "test");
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
        if (regularized) EXPECT_EQ(c == SphereContact::Slide, std::abs(s.sphere_slip[j][k]) >= 0.01) << s.sphere_names[j] << " at " << s.t[k];
      }
    }
    EXPECT_GT(on, static_cast<int>(s.t.size())) << "the foot is on the floor over stance";
    EXPECT_LT(slides, on) << "and does not slide all the time";
  }
}
