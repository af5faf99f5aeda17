// Diagnosis against hidden effects with known truth: synthetic orthosis trials made with one
// catalogue extension switched on (magnitude drawn from a seeded range, 0.3 deg noise) are handed
// to diagnose() as plain data; the verdict must name that extension and its 95 % interval must
// cover the truth. Null trials (no effect) must give the verdict "none".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "gaitid/identify/diagnose.hpp"
#include "gaitid/identify/search.hpp"
#include "gaitid/identify/synthetic.hpp"
#include "gaitid/test/synthetic.hpp"

using namespace gaitid;
using namespace gaitid::identify;

namespace {
struct HiddenCase {
  std::string extension;
  double lo, hi;   ///< magnitude range (user units); the sign is drawn too when `signed_`
  bool signed_;
};

struct Outcome {
  Diagnosis d;
  double truth;
};

Outcome run_case(const std::string& ext, double truth_value, unsigned seed, std::vector<std::string> only = {},
                 std::shared_ptr<const StanceModel>* model_out = nullptr) {
  ModelOptions truth = hidden_effect_truth();
  if (!ext.empty()) enable_extension(truth, find_extension(ext), truth_value);
  Trial trial = synthesize_trial(gait_pattern_for(truth), truth, 0.3, seed, "hidden " + ext);
  auto model = std::make_shared<StanceModel>(trial, hidden_effect_fit_model());
  const SearchOptions so = hidden_effect_search(seed);
  if (model_out) *model_out = model;
  DiagnoseOptions dopt;
  dopt.candidates = std::move(only);
  dopt.refit = so;
  dopt.refit.local_max_evals = 8;
  const std::vector<ParameterSpec> specs = hidden_effect_baseline();
  Outcome out{diagnose({model}, {}, specs, so, ObjectiveOptions{}, dopt), truth_value};
  return out;
}

void print(const Outcome& o, const std::string& ext) {
  std::printf("[%s truth %.4g] verdict %s: %s\n", ext.c_str(), o.truth, o.d.verdict.cause.c_str(), o.d.verdict.statement.c_str());
  for (const auto& c : o.d.candidates)
    std::printf("    %-20s score %.3f  %s=%.4g [%.4g, %.4g]  rmse %.4f  dBIC %.2f  %ld evaluations %.1f s %s\n", c.name.c_str(), c.score,
                c.key.c_str(), c.value, c.ci_lo, c.ci_hi, c.rmse_deg, c.delta_bic, c.evaluations, c.wall_s, c.note.c_str());
}

/// A candidate's interval end is marked as where the profile stops (ci_open) exactly where the profile
/// never crosses the interval's line between its best point and its outermost point on that side (white
/// noise, as on gaitid's synthetic trials: RSS_min (1 + chi2(1, 0.95) / (n - p))), and that outermost
/// point is not the extension's off value `off`; and then that point is the entry's outer limit (short
/// of it the profile goes on).
void expect_ends_open_where_the_profile_stops_below_its_line(const Diagnosis& d, const CandidateResult& c, double off) {
  ASSERT_FALSE(c.profile_values.empty()) << c.name;
  const auto& v = c.profile_values;
  const auto& r = c.profile_rmse_deg;
  ASSERT_EQ(v.size(), r.size()) << c.name;
  const double n = d.n_residuals, p = d.n_baseline_parameters + 1;
  const std::size_t best = static_cast<std::size_t>(std::min_element(r.begin(), r.end()) - r.begin());
  const double line = r[best] * r[best] * (1 + 3.841 / (n - p));
  auto below = [&](std::size_t i) { return r[i] * r[i] <= line; };
  // Every point from the best one out to the outermost on a side (user units; to_model > 0 here) below the line.
  auto stops_below = [&](bool lower) {
    std::size_t outer = best;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (lower ? v[i] > v[best] : v[i] < v[best]) continue;
      if (!below(i)) return false;
      if (lower ? v[i] < v[outer] : v[i] > v[outer]) outer = i;
    }
    return std::abs(v[outer] - off) > 1e-9 * std::max(1.0, std::abs(off));
  };
  const bool lo_open = c.ci_open == "lower" || c.ci_open == "both", hi_open = c.ci_open == "upper" || c.ci_open == "both";
  const double vlo = *std::min_element(v.begin(), v.end()), vhi = *std::max_element(v.begin(), v.end());
  EXPECT_EQ(lo_open, stops_below(true)) << c.name << " at " << vlo << ": [" << c.ci_lo << ", " << c.ci_hi << "] " << c.ci_open;
  EXPECT_EQ(hi_open, stops_below(false)) << c.name << " at " << vhi << ": [" << c.ci_lo << ", " << c.ci_hi << "] " << c.ci_open;
  const ExtensionParameter& ep = find_extension(c.name).parameter;
  auto near = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); };
  if (lo_open) {
    EXPECT_DOUBLE_EQ(c.ci_lo, vlo) << c.name;
    EXPECT_TRUE(near(vlo, std::min(ep.outer_lower, ep.lower))) << c.name << " stops at " << vlo << " below its line";
  }
  if (hi_open) {
    EXPECT_DOUBLE_EQ(c.ci_hi, vhi) << c.name;
    EXPECT_TRUE(near(vhi, std::max(ep.outer_upper, ep.upper))) << c.name << " stops at " << vhi << " below its line";
  }
}

/// The off value of a hidden-effect trial's candidate (user units): what leaves the baseline unchanged.
double off_value(const Diagnosis& d, const CandidateResult& c) {
  if (c.name == "midfoot_contact") return find_extension(c.name).parameter.lower;  // the softest sphere
  if (c.name == "heel_pad_exponent") return hidden_effect_fit_model().heel.n;
  if (c.name == "afo_bilinear") {  // k_pf = the baseline's k
    for (const auto& q : d.baseline.parameters)
      if (q.name == "afo.k") return q.value;
    ADD_FAILURE() << "no afo.k in the baseline";
  }
  return 0.0;
}
}  // namespace

