// The metatarsal check (diagnose.hpp, MetatarsalCheck) against a hidden effect with known truth: the
// truth's stance toes move as a prescribed angle (gaitid's normative metatarsal pattern, 0 to 30 deg of
// dorsiflexion from heel rise to toe off), not as the fit model's spring lets them, and the synthetic
// trial carries that angle as a lab's markers would. No catalogue entry is that effect; the check must
// see it in the angle the fit does not use, and the verdict must say so. On null trials it must not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "gaitid/identify/diagnose.hpp"
#include "gaitid/identify/search.hpp"
#include "gaitid/identify/synthetic.hpp"

using namespace gaitid;
using namespace gaitid::identify;

namespace {
DiagnosisChain run_chain(bool toes_driven, unsigned seed, std::vector<std::string> only, int rounds) {
  ModelOptions truth = hidden_effect_truth();
  if (toes_driven) {
    auto& f = truth.free_coordinates;
    f.erase(std::remove(f.begin(), f.end(), std::string("mtp_r")), f.end());
  }
  const Trial trial = synthesize_trial(gait_pattern_for(truth), truth, 0.3, seed, toes_driven ? "hidden: toes driven" : "null");
  auto model = std::make_shared<StanceModel>(trial, hidden_effect_fit_model());
  const SearchOptions so = hidden_effect_search(seed);
  DiagnoseOptions dopt;
  dopt.refit = so;
  dopt.refit.local_max_evals = 8;
  dopt.candidates = std::move(only);
  dopt.max_rounds = rounds;
  return diagnose_chain({model}, {}, hidden_effect_baseline(), so, ObjectiveOptions{}, dopt);
}

void print(const Diagnosis& d) {
  const MetatarsalCheck& m = d.metatarsal;
  std::printf("verdict %s: %s\n", d.verdict.cause.c_str(), d.verdict.statement.c_str());
  std::printf("  measured peak %.2f deg; baseline %.3f deg RMS (peak %.2f); driven: ankle %.4f -> %.4f deg, 2dlnL %.2f, dBIC %.2f\n",
              m.measured_peak_deg, m.baseline_rmse_deg, m.baseline_peak_deg, m.baseline_ankle_rmse_deg, m.driven_ankle_rmse_deg, m.driven_lrt,
              m.driven_delta_bic);
  for (const auto& k : m.candidates) {
    const auto c = std::find_if(d.candidates.begin(), d.candidates.end(), [&](const CandidateResult& x) { return x.name == k.name; });
    std::printf("    %-20s joint %.3f deg RMS (peak %.2f)  ankle %.4f  dBIC %.2f\n", k.name.c_str(), k.rmse_deg, k.peak_deg, c->rmse_deg, c->delta_bic);
  }
}
}  // namespace

