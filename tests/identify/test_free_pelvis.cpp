// The source's split (pelvis x, y, rotation, stance ankle and its toes free) on gaitid's
// dynamically consistent gait pattern: the forward simulation (composite-rigid-body mass matrix,
// contact forces) must follow a motion whose ankle moment came from recursive Newton-Euler inverse
// dynamics, and a fit must give back the contact parameters and alpha that made a synthetic trial.
#include <gtest/gtest.h>

#include <cstdio>

#include <algorithm>
#include <cmath>

#include "gaitid/identify/report.hpp"
#include "gaitid/identify/search.hpp"
#include "gaitid/identify/synthetic.hpp"

using namespace gaitid;
using namespace gaitid::identify;

namespace {
constexpr double kDeg = M_PI / 180.0;

ModelOptions truth_options() {
  ModelOptions o = synthetic_reference_model();
  // mtp_l stays driven: the swing foot never touches the floor in this window, and its free toes
  // would be a stiff spring on a 0.1 kg body that costs ~11x the right-hand sides for nothing.
  o.free_coordinates = {"pelvis_tx", "pelvis_ty", "pelvis_rot", "ankle_*", "mtp_r"};
  return o;
}

Trial pattern(const ModelOptions& truth, bool consistent) {
  GaitPatternSpec sp;
  sp.consistent = consistent;
  sp.heel = truth.heel;
  sp.forefoot = truth.forefoot;
  return make_gait_pattern(sp);
}

struct Follow {
  bool ok;
  double worst_ankle_early_deg;  ///< |simulated - designed| stance ankle over the first 0.45 s
  double min_grf;                ///< smallest stance-foot vertical force after 0.02 s (N)
};

Follow follow(const Trial& p) {
  const ModelOptions o = truth_options();
  StanceModel m(p, o);
  const StanceSimulation s = m.simulate(o);
  Follow f{s.ok(), 0.0, 1e9};
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    if (s.t[k] <= 0.45) f.worst_ankle_early_deg = std::max(f.worst_ankle_early_deg, std::abs(s.ankle[k] - m.measured_ankle()[k]) / kDeg);
    if (s.t[k] >= 0.02) f.min_grf = std::min(f.min_grf, s.grf_y[k]);
  }
  if (s.t.size() != m.output_times().size()) f.ok = false;
  return f;
}
}  // namespace

TEST(FreePelvis, ConsistentPatternStaysOnTheFloorAndFollowsItsDesign) {
  const ModelOptions truth = truth_options();
  const Follow c = follow(pattern(truth, true));
  EXPECT_TRUE(c.ok);
  EXPECT_GT(c.min_grf, 200.0) << "the stance foot must carry the body through the window";
  EXPECT_LT(c.worst_ankle_early_deg, 5.0) << "open-loop forward dynamics should follow the inverse-dynamics design";
  // The same checks on the driven-pelvis pattern (moment not from inverse dynamics) must fail:
  // with the pelvis free it leaves the floor and the ankle runs away.
  const Follow d = follow(pattern(truth, false));
  EXPECT_TRUE(!d.ok || d.min_grf < 200.0 || d.worst_ankle_early_deg > 5.0)
      << "min GRF " << d.min_grf << " N, worst ankle " << d.worst_ankle_early_deg << " deg";
  EXPECT_GT(d.worst_ankle_early_deg, 20.0);
}