// Hidden-effect magnitudes: seeded draws from these ranges (user units; a random sign where the
// effect has one). The ranges sit above each entry's detection limit at 0.3 deg noise, measured by
// tools/study/detection_limits (see the issue note).
// afo_bilinear: a plantarflexion stop, k_pf 8 to 16 times the AFO's k = 50. On gaitid's pattern the
// stance ankle plantarflexes to only about -4.5 deg, so a stiffer plantarflexion side acts over a
// small range: `gaitid_detection_limits --entries afo_bilinear --magnitudes 300,400,500,600,800
// --seeds 2 --threads 1` named it at 400, 500, 600 and 800 with both seeds (300: one of two, the
// other named ground_offset), i.e. a detection limit of k_pf = 400 N m/rad.
const std::vector<HiddenCase>& hidden_cases() {
  static const std::vector<HiddenCase> c = {
      {"afo_damping", 2.0, 4.0, false},       {"afo_neutral_angle", 3.0, 6.0, true},
      {"afo_bilinear", 400.0, 800.0, false},  {"metatarsal_damping", 20.0, 40.0, false},
      {"midfoot_contact", 1e7, 1e8, false},   {"moment_delay", 15.0, 30.0, true},
      {"ground_offset", 2.0, 4.0, true},
  };
  return c;
}