// The truth's toes driven (seed 42): the catalogue named metatarsal_damping c 18.1 [8.6, 35.6] (ankle
// 1.710 -> 1.515 deg, dBIC -11.8; the joint 5.86 deg RMS from its measured angle, the baseline's 6.47),
// a stand-in; the joint driven by the measured angle reached 0.267 deg against 0.3 deg noise (dBIC -245).
// Seed 41: metatarsal_damping c 17.8 (dBIC -14.9), driven 0.325 deg (dBIC -223). With the whole
// catalogue the other seven entries reached dBIC -8.6 (afo_bilinear), -4.3 (afo_neutral_angle) and above
// -1 on seed 42; the test refits the three nearest (the verdict the same, a third of the time). The null
// trials' side is in test_diagnose.cpp (NullTrial: ten seeds, driven dBIC above -10, the verdict untouched).
TEST(MetatarsalCheck, ToesMovingOtherwiseThanTheSpringAreSeenInTheirMeasuredAngle) {
  const DiagnosisChain ch = run_chain(true, 42, {"metatarsal_damping", "afo_bilinear", "afo_neutral_angle"}, 2);
  ASSERT_FALSE(ch.rounds.empty());
  const Diagnosis& d = ch.rounds.front();
  print(d);
  const MetatarsalCheck& m = d.metatarsal;
  ASSERT_TRUE(m.computed) << m.note;
  ASSERT_TRUE(m.driven_ok) << m.driven_note;
  EXPECT_GT(m.measured_peak_deg, 20.0) << "the prescribed pattern dorsiflexes the toes to 25.8 deg at push-off";
  EXPECT_GT(m.baseline_rmse_deg, 3.0) << "the spring's joint does not follow the measured one";
  EXPECT_LT(m.driven_ankle_rmse_deg, 0.36) << "driven as the truth's, the ankle comes down to the 0.3 deg noise";
  EXPECT_GT(m.baseline_ankle_rmse_deg, 1.0);
  EXPECT_LT(m.driven_delta_bic, -100.0);
  // Never a clean reading: a named (or flagged) entry is called a stand-in, a none says the toes move otherwise.
  if (d.verdict.cause == "none") EXPECT_TRUE(m.unexplained) << d.verdict.statement;
  else EXPECT_TRUE(m.contradicts_verdict) << d.verdict.statement;
  EXPECT_NE(d.verdict.statement.find("measured angle"), std::string::npos) << d.verdict.statement;
  // The chain goes on with the joint driven, not with the stand-in: the second round's model is the
  // truth's (toes as measured), so its baseline sits at the noise and nothing more earns its place.
  std::printf("%s", chain_text(ch).c_str());
  ASSERT_EQ(ch.included, std::vector<std::string>{kMetatarsalDriven}) << ch.stop;
  ASSERT_EQ(ch.rounds.size(), 2u) << ch.stop;
  const Diagnosis& d2 = ch.rounds[1];
  EXPECT_FALSE(d2.metatarsal.computed) << "the joint is driven in the second round: " << d2.metatarsal.note;
  EXPECT_LT(d2.residual.rmse_deg, 0.36) << "the round's baseline is the driven refit, at the 0.3 deg noise";
  EXPECT_NEAR(d2.residual.rmse_deg, ch.gains.front().rmse_after_deg, 0.02) << "its polish starts at the check's driven refit";
  EXPECT_EQ(d2.verdict.cause, "none") << d2.verdict.statement;
  EXPECT_TRUE(std::find(ch.extended_free.begin(), ch.extended_free.end(), "mtp_r") == ch.extended_free.end());
  EXPECT_FALSE(ch.extended_free.empty());
  for (const auto& p : ch.extended)
    EXPECT_NE(p.name, "metatarsal.c") << "the stand-in (metatarsal_damping) is not included";
}

// A toe angle that no instrument measured (Trial::derived: a lab's {from: floor} toe extension, or a
// constant) is no evidence: the check does not run, and says why. The same toes-driven trial as above,
// its angle marked as computed: where the check ran, the statement called the damper a stand-in.
TEST(MetatarsalCheck, AnAngleNoInstrumentMeasuredIsNotUsed) {
  ModelOptions truth = hidden_effect_truth();
  auto& f = truth.free_coordinates;
  f.erase(std::remove(f.begin(), f.end(), std::string("mtp_r")), f.end());
  Trial trial = synthesize_trial(gait_pattern_for(truth), truth, 0.3, 42, "hidden: toes driven");
  trial.derived["mtp_r"] = "computed from the model (test)";
  auto model = std::make_shared<StanceModel>(trial, hidden_effect_fit_model());
  const SearchOptions so = hidden_effect_search(42);
  DiagnoseOptions dopt;
  dopt.refit = so;
  dopt.refit.local_max_evals = 8;
  dopt.candidates = {"metatarsal_damping"};
  const Diagnosis d = diagnose({model}, {}, hidden_effect_baseline(), so, ObjectiveOptions{}, dopt);
  EXPECT_FALSE(d.metatarsal.computed);
  EXPECT_NE(d.metatarsal.note.find("computed from the model (test)"), std::string::npos) << d.metatarsal.note;
  EXPECT_FALSE(d.metatarsal.contradicts_verdict || d.metatarsal.unexplained);
  EXPECT_EQ(d.verdict.statement.find("measured angle"), std::string::npos) << d.verdict.statement;
  EXPECT_EQ(d.verdict.cause, "metatarsal_damping") << "the catalogue alone, as before the check";
}
