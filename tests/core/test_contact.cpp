// Contact against analytic references: restitution of a dropped ball, sticking below and Coulomb
// sliding above the friction angle on a slope, and a sticking sphere carried by a moving belt.
#include <gtest/gtest.h>

#include <cmath>

#include "gaitid/core/kinematics.hpp"
#include "gaitid/core/simulate.hpp"
#include "test_helpers.hpp"

using namespace gaitid::core;
using gaitid::test::linspace;
using gaitid::test::sphere_on_floor;

namespace {
// Drop a ball from height h (sphere bottom above the floor) and return the measured
// coefficient of restitution sqrt(h_rebound / h). The contact is stiff (about 0.4 ms long) so that
// the impulse of gravity during contact stays below 1 % of the rebound momentum even at e = 0.2.
double measured_restitution(ContactLaw law, double e, double h = 0.5) {
  ContactParams p;
  p.law = law;
  p.cN = 1e9;
  p.n = 1.5;
  p.e = e;
  p.mu_st = p.mu_sl = 0.0;
  const double r = 0.05;
  Model m = sphere_on_floor(1.0, r, p);
  SimulationInputs in = gaitid::test::free_inputs(m);
  in.q0(1) = r + h;
  IntegratorOptions opt;
  opt.rtol = 1e-9;
  opt.atol = 1e-11;
  const double t_fall = std::sqrt(2 * h / 9.81);
  SimulationResult res = simulate(m, in, linspace(0.0, 2.5 * t_fall, 20001), opt);
  EXPECT_TRUE(res.ok()) << res.message;
  // Rebound apex: the highest point after the first release event.
  double t_release = -1;
  for (const auto& ev : res.events)
    if (ev.kind == ContactEventKind::Release) { t_release = ev.t; break; }
  EXPECT_GT(t_release, 0.0) << "the ball never left the floor";
  double apex = 0.0;
  for (std::size_t i = 0; i < res.t.size(); ++i)
    if (res.t[i] > t_release) apex = std::max(apex, res.q(static_cast<Eigen::Index>(i), 1) - r);
  return std::sqrt(apex / h);
}
}  // namespace

TEST(BallDrop, RestitutionLawReboundsWithConfiguredRestitution) {
  for (double e : {0.2, 0.4, 0.6, 0.8, 0.95})
    EXPECT_NEAR(measured_restitution(ContactLaw::Restitution, e) / e, 1.0, 0.02) << "e=" << e;
}

TEST(BallDrop, ClosedFormLawsAccurateWhereTheyAreValid) {
  // Hunt-Crossley and Lankarani-Nikravesh are derived for e close to 1; the source's form and
  // Flores' hold further down. Measured on this drop (rtol 1e-9): see the issue note for the table.
  EXPECT_NEAR(measured_restitution(ContactLaw::LankaraniNikravesh, 0.9) / 0.9, 1.0, 0.02);
  EXPECT_NEAR(measured_restitution(ContactLaw::HuntCrossley, 0.95) / 0.95, 1.0, 0.02);
  EXPECT_NEAR(measured_restitution(ContactLaw::Source, 0.8) / 0.8, 1.0, 0.02);
  EXPECT_NEAR(measured_restitution(ContactLaw::Flores, 0.9) / 0.9, 1.0, 0.02);
  // Away from e = 1 Hunt-Crossley under-dissipates: a test that this check can fail.
  EXPECT_GT(measured_restitution(ContactLaw::HuntCrossley, 0.4) / 0.4, 1.2);
}

TEST(BallDrop, SourceLawDissipatesMoreForLowerRestitution) {
  const double hi = measured_restitution(ContactLaw::Source, 0.8);
  const double lo = measured_restitution(ContactLaw::Source, 0.4);
  EXPECT_LT(lo, hi);
  EXPECT_LT(hi, 1.0);
  EXPECT_GT(lo, 0.0);
}

TEST(BallDrop, NormalForceNeverPulls) {
  ContactParams p;
  p.law = ContactLaw::Source;
  p.e = 0.2;  // strong damping: the raw law would go negative on rebound
  p.cN = 2e6;
  Model m = sphere_on_floor(1.0, 0.05, p);
  SimulationInputs in = gaitid::test::free_inputs(m);
  in.q0(1) = 0.05 + 0.2;
  SimulationResult res = simulate(m, in, linspace(0, 0.6, 6001));
  ASSERT_TRUE(res.ok()) << res.message;
  EXPECT_GE(res.contact_fn.minCoeff(), 0.0);
  EXPECT_GT(res.contact_fn.maxCoeff(), 10.0);
}