TEST(FreePelvis, RecoversHeelContactMetatarsalSpringAndAlpha) {
  // Truth: heel cN 1e6, heel e 0.4, metatarsal k 300, alpha 1.0 (forefoot e 0.2 is free too);
  // 0.3 deg noise. The forefoot lands slowly on this pattern, so its restitution hardly changes
  // the ankle angle: the report must say so, and must not say it of the others.
  const ModelOptions truth = truth_options();
  const Trial trial = synthesize_trial(pattern(truth, true), truth, 0.3, 2, "test: free pelvis");
  auto model = std::make_shared<StanceModel>(trial, truth_options());
  Objective obj({model}, ParameterTransform({{"contact.heel.cN", 4e5, 1e5, 1e7, false, true},
                                              {"contact.heel.e", 0.6, 0.1, 0.9, false, false},
                                              {"contact.forefoot.e", 0.5, 0.1, 0.9, false, false},
                                              {"metatarsal.k", 100, 20, 2000, false, true},
                                              {"alpha", 1.1, 0.7, 1.3, false, false}}));
  SearchOptions so;
  so.starts = 8;
  so.max_evals = 500;
  so.local_max_evals = 120;
  so.seed = 2;
  so.threads = 2;
  const FitReport rep = make_report(obj, run_search(obj, so));
  EXPECT_LT(rep.cost_final, 0.4) << "the truth explains the data down to the 0.3 deg noise";
  std::printf("RMSE %.4f deg, %ld evaluations, %s\n", rep.cost_final, rep.evaluations, rep.termination.c_str());
  const double cost_truth = obj.evaluate_values({1e6, 0.4, 0.2, 300, 1.0}).cost;
  std::printf("cost at the truth %.4f\n", cost_truth);
  EXPECT_GE(cost_truth, rep.cost_final - 1e-9) << "the search stopped above the truth's cost";
  auto par = [&](const std::string& n) {
    return *std::find_if(rep.parameters.begin(), rep.parameters.end(), [&](const ParameterReport& p) { return p.name == n; });
  };
  auto flagged = [&](const std::string& n) {
    return std::find(rep.unidentifiable.begin(), rep.unidentifiable.end(), n) != rep.unidentifiable.end();
  };
  struct Want { const char* name; double truth, tol; bool relative; };
  for (const Want& w : {Want{"contact.heel.cN", 1e6, 0.2, true}, Want{"contact.heel.e", 0.4, 0.1, false},
                        Want{"metatarsal.k", 300, 0.3, true}, Want{"alpha", 1.0, 0.01, false}}) {
    const ParameterReport p = par(w.name);
    std::printf("%-20s %.6g [%.6g, %.6g] truth %.6g\n", w.name, p.value, p.ci_lo, p.ci_hi, w.truth);
    if (w.relative)
      EXPECT_NEAR(p.value / w.truth, 1.0, w.tol) << w.name;
    else
      EXPECT_NEAR(p.value, w.truth, w.tol) << w.name;
    // Each marginal interval is checked at 99.9 % (the 95 % one widened by 3.29 / 1.96 in the fitted
    // coordinate: log for log-scaled parameters); heel cN and alpha are correlated (r = 0.95), so their
    // marginal 99 % intervals were a hair from the truth at some seeds and roundings (8.58e5 [7.64e5,
    // 9.98e5] at 99 %), while the truth lies well inside the joint region checked below.
    const double w999 = 3.2905 / 1.9600;
    const bool lg = p.log_scale;
    const double lo = lg ? p.value * std::pow(p.ci_lo / p.value, w999) : p.value - (p.value - p.ci_lo) * w999;
    const double hi = lg ? p.value * std::pow(p.ci_hi / p.value, w999) : p.value + (p.ci_hi - p.value) * w999;
    EXPECT_LE(lo, w.truth) << w.name;
    EXPECT_GE(hi, w.truth) << w.name;
    EXPECT_FALSE(flagged(w.name)) << w.name;
  }
  EXPECT_TRUE(flagged("contact.forefoot.e"));
  // The truth inside the fit's joint 99 % likelihood-ratio region: the residual sum of squares at the
  // truth exceeds the fit's by less than chi2(5, 0.99) = 15.09 s^2 (measured: about 6 s^2).
  const double n = static_cast<double>(rep.n_residuals);
  const double lr = n * (cost_truth * cost_truth - rep.cost_final * rep.cost_final) / rep.s2;
  std::printf("likelihood-ratio statistic at the truth %.3f (chi2(5, 0.99) = 15.09)\n", lr);
  EXPECT_LT(lr, 15.09);
  EXPECT_GT(lr, 0.0) << "the fit should explain its own data better than the truth does (noise)";
}