double draw(const HiddenCase& h, unsigned seed) {
  std::mt19937 rng(1000 + seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const bool log_range = h.hi / h.lo > 5.0;
  double v = log_range ? h.lo * std::pow(h.hi / h.lo, u(rng)) : h.lo + (h.hi - h.lo) * u(rng);
  if (h.signed_ && u(rng) < 0.5) v = -v;
  return v;
}

TEST(HiddenEffect, VerdictNamesEveryCatalogueEntryAndItsIntervalsCoverTheTruth) {
  // One seeded trial per entry. The verdict must name the hidden entry; its 95 % profile-likelihood
  // interval must cover the truth in at least 5 of the 7. Measured with the Levenberg-Marquardt
  // baseline search and threshold-crossing interval ends: 7 of 7 named, 5 of 7 covered
  // (afo_neutral_angle 2.58 [1.30, 4.98] against 5.45; midfoot_contact 1.74e7 [1.53e7, 2.03e7]
  // against 1.43e7); with BOBYQA polishes and symmetric parabola ends 4 of 7 (metatarsal_damping
  // 42.5 [28.8, 56.2] against 28.5 missed too). The two misses are these seeds' noise, not the
  // profile: a multi-start fit of (k, alpha) at each grid value traces the same smooth profile
  // (afo_neutral_angle: minimum near 2.6 deg, RSS at the truth 0.49 deg^2 above it where the
  // threshold is 0.39; midfoot_contact: 0.66 above against 0.37), and over 10 further
  // seeds each (seeds 300-309, the entry as the only extension, Levenberg-Marquardt) the likelihood-
  // ratio statistic at the truth stayed below chi2(1, 0.95) in 9 of 10 for both entries. The one
  // afo_neutral_angle outlier (23.5) was the heel-strike sample's noise carried into the initial
  // state; with initial.ankle and initial.ankle_velocity fitted as nuisance parameters, 10 of 10.
  // The baseline now fits those two offsets (hidden_effect_baseline, as
  // configs/diagnose_orthosis.yaml): 7 of 7 named or flagged (afo_damping c 3.88 flagged inconclusive,
  // LRT p 0.0002), 6 of 7 covered (midfoot_contact 1.73e7 [1.52e7, 2.02e7] against 1.43e7 missed).
  int covered = 0;
  std::string missed;
  for (std::size_t i = 0; i < hidden_cases().size(); ++i) {
    const HiddenCase& h = hidden_cases()[i];
    const unsigned seed = 21 + static_cast<unsigned>(i);
    const double truth = draw(h, seed);
    const Outcome o = run_case(h.extension, truth, seed);
    print(o, h.extension);
    for (const auto& c : o.d.candidates) expect_ends_open_where_the_profile_stops_below_its_line(o.d, c, off_value(o.d, c));
    // Named, or flagged: "inconclusive" naming it when it falls short of the verdict's threshold but
    // would move k or alpha by more than their intervals (issue 13: never a clean "none").
    const bool named = o.d.verdict.names_or_flags(h.extension);
    EXPECT_TRUE(named) << o.d.verdict.statement;
    EXPECT_LT(o.d.verdict.rmse_after_deg, o.d.verdict.rmse_before_deg) << h.extension;
    EXPECT_LT(o.d.verdict.rmse_after_deg, 0.38) << h.extension << ": with the effect modelled the residual falls towards the 0.3 deg noise";
    if (named && o.d.verdict.ci_lo <= truth && truth <= o.d.verdict.ci_hi) ++covered;
    else missed += " " + h.extension;
  }
  std::printf("intervals covering the truth: %d of %zu; missed:%s\n", covered, hidden_cases().size(), missed.c_str());
  EXPECT_GE(covered, 5) << "missed:" << missed;
}

// The entries real data asked for (issue 13), in a test of their own so that ctest runs it beside the
// one above. Ranges above the detection limits measured by `gaitid_detection_limits --entries NAME
// --magnitudes a,b,c --seeds 3 --threads 1` (seeds 500-502; the verdict per seed):
// heel_drop 1 mm: heel_drop 3 of 3 (fitted 2.16, 0.97, 0.60 mm); 2 mm: heel_drop (seed 500; the rest not
// run): a limit at or below 1 mm.
// activation_lag 10 ms: moment_delay, activation_lag, none; 20 ms: activation_lag (dBIC -30.4), moment_delay
// (its own dBIC -23.1): a lag this short is a delay to the ankle angle (their sensitivities correlate
// 0.92 with afo.k and alpha projected out); 40 ms: activation_lag 3 of 3 (fitted 44.9, 39.4, 25.1 ms,
// dBIC -49.7, -42.6, -26.8): a limit of 40 ms, its interval covering the truth in 6 of the 9 trials.
// heel_pad_exponent is not here: with the force at 3 mm kept, n = 2.0 gave none on seeds 500 and 501
// (dBIC -1.1 and +3.8), and this test's draw n = 2.705 (seed 42) gave none with an RMSE unchanged
// (0.2986 deg): on this trial the heel's curve shape moves the ankle angle by 0.10 deg RMS at n = 2.5
// (0.14 at n = 3), below what 0.3 deg noise lets the verdict name within n in [1, 3].
const std::vector<HiddenCase>& issue13_cases() {
  static const std::vector<HiddenCase> c = {
      {"activation_lag", 40.0, 60.0, false},
      {"heel_drop", 2.0, 4.0, false},
  };
  return c;
}

TEST(HiddenEffect, ActivationLagAndHeelDropAreNamed) {
  for (std::size_t i = 0; i < issue13_cases().size(); ++i) {
    const HiddenCase& h = issue13_cases()[i];
    const unsigned seed = 41 + static_cast<unsigned>(i);
    const double truth = draw(h, seed);
    const Outcome o = run_case(h.extension, truth, seed);
    print(o, h.extension);
    const bool named = o.d.verdict.names_or_flags(h.extension);
    EXPECT_TRUE(named) << h.extension << " " << truth << ": " << o.d.verdict.statement;
    EXPECT_LT(o.d.verdict.rmse_after_deg, o.d.verdict.rmse_before_deg) << h.extension;
  }
}

TEST(HiddenEffect, AfoDampingAbsorbedIntoTheStiffnessIsNamedOrFlagged) {
  // Issue 13: hidden AFO damping c = 7 N m s/rad (truth k 50, alpha 0.85) came back as k = 114 with the
  // verdict "none" (the candidate reached dBIC -6.2, LRT p 0.001). The damping is absorbed into a stiffer
  // spring, so the verdict must name it or flag the baseline's k as not readable: never a clean "none".
  int past_grid = 0;
  for (unsigned seed : {700u, 701u, 702u}) {
    const Outcome o = run_case("afo_damping", 7.0, seed, {"afo_damping"});
    print(o, "afo_damping");
    const bool named = o.d.verdict.names_or_flags("afo_damping");
    EXPECT_TRUE(named) << "seed " << seed << ": " << o.d.verdict.statement;
    ASSERT_EQ(o.d.candidates.size(), 1u);
    const auto& c = o.d.candidates.front();
    const auto k = std::find_if(c.shifts.begin(), c.shifts.end(), [](const ParameterShift& s) { return s.name == "afo.k"; });
    ASSERT_NE(k, c.shifts.end());
    std::printf("seed %u: baseline k %.1f, with the damping %.1f (truth 50), %.2f times k's interval\n", seed, k->baseline,
                k->with_candidate, k->ratio);
    EXPECT_LT(std::abs(k->with_candidate - 50.0), std::abs(k->baseline - 50.0)) << "the damping should take k back towards its truth";
    // The baseline's interval misses the truth (the damping absorbed); the range over the fits the data
    // cannot rule out (here the damping's profile) must take it in.
    const auto rk = std::find_if(o.d.robust.begin(), o.d.robust.end(), [](const RobustRange& r) { return r.name == "afo.k"; });
    ASSERT_NE(rk, o.d.robust.end());
    std::printf("seed %u: k %.1f [%.1f, %.1f], not ruled out [%.1f, %.1f] (%s / %s)\n", seed, rk->value, rk->lo, rk->hi, rk->robust_lo,
                rk->robust_hi, rk->lo_by.c_str(), rk->hi_by.c_str());
    EXPECT_FALSE(rk->lo <= 50.0 && 50.0 <= rk->hi) << "the absorbed damping should move k past its interval";
    EXPECT_LE(rk->robust_lo, 50.0) << "seed " << seed;
    EXPECT_GE(rk->robust_hi, 50.0) << "seed " << seed;
    // Where the damping's profile still lies below its interval's line (RSS_min + chi2(1, 0.95) s^2) at
    // the grid's end (c = 10), it goes on past it until it crosses the line (the outer limit, 40, is far):
    // the interval ends where the data put it, not at the grid. Before (804bc77), seeds 700 and 701 gave
    // intervals cut at 10 ([2.569, 10] and [3.208, 10]).
    expect_ends_open_where_the_profile_stops_below_its_line(o.d, c, 0.0);
    EXPECT_EQ(c.ci_open, "no") << "seed " << seed << ": [" << c.ci_lo << ", " << c.ci_hi << "]";
    EXPECT_EQ(o.d.verdict.statement.find("outer limit"), std::string::npos) << o.d.verdict.statement;
    const double grid_upper = find_extension("afo_damping").parameter.upper;
    const double top = *std::max_element(c.profile_values.begin(), c.profile_values.end());
    if (c.ci_hi > grid_upper) {
      ++past_grid;
      EXPECT_GT(top, c.ci_hi) << "a profile point past the upper end, above the line";
    }
  }
  EXPECT_GE(past_grid, 1) << "measured: seeds 700 and 701 end at c = 11.0 and 12.6";
}

TEST(HiddenEffect, AfoDampingBeyondTheGridIsFittedThereAndItsIntervalCoversTheTruth) {
  // Hidden AFO damping c = 12 N m s/rad, past the catalogue's grid (0 to 10): the profile must go on past
  // 10 to its minimum and close its interval around the truth. With the profile stopped at the grid,
  // every estimate was 10 and every interval [x, 10] missed 12 (gaitid_detection_limits, 4x cell, 0 of 10).
  // Measured: 11.67 [10.18, 16.49], 15.02 [10.36, 18.33], 11.55 [7.34, 13.79].
  const double truth = 12.0;
  const double grid_upper = find_extension("afo_damping").parameter.upper;
  int covered = 0;
  for (unsigned seed : {700u, 701u, 702u}) {
    const Outcome o = run_case("afo_damping", truth, seed, {"afo_damping"});
    print(o, "afo_damping");
    ASSERT_EQ(o.d.candidates.size(), 1u);
    const auto& c = o.d.candidates.front();
    EXPECT_EQ(o.d.verdict.cause, "afo_damping") << "seed " << seed << ": " << o.d.verdict.statement;
    EXPECT_GT(c.value, grid_upper) << "seed " << seed;
    EXPECT_EQ(c.ci_open, "no") << "seed " << seed << ": the profile crosses its line on both sides";
    expect_ends_open_where_the_profile_stops_below_its_line(o.d, c, 0.0);
    covered += c.ci_lo <= truth && truth <= c.ci_hi;
  }
  EXPECT_GE(covered, 2) << "of 3";
}

TEST(DiagnoseProfile, IntervalEndsLieWhereAnIndependentFitCrossesTheChiSquareLine) {
  // The afo_neutral_angle trial of the hidden-effect test (seed 22), whose profile is asymmetric:
  // steep towards 0 deg, flat towards larger angles. At each end of the reported interval, an
  // independent fit of (k, alpha) with theta0 held there (the search from 8 LHS starts, not the
  // profile's polish warm-started from its neighbours) must reach RSS_min + chi2(1, 0.95) s^2 to within
  // 20 % of that rise. A symmetric parabola through the points near the minimum put the upper end at
  // 3.71 deg, where the independent fit lies only 0.37 of the rise above the minimum; threshold
  // crossings of polishes that stopped short put it at 4.25 deg (0.65 of the rise).
  const HiddenCase& h = hidden_cases()[1];
  ASSERT_EQ(h.extension, "afo_neutral_angle");
  const double truth = draw(h, 22);
  std::shared_ptr<const StanceModel> model;
  const Outcome o = run_case(h.extension, truth, 22, {h.extension}, &model);
  print(o, h.extension);
  ASSERT_EQ(o.d.candidates.size(), 1u);
  const CandidateResult& c = o.d.candidates.front();
  const double n = o.d.n_residuals;
  const double rise = 3.841 * c.rss / (n - (o.d.n_baseline_parameters + 1));
  // RSS of an independent fit of the baseline parameters with theta0 held at `deg`.
  auto independent_rss = [&](double deg) {
    const double theta0 = deg * M_PI / 180.0;
    std::vector<ParameterSpec> specs = hidden_effect_baseline();  // the diagnosis' baseline, theta0 held
    specs.push_back({"afo.theta0", theta0, theta0 - 1, theta0 + 1, true, false});
    Objective obj({model}, ParameterTransform(specs));
    SearchOptions so;
    so.local = "lm";
    so.starts = 8;
    so.max_evals = 400;
    so.local_max_evals = 80;
    so.seed = 3;
    so.threads = 2;
    return n * std::pow(run_search(obj, so).cost_final, 2);
  };
  for (double end_deg : {c.ci_lo, c.ci_hi}) {
    const double rss = independent_rss(end_deg);
    std::printf("interval end %.3f deg: independent fit RSS %.4f, profile minimum %.4f, rise %.4f (%.2f of it)\n", end_deg, rss,
                c.rss, rise, (rss - c.rss) / rise);
    EXPECT_NEAR((rss - c.rss) / rise, 1.0, 0.2) << "end " << end_deg << " deg";
  }
  // The profile points whose polish stopped far above the line (LmSettings::give_up_above): the one
  // nearest the estimate, where a stop is likeliest to hide a point below the line, fitted independently
  // as the ends are, must lie above the line too.
  ASSERT_EQ(c.profile_stopped.size(), c.profile_values.size());
  std::size_t near = c.profile_values.size();
  for (std::size_t j = 0; j < c.profile_values.size(); ++j)
    if (c.profile_stopped[j] && (near == c.profile_values.size() || std::abs(c.profile_values[j] - c.value) < std::abs(c.profile_values[near] - c.value)))
      near = j;
  ASSERT_LT(near, c.profile_values.size()) << "measured: the steep side's far points stop early";
  const double rss = independent_rss(c.profile_values[near]);
  const double stopped_rss = n * std::pow(c.profile_rmse_deg[near], 2);  // the profile is the cost (sigma 1 deg here)
  std::printf("stopped point %.3f deg: polish RSS %.4f, independent fit RSS %.4f, line %.4f\n", c.profile_values[near], stopped_rss, rss, c.rss + rise);
  EXPECT_GT(rss, c.rss + rise) << "a stopped point lies above the line";
}

TEST(DiagnoseProfile, Ar1IntervalLineRisesByTheLongRunVarianceOfTheNoiseAlongTheEffectAndNotOnWhiteNoise) {
  // Hidden AFO damping c = 6 (twice its detection limit), the candidate's interval and statistic
  // sandwich-adjusted (uncertainty ar1, as on measured trials). With white noise the adjustment must
  // leave the line where it is (the AR(1) sandwich of a white residual is the white-noise variance).
  // With AR(1) noise of lag-1 0.9 (a real trial's residual: 0.87-0.94) the line must rise by the noise's
  // long-run variance along the extension's effect, d' R d / d' d with R_ij = 0.9^|i-j| the TRUE noise
  // correlation and d the residual's change from the baseline fit to the candidate's (both evaluated
  // here), to within what a lag-1 estimated from one stance of 66 samples leaves (a factor 1.5: the
  // code estimates the lag-1 from the residual). Measured: white 1.201; AR(1) 6.651 against 8.094 here.
  // The interval with the white-noise line missed the truth ([7.17, 9.64] with the truth 6); adjusted
  // [3.49, 10].
  const Extension& e = find_extension("afo_damping");
  for (double lag1 : {0.0, 0.9}) {
    const ModelOptions truth = hidden_effect_truth(e, 6.0);
    const Trial trial = synthesize_trial(gait_pattern_for(truth), truth, 0.3, 3000, "hidden afo_damping", lag1);
    auto model = std::make_shared<StanceModel>(trial, hidden_effect_fit_model());
    const SearchOptions so = hidden_effect_search(3000);
    DiagnoseOptions dopt;
    dopt.candidates = {"afo_damping"};
    dopt.refit = so;
    dopt.refit.local_max_evals = 8;
    dopt.uncertainty = "ar1";
    const Diagnosis d = diagnose({model}, {}, hidden_effect_baseline(), so, ObjectiveOptions{}, dopt);
    ASSERT_EQ(d.candidates.size(), 1u);
    const CandidateResult& c = d.candidates.front();
    ASSERT_TRUE(c.note.empty()) << c.note;
    std::printf("lag-1 %.1f: c = %.3f [%.3f, %.3f], inflation %.3f, LR %.2f, dBIC %.2f\n", lag1, c.value, c.ci_lo, c.ci_hi,
                c.interval_inflation, c.lrt, c.delta_bic);
    if (lag1 == 0.0) {
      EXPECT_GE(c.interval_inflation, 1.0);
      EXPECT_LT(c.interval_inflation, 1.3) << "white noise";
      continue;
    }
    // The effect: the candidate's residual at its fit minus the baseline's at its fit.
    std::vector<double> base_values, cand_values;
    for (const auto& p : d.baseline.parameters) base_values.push_back(p.value);
    for (const auto& p : c.parameters) cand_values.push_back(p.value);
    std::vector<ParameterSpec> specs = hidden_effect_baseline();
    specs.push_back({e.parameter.parameter, c.value, 0.0, e.parameter.upper, false, false});
    ASSERT_EQ(cand_values.size(), specs.size());
    const Evaluation r0 = Objective({model}, ParameterTransform(hidden_effect_baseline())).evaluate_values(base_values);
    const Evaluation r1 = Objective({model}, ParameterTransform(specs)).evaluate_values(cand_values);
    ASSERT_EQ(r0.residuals.size(), r1.residuals.size());
    const std::size_t n = r0.residuals.size();
    double num = 0, den = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double di = r1.residuals[i] - r0.residuals[i];
      den += di * di;
      for (std::size_t j = 0; j < n; ++j)
        num += di * std::pow(lag1, std::abs(static_cast<double>(i) - static_cast<double>(j))) * (r1.residuals[j] - r0.residuals[j]);
    }
    const double expected = num / den;
    std::printf("  long-run variance factor along the effect with the true lag-1: %.3f (%zu samples)\n", expected, n);
    EXPECT_GT(expected, 2.5) << "the test must tell correlated noise from white";
    EXPECT_GT(c.interval_inflation, expected / 1.5);
    EXPECT_LT(c.interval_inflation, expected * 1.5);
    EXPECT_TRUE(c.ci_lo <= 6.0 && 6.0 <= c.ci_hi) << "the adjusted interval covers the truth";
  }
}