namespace {
struct SlopeResult {
  double x_start, x_end, v_end, accel;
  bool ok;
};
// A 10 kg block on a sphere, at rest on a slope of angle `slope` (gravity tilted), x along the slope.
SlopeResult slope_run(double slope, double mu_st, double mu_sl, double belt = 0.0, double T = 1.0) {
  ContactParams p;
  p.law = ContactLaw::HuntCrossley;
  p.cN = 1e7;
  p.n = 1.5;
  p.e = 0.5;
  p.cT = 1e7;
  p.nT = 1.0;
  p.eT = 0.0;
  p.vT_ref_min = 0.01;
  p.mu_st = mu_st;
  p.mu_sl = mu_sl;
  const double mass = 10.0, r = 0.03, g = 9.81;
  Model m = sphere_on_floor(mass, r, p);
  m.gravity = Vec2(g * std::sin(slope), -g * std::cos(slope));
  SimulationInputs in = gaitid::test::free_inputs(m);
  const double d0 = std::pow(mass * g * std::cos(slope) / p.cN, 1.0 / p.n);  // static penetration
  in.q0(1) = r - d0;
  if (belt != 0.0) in.belt_speed = std::make_shared<ConstantFunction>(belt);
  IntegratorOptions opt;
  opt.rtol = 1e-8;
  opt.atol = 1e-10;
  opt.atol_tangential = 1e-12;
  auto t = linspace(0.0, T, 1001);
  SimulationResult res = simulate(m, in, t, opt);
  SlopeResult out{};
  out.ok = res.ok();
  EXPECT_TRUE(res.ok()) << res.message;
  if (!res.ok()) return out;
  const Eigen::Index last = static_cast<Eigen::Index>(res.t.size()) - 1, mid = last / 2;
  out.x_start = res.q(0, 0);
  out.x_end = res.q(last, 0);
  out.v_end = res.qd(last, 0);
  out.accel = (res.qd(last, 0) - res.qd(mid, 0)) / (res.t.back() - res.t[static_cast<std::size_t>(mid)]);
  return out;
}
}  // namespace

TEST(Friction, SticksBelowTheFrictionAngle) {
  // tan(0.35) = 0.365 < mu_st = 0.5: the block must not slide (only an elastic deflection).
  SlopeResult r = slope_run(0.35, 0.5, 0.4);
  ASSERT_TRUE(r.ok);
  EXPECT_LT(std::abs(r.x_end - r.x_start), 1e-4);
  EXPECT_LT(std::abs(r.v_end), 1e-4);
}

TEST(Friction, SlidesWithCoulombAccelerationAboveIt) {
  const double slope = 0.6, mu_sl = 0.4, g = 9.81;  // tan(0.6) = 0.684 > mu_st = 0.5
  SlopeResult r = slope_run(slope, 0.5, mu_sl);
  ASSERT_TRUE(r.ok);
  const double a_ref = g * (std::sin(slope) - mu_sl * std::cos(slope));
  EXPECT_NEAR(r.accel / a_ref, 1.0, 0.01);
  EXPECT_GT(r.x_end - r.x_start, 0.5 * a_ref * 0.8);
}

TEST(Friction, StickingSphereMovesWithTheBelt) {
  // A resting sphere dropped onto a belt moving at -1.1 m/s: it slides, catches up, then sticks.
  SlopeResult r = slope_run(0.0, 0.9, 0.8, -1.1, 1.0);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.v_end, -1.1, 1e-3);
}

namespace {
class SineFunction final : public TimeFunction {
 public:
  SineFunction(double amplitude, double hz) : a_(amplitude), w_(2.0 * M_PI * hz) {}
  TimeSample eval(double t) const override { return {a_ * std::sin(w_ * t), a_ * w_ * std::cos(w_ * t), -a_ * w_ * w_ * std::sin(w_ * t)}; }

 private:
  double a_, w_;
};
}  // namespace