TEST(DiagnoseStrides, AnEffectInOneOfThreeStridesIsNotNamedWhereAnEffectInAllThreeIs) {
  // Hidden effects with known truth per stride: three strides of the hidden-effect protocol (seed
  // 5000, each its own noise). AFO damping c = 6 N m s/rad (twice its detection limit) in all three:
  // the leave-one-stride-out check must find the strides alike and let the name stand, its interval
  // covering the truth (measured with each stride's own heel-strike offsets: pooled 5.76 [3.71, 7.96];
  // left out 5.94, 6.19, 5.30; heterogeneity Q 0.48 against chi2(2, 0.95) 5.99; a fourth stride held
  // out 0.332 -> 0.296 deg with the damping). A midfoot sphere (cN 2.5e7, the value the hidden-effect test
  // names) under the first stride only, none under the other two (strides that differ, the case the
  // real-data verdicts raise: Moore 2015's single strides gave metatarsal damping c 5 to 46 N m s/rad):
  // pooled, the sphere earns its parameter (dBIC -39.3); the check must see that the strides disagree
  // (left out 2.6e4, 1.16e7, 1.15e7: Q 2426, the jackknife interval holds the off value) and keep the
  // name from it. With the check's result removed, the same diagnosis names it. (A +30 ms moment delay
  // or a -8 mm floor in one stride of three did not earn its parameter pooled: dBIC +3.7 and -7.1.)
  // The alike case fits each stride's own heel-strike offsets (initial.ankle@j, initial.ankle_velocity@j:
  // every left-out refit drops one stride's and renumbers the later ones) and holds a fourth stride
  // out (the shared parameters alone act on it).
  struct Case {
    std::string entry;
    std::vector<double> magnitude;  ///< per stride (user units); 0 = off; a fourth: held out
    bool named;
    bool per_stride_offsets;
  };
  for (const Case& k : {Case{"afo_damping", {6.0, 6.0, 6.0, 6.0}, true, true}, Case{"midfoot_contact", {2.5e7, 0.0, 0.0}, false, false}}) {
    const Extension& e = find_extension(k.entry);
    std::vector<std::shared_ptr<const StanceModel>> fit, held;
    for (std::size_t j = 0; j < k.magnitude.size(); ++j) {
      const ModelOptions truth = k.magnitude[j] != 0.0 ? hidden_effect_truth(e, k.magnitude[j]) : hidden_effect_truth();
      const Trial trial = synthesize_trial(gait_pattern_for(truth), truth, 0.3, stride_seed(5000, j), "hidden " + k.entry + ", stride " + std::to_string(j));
      (j < 3 ? fit : held).push_back(std::make_shared<StanceModel>(trial, hidden_effect_fit_model()));
    }
    const SearchOptions so = hidden_effect_search(5000);
    DiagnoseOptions dopt;
    dopt.candidates = {k.entry};
    dopt.refit = so;
    dopt.refit.local_max_evals = 8;
    dopt.stride_check = "on";
    const std::vector<ParameterSpec> specs = k.per_stride_offsets ? hidden_effect_baseline_per_stride(3) : hidden_effect_baseline();
    const Diagnosis d = diagnose(fit, held, specs, so, ObjectiveOptions{}, dopt);
    ASSERT_EQ(d.candidates.size(), 1u);
    const CandidateResult& c = d.candidates.front();
    ASSERT_TRUE(c.note.empty()) << c.note;
    std::printf("%s %g, %g, %g: pooled %.3f [%.3f, %.3f], dBIC %.2f; verdict %s\n  %s\n", k.entry.c_str(), k.magnitude[0], k.magnitude[1],
                k.magnitude[2], c.value, c.ci_lo, c.ci_hi, c.delta_bic, d.verdict.cause.c_str(), d.verdict.statement.c_str());
    ASSERT_TRUE(c.strides.done) << "the check runs on the candidate the verdict takes";
    for (std::size_t j = 0; j < c.strides.value.size(); ++j)
      std::printf("  stride %zu left out: %.3f [%.3f, %.3f], dBIC %.2f\n", j, c.strides.value[j], c.strides.ci_lo[j], c.strides.ci_hi[j],
                  c.strides.delta_bic[j]);
    std::printf("  jackknife [%.3f, %.3f], Q %.3f (threshold %.3f), %ld evaluations\n", c.strides.lo, c.strides.hi, c.strides.q, c.strides.q_threshold,
                c.strides.evaluations);
    EXPECT_LT(c.delta_bic, -dopt.min_delta_bic) << "pooled, the candidate earns its parameter";
    if (!held.empty()) {
      std::printf("  held out: baseline %.4f deg, with the candidate %.4f deg\n", d.heldout_rmse_deg, c.heldout_rmse_deg);
      EXPECT_LT(c.heldout_rmse_deg, d.heldout_rmse_deg) << "the damping is in the held-out stride too";
    }
    if (k.named) {
      EXPECT_FALSE(c.strides.disagree) << "Q " << c.strides.q << ": alike strides";
      EXPECT_EQ(d.verdict.cause, k.entry) << d.verdict.statement;
      EXPECT_TRUE(d.verdict.ci_lo <= k.magnitude[0] && k.magnitude[0] <= d.verdict.ci_hi) << "[" << d.verdict.ci_lo << ", " << d.verdict.ci_hi << "]";
    } else {
      EXPECT_TRUE(c.strides.disagree) << "Q " << c.strides.q;
      EXPECT_TRUE(c.strides.holds_off) << "[" << c.strides.lo << ", " << c.strides.hi << "]";
      EXPECT_NE(d.verdict.cause, k.entry) << d.verdict.statement;
      EXPECT_EQ(d.verdict.stride_rejected, std::vector<std::string>{k.entry});
      Diagnosis unchecked = d;
      for (auto& x : unchecked.candidates) x.strides = StrideCheck{};
      decide_verdict(unchecked, dopt, false);
      EXPECT_EQ(unchecked.verdict.cause, k.entry) << unchecked.verdict.statement;
    }
  }
}

TEST(DiagnoseStrides, ACandidateWhoseOffValueAPerStrideParameterSetsIsNotRefittedAsShared) {
  // Two strides whose AFO stiffness is fitted per stride (afo.k@0, afo.k@1): the bilinear AFO's
  // plantarflexion stiffness is off where it equals each stride's own k, which one shared value cannot
  // be, so the candidate must not run (a refit started there would not contain the baseline); AFO damping,
  // off at 0 on both, runs. A small search: only the candidates' gating is checked here.
  std::vector<std::shared_ptr<const StanceModel>> fit;
  for (std::size_t j = 0; j < 2; ++j) {
    const ModelOptions truth = hidden_effect_truth();
    fit.push_back(std::make_shared<StanceModel>(synthesize_trial(gait_pattern_for(truth), truth, 0.3, stride_seed(5200, j), "two strides"),
                                                hidden_effect_fit_model()));
  }
  SearchOptions so = hidden_effect_search(5200);
  so.starts = 1;
  so.max_evals = 20;
  so.local_max_evals = 10;
  DiagnoseOptions dopt;
  dopt.candidates = {"afo_bilinear", "afo_damping"};
  dopt.refit = so;
  dopt.refit.local_max_evals = 2;
  dopt.profile_points = 3;
  const std::vector<ParameterSpec> specs = {{"afo.k@0", 40, 1, 300, false, true}, {"afo.k@1", 60, 1, 300, false, true}, {"alpha", 1.0, 0.4, 1.2, false, false}};
  const Diagnosis d = diagnose(fit, {}, specs, so, ObjectiveOptions{}, dopt);
  auto cand = [&](const std::string& n) {
    const auto it = std::find_if(d.candidates.begin(), d.candidates.end(), [&](const CandidateResult& c) { return c.name == n; });
    if (it != d.candidates.end()) return *it;
    ADD_FAILURE() << n << " is not among the candidates";
    return CandidateResult{};
  };
  const CandidateResult bilinear = cand("afo_bilinear"), damping = cand("afo_damping");
  EXPECT_NE(bilinear.note.find("off value differs between the fit trials"), std::string::npos) << bilinear.note;
  EXPECT_TRUE(bilinear.profile_values.empty());
  EXPECT_TRUE(damping.note.empty()) << damping.note;
  EXPECT_FALSE(damping.profile_values.empty()) << "AFO damping was refitted";
}