TEST(Friction, SlidingFrictionOpposesTheSlipAfterEveryReversal) {
  // A sphere whose horizontal motion is driven, x = 5 cm sin(2 pi 2 t), resting on a flat floor under
  // its weight (y free): at each reversal the slip passes through zero, the contact re-sticks, and the
  // driven motion breaks it away the other way at once, through the damping term of the sticking law
  // while the deflection still points the old way (as a foot moved by driven hips and knees does).
  // Kinetic friction must oppose the slip on every sliding sample (friction is passive): a slide
  // direction taken from the deflection's sign made friction push the sphere along (found on Moore
  // 2015 strides: 114 of 955 stick-to-slide events of their truth simulations).
  ContactParams p;
  p.law = ContactLaw::HuntCrossley;
  p.cN = 1e7;
  p.n = 1.5;
  p.e = 0.5;
  p.cT = 1e4;  // a compliant tangential spring: millimetres of deflection at the friction limit
  p.nT = 1.0;
  p.eT = 0.0;
  p.vT_ref_min = 0.01;
  p.mu_st = 0.5;
  p.mu_sl = 0.4;
  const double mass = 10.0, r = 0.03, g = 9.81;
  Model m = sphere_on_floor(mass, r, p);
  SimulationInputs in = gaitid::test::free_inputs(m);
  in.driven[0] = std::make_shared<SineFunction>(0.05, 2.0);
  in.q0(1) = r - std::pow(mass * g / p.cN, 1.0 / p.n);
  IntegratorOptions opt;
  opt.rtol = 1e-8;
  opt.atol = 1e-10;
  opt.atol_tangential = 1e-12;
  const SimulationResult res = simulate(m, in, linspace(0.0, 1.5, 3001), opt);
  ASSERT_TRUE(res.ok()) << res.message;
  int breakaways = 0, sliding = 0, pushing = 0;
  for (const auto& ev : res.events) breakaways += ev.kind == ContactEventKind::StickToSlide;
  EXPECT_GE(breakaways, 4) << "the sphere should break away at least twice each way";
  for (Eigen::Index i = 0; i < res.contact_ft.rows(); ++i) {
    const double v = res.contact_slip(i, 0), ft = res.contact_ft(i, 0), fn = res.contact_fn(i, 0);
    if (std::abs(v) < 0.02 || fn <= 0.0) continue;  // clearly sliding only
    ++sliding;
    if (ft * v > 0.0 && std::abs(ft) > 0.1 * p.mu_sl * fn) ++pushing;
  }
  EXPECT_GT(sliding, 1000);
  EXPECT_EQ(pushing, 0) << "samples where friction pushed the sliding sphere along, of " << sliding;
}

TEST(Contact, StickForceDerivativeMatchesCentralDifferences) {
  // dF_T/dz (the exact z column of the integrator's Jacobian) against central differences of
  // evaluate_contact's F_T, for both signs of z and of the slip, and zero while sliding.
  using namespace gaitid::core;
  Model m = gaitid::test::sphere_on_floor(2.0, 0.02, ContactParams{});
  Workspace ws(m);
  const double D = contact_damping_factor(m.contacts[0].params.law, m.contacts[0].params.e, m.contacts[0].params.n);
  for (double vx : {-0.03, 0.02})
    for (double z : {-3e-5, 2e-5}) {
      Eigen::VectorXd q(2), qd(2);
      q << 0.0, 0.019;
      qd << vx, -0.01;
      forward_kinematics(m, ws, q, qd);
      ContactState st;
      st.active = true;
      st.v_impact = 0.3;
      st.vT_ref = 0.05;
      ContactEval e, ep, em;
      evaluate_contact(m.contacts[0], D, ws, 0.0, 0.0, st, z, e);
      const double h = 1e-9;
      evaluate_contact(m.contacts[0], D, ws, 0.0, 0.0, st, z + h, ep);
      evaluate_contact(m.contacts[0], D, ws, 0.0, 0.0, st, z - h, em);
      const double fd = (ep.FT - em.FT) / (2 * h), an = stick_force_dz(m.contacts[0], st, z, e.zdot);
      EXPECT_NEAR(an, fd, 1e-6 * std::abs(fd));
      EXPECT_NE(an, fd);
      st.sliding = true;
      EXPECT_EQ(stick_force_dz(m.contacts[0], st, z, e.zdot), 0.0);
    }
}