TEST(DiagnoseStrides, StatisticsInTheProfilesCoordinateAgainstHandComputedValues) {
  // The check's arithmetic on made-up left-out values, against the formulas worked by hand here: the
  // floor offset (mm, to_model 1e-3: the interval must come back in mm), and the midfoot sphere (log
  // scale, its off value the range's lower bound 1e3).
  const Extension& g = find_extension("ground_offset");
  StrideCheck s;
  s.value = {-5.0, -7.0, -3.0};
  s.off = 0.0;
  stride_statistics(s, -5.0, -6.0, -4.0, false, false, g);
  // se^2 = 2/3 (0 + 4 + 4) (1e-3 m)^2; se_profile = 1e-3 / 1.96 m; Q = 2 se^2 / se_profile^2.
  const double se = std::sqrt(2.0 / 3.0 * 8.0) * 1e-3, sp = 1e-3 / 1.96;
  EXPECT_NEAR(s.se_u, se, 1e-12);
  EXPECT_NEAR(s.se_profile_u, sp, 1e-12);
  EXPECT_NEAR(s.q, 2.0 * se * se / (sp * sp), 1e-9);
  EXPECT_TRUE(s.disagree) << "Q " << s.q << " > 5.99";
  EXPECT_NEAR(s.lo, -5.0 - 4.303 * se * 1e3, 1e-3);
  EXPECT_NEAR(s.hi, -5.0 + 4.303 * se * 1e3, 1e-3);
  EXPECT_TRUE(s.holds_off) << "[" << s.lo << ", " << s.hi << "] mm";
  EXPECT_TRUE(s.rejects());
  // The same spread with a profile interval as wide as the scatter: alike.
  stride_statistics(s, -5.0, -9.0, -1.0, false, false, g);
  EXPECT_NEAR(s.q, 2.0 * se * se / std::pow(4e-3 / 1.96, 2), 1e-9);
  EXPECT_FALSE(s.disagree);
  EXPECT_FALSE(s.rejects());
  // An interval whose lower end is the refit's bound: its half-width from the closed (upper) side.
  stride_statistics(s, -5.0, -15.0, -4.0, true, false, g);
  EXPECT_NEAR(s.se_profile_u, 1e-3 / 1.96, 1e-12);
  // Log scale: values 1e6, 1e7, 1e5 about 1e6; the off value 1e3 is the range's lower bound.
  const Extension& m = find_extension("midfoot_contact");
  StrideCheck t;
  t.value = {1e6, 1e7, 1e5};
  t.off = m.parameter.lower;
  stride_statistics(t, 1e6, 5e5, 2e6, false, false, m);
  const double l10 = std::log(10.0), se_log = std::sqrt(2.0 / 3.0 * 2.0) * l10;
  EXPECT_NEAR(t.se_u, se_log, 1e-9);
  EXPECT_NEAR(t.se_profile_u, std::log(4.0) / (2 * 1.96), 1e-9);
  EXPECT_NEAR(t.hi, 1e6 * std::exp(4.303 * se_log) > 1e9 ? 1e9 : 1e6 * std::exp(4.303 * se_log), 1e-3 * t.hi);
  EXPECT_DOUBLE_EQ(t.lo, 1e3) << "clipped at the range's lower end";
  EXPECT_FALSE(t.lo_at_bound) << "that end is the off value";
  EXPECT_TRUE(t.holds_off);
  // A value that is not finite: the strides disagree and the check rejects.
  t.value = {1e6, std::nan(""), 1e5};
  stride_statistics(t, 1e6, 5e5, 2e6, false, false, m);
  EXPECT_TRUE(t.disagree);
  EXPECT_TRUE(t.rejects());
  // The first two of five strides (an early stop): n = 5 in the jackknife's factor, t(4) and chi2(4),
  // the sum of squares the two values' (-7 and -3 about -5: 8 mm^2). Every further value adds a square,
  // so these are lower bounds of the full check's: a rejection here is the full check's.
  StrideCheck p;
  p.value = {-7.0, -3.0};
  p.off = 0.0;
  stride_statistics(p, -5.0, -6.0, -4.0, false, false, g, 5);
  const double se5 = std::sqrt(4.0 / 5.0 * 8.0) * 1e-3;
  EXPECT_EQ(p.strides, 5u);
  EXPECT_TRUE(p.stopped_early());
  EXPECT_NEAR(p.se_u, se5, 1e-12);
  EXPECT_NEAR(p.q, 4.0 * se5 * se5 / (sp * sp), 1e-9);
  EXPECT_NEAR(p.q_threshold, 9.488, 1e-3) << "chi2(4, 0.95)";
  EXPECT_NEAR(p.t_quantile, 2.776, 1e-3) << "t(4, 0.975)";
  EXPECT_NEAR(p.hi, -5.0 + 2.776 * se5 * 1e3, 1e-2);
  EXPECT_TRUE(p.rejects());
  for (double v : {-5.0, -1.0, -9.0}) {  // any three more: still rejected, Q and the interval no smaller
    StrideCheck f = p;
    f.value.insert(f.value.end(), 3, v);
    stride_statistics(f, -5.0, -6.0, -4.0, false, false, g);
    EXPECT_FALSE(f.stopped_early());
    EXPECT_TRUE(f.rejects());
    EXPECT_GE(f.q, p.q);
    EXPECT_LE(f.lo, p.lo);
    EXPECT_GE(f.hi, p.hi);
  }
  // diagnosis.txt says so of a check that stopped there: its values are the first strides', its Q and
  // interval lower bounds ("at least"), the candidate not named.
  p.done = true;
  p.ci_lo = {-8.0, -4.0};
  p.ci_hi = {-6.0, -2.0};
  p.delta_bic = {-20.0, -15.0};
  p.evaluations = 123;
  Diagnosis d;
  CandidateResult c;
  c.name = "ground_offset";
  c.key = "offset_mm";
  c.unit = "mm";
  c.strides = p;
  d.candidates.push_back(c);
  const std::string text = diagnosis_text(d);
  auto has = [&](const std::string& want) { EXPECT_NE(text.find(want), std::string::npos) << "no '" << want << "' in\n" << text; };
  has("ground_offset, offset_mm with fit trial j left out (j = 0..1, the first 2 of 5: already rejected there, the others could only widen the spread): -7");
  has("mm; jackknife at least [");
  has("holds the off value 0.000; heterogeneity Q at least ");
  has("(the strides disagree): not named; 123 evaluations");
  p.value.insert(p.value.end(), 3, -5.0);  // the full check: no "at least"
  p.ci_lo.insert(p.ci_lo.end(), 3, -6.0);
  p.ci_hi.insert(p.ci_hi.end(), 3, -4.0);
  p.delta_bic.insert(p.delta_bic.end(), 3, -10.0);
  stride_statistics(p, -5.0, -6.0, -4.0, false, false, g);
  d.candidates[0].strides = p;
  const std::string full = diagnosis_text(d);
  EXPECT_EQ(full.find("at least"), std::string::npos) << full;
  EXPECT_NE(full.find("(j = 0..4):"), std::string::npos) << full;
}

class NullTrial : public ::testing::TestWithParam<unsigned> {};

TEST_P(NullTrial, VerdictIsNone) {
  const Outcome o = run_case("", 0.0, GetParam());
  print(o, "none");
  EXPECT_EQ(o.d.verdict.cause, "none") << o.d.verdict.statement;
  EXPECT_FALSE(o.d.residual.systematic) << "white 0.3 deg noise left by a correct model";
  // Every candidate's interval end marked as cut exactly where its profile stops below its line (the
  // heel-pad exponent's grid is its outer limit: on seed 101 its profile stays below the line down to
  // n = 1, the interval [1, 1.84] marked there).
  for (const auto& c : o.d.candidates) expect_ends_open_where_the_profile_stops_below_its_line(o.d, c, off_value(o.d, c));
  // The metatarsal check (the trial carries the truth's toe angle, as markers would): driving the joint
  // by it is no gain beyond the fixed rule's threshold, and it says nothing about the verdict.
  const MetatarsalCheck& m = o.d.metatarsal;
  std::printf("metatarsal check: joint %.3f deg RMS from its measured angle; driven: ankle %.4f -> %.4f deg, dBIC %.2f\n", m.baseline_rmse_deg,
              m.baseline_ankle_rmse_deg, m.driven_ankle_rmse_deg, m.driven_delta_bic);
  ASSERT_TRUE(m.computed && m.driven_ok) << m.note << m.driven_note;
  EXPECT_GT(m.driven_delta_bic, -10.0);
  EXPECT_FALSE(m.unexplained || m.contradicts_verdict) << o.d.verdict.statement;
  // The truth (k 50, alpha 0.85) inside the range over the fits the data cannot rule out.
  for (const auto& r : o.d.robust) {
    const double truth = r.name == "afo.k" ? 50.0 : 0.85;
    std::printf("%s %.4g [%.4g, %.4g], not ruled out [%.4g, %.4g]\n", r.name.c_str(), r.value, r.lo, r.hi, r.robust_lo, r.robust_hi);
    EXPECT_TRUE(r.robust_lo <= truth && truth <= r.robust_hi) << r.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, NullTrial, ::testing::Range(101u, 111u));

TEST(ResidualStats, WhiteNoiseIsRandomAndItsLevelIsRecovered) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 0.3);
  std::vector<double> r(2000);
  for (double& x : r) x = g(rng);
  const ResidualStats s = residual_stats(r);
  EXPECT_NEAR(s.noise_deg, 0.3, 0.02);     // second differences: 6 sigma^2
  EXPECT_NEAR(s.durbin_watson, 2.0, 0.15);  // 2 (1 - rho) with rho = 0
  EXPECT_NEAR(s.runs, s.runs_expected, 4 * std::sqrt(s.runs_expected / 2));
  EXPECT_FALSE(s.systematic);
}

TEST(ResidualStats, SmoothResidualIsSystematic) {
  std::mt19937 rng(6);
  std::normal_distribution<double> g(0.0, 0.3);
  std::vector<double> r(70);
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = 1.0 * std::sin(2 * M_PI * i / 35.0) + g(rng);
  const ResidualStats s = residual_stats(r, 0.3);
  EXPECT_GT(s.lag1_autocorrelation, 0.5);
  EXPECT_LT(s.runs_p, 1e-3);
  EXPECT_TRUE(s.systematic);
}

TEST(Catalogue, EveryEntryChangesTheModelAndUnknownNamesSuggestTheClosest) {
  for (const auto& e : extension_catalogue()) {
    ModelOptions o = test::orthosis_fit_model();  // the synthetic reference model with the AFO worn
    EXPECT_FALSE(extension_enabled(o, e)) << e.name;
    enable_extension(o, e, 0.25 * e.parameter.lower + 0.75 * e.parameter.upper);
    EXPECT_TRUE(extension_enabled(o, e)) << e.name;
  }
  try {
    find_extension("moment_dealy");
    FAIL();
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("moment_delay"), std::string::npos);
  }
}

TEST(RobustRange, OnAQuadraticProfileItIsTheExtendedModelsProfileInterval) {
  // Linear least squares y = k a + c b + noise, the baseline without b. Along the profile of c, k(c) and
  // RSS(c) are exact; with the baseline's curvature a'a in k, the union of the slices widened by
  // sqrt((line - RSS(c)) / rise) is the projection of the extended model's confidence ellipse on k:
  // k_hat +- sqrt(rise (X'X)^-1_kk), computed here from the normal equations, not from the profile.
  std::mt19937 rng(9);
  std::normal_distribution<double> g(0.0, 0.3);
  const int n = 200;
  Eigen::MatrixXd X(n, 2);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    const double t = i / (n - 1.0);
    X(i, 0) = std::sin(3 * t) + 0.2;
    X(i, 1) = X(i, 0) + 0.3 * std::cos(5 * t);  // correlated with a: c trades against k
    y(i) = 50 * X(i, 0) + 0.02 * X(i, 1) + g(rng);
  }
  const Eigen::VectorXd a = X.col(0), b = X.col(1);
  const Eigen::Vector2d beta = (X.transpose() * X).ldlt().solve(X.transpose() * y);
  const double rss_min = (y - X * beta).squaredNorm();
  const double rise = 3.841 * rss_min / (n - 2);
  const double k0 = a.dot(y) / a.dot(a);  // the baseline (c = 0)
  const double hw0 = std::sqrt(rise / a.dot(a));
  RobustRange r;
  r.name = "k";
  r.value = k0;
  r.lo = r.robust_lo = k0 - hw0;
  r.hi = r.robust_hi = k0 + hw0;
  std::vector<double> rss, values;
  const double c_hw = std::sqrt(rise * (X.transpose() * X).inverse()(1, 1));  // c's own interval: the grid spans twice it
  for (int j = 0; j <= 2000; ++j) {
    const double c = beta(1) + c_hw * (-2 + 4 * j / 2000.0);
    const double kc = a.dot(y - c * b) / a.dot(a);
    rss.push_back((y - kc * a - c * b).squaredNorm());
    values.push_back(kc);
  }
  widen_robust_range(r, rss, values, rise, false, "c");
  const double hw = std::sqrt(rise * (X.transpose() * X).inverse()(0, 0));
  std::printf("baseline %.3f [%.3f, %.3f]; range %.4f .. %.4f; extended model's profile interval %.4f .. %.4f\n", k0, r.lo, r.hi, r.robust_lo,
              r.robust_hi, beta(0) - hw, beta(0) + hw);
  ASSERT_GT(hw, 2 * hw0) << "the example should make c trade against k";
  // The range starts from the baseline's own interval (the baseline is c = 0, not ruled out here).
  EXPECT_NEAR(r.robust_lo, std::min(k0 - hw0, beta(0) - hw), 1e-3 * hw);
  EXPECT_NEAR(r.robust_hi, std::max(k0 + hw0, beta(0) + hw), 1e-3 * hw);
  EXPECT_EQ(r.lo_by, "c");
  EXPECT_EQ(r.hi_by, "c");
}

TEST(Verdict, NamesTheLowestDeltaBicAndListsTheOthersWithinTheMargin) {
  // The fixed rule: a candidate earns its parameter below dBIC -10 with LRT p < 0.01; of those, the
  // lowest is named and the others within alternative_delta_bic (6) of it are listed, best first.
  Diagnosis d;
  d.n_residuals = 300;
  auto cand = [](const std::string& name, double dbic, double p, const std::string& note = "") {
    CandidateResult c;
    c.name = name;
    c.delta_bic = dbic;
    c.lrt_p = p;
    c.refit_ok = true;
    c.note = note;
    return c;
  };
  d.candidates = {cand("a", -25.0, 1e-6), cand("b", -30.0, 1e-7), cand("c", -24.5, 1e-6), cand("d", -23.9, 1e-6),
                  cand("e", -29.0, 1e-6, "not applicable"), cand("f", -28.0, 0.02)};
  DiagnoseOptions opt;
  decide_verdict(d, opt, false);
  EXPECT_EQ(d.verdict.cause, "b");
  EXPECT_EQ(d.verdict.alternatives, (std::vector<std::string>{"a", "c"}));  // d is 6.1 away; e has a note; f fails the LRT
  EXPECT_TRUE(d.verdict.names_flags_or_lists("c"));
  EXPECT_FALSE(d.verdict.names_or_flags("c"));
  EXPECT_FALSE(d.verdict.names_flags_or_lists("d"));
  // Nothing earns: none, and no alternatives.
  for (auto& c : d.candidates) c.delta_bic = -5.0;
  decide_verdict(d, opt, false);
  EXPECT_EQ(d.verdict.cause, "none");
  EXPECT_TRUE(d.verdict.alternatives.empty());
}
