// The config reader (tools/config: config.cpp, model_config.cpp, yaml_reader.cpp) on small
// hand-written YAML files whose values are known, and its errors on bad ones: each names the file,
// the dotted key, what was expected and what was found.
#include <gtest/gtest.h>

#include <filesystem>

#include <cmath>

#include "config.hpp"
#include "gaitid/test/expect_error.hpp"
#include "gaitid/test/temp_dir.hpp"

using namespace gaitid;
using gaitid::config::Config;
using gaitid::config::ConfigError;
using gaitid::config::load_config;
using gaitid::test::TempDir;

namespace {
const char* kFull = R"(trial:
  file: trial.csv
model:
  free: [pelvis_tx, pelvis_ty, ankle_*]
  law: hunt_crossley
  contact:
    heel: {cN: 1.5e6, e: 0.35, mu_st: 0.6, v_impact_min: 0.02}
    forefoot: {cN: 2.5e6}
  metatarsal: {k: 310, c: 0.5}
  afo: {worn: true, k: 42, theta0: 0.05}
  alpha: 0.9
  moment_delay: 0.015
  ground_offset: -0.002
  midfoot: {cN: 3.0e5, radius: 0.012}
  output_dt: 0.005
  end_trim: 0.03
  initial_window: 0.05
  integrator: {rtol: 1.0e-6, atol: 1.0e-5, max_steps: 1000}
parameters:
  afo.k: {initial: 20, lower: 1, upper: 300}
  alpha: {lower: 0.4, upper: 1.2}
  contact.heel.e: {initial: 0.4, lower: 0.1, upper: 0.9}
  metatarsal.k: {fixed: true}
  initial.ankle@0: {initial: 0, lower: -0.05, upper: 0.05}
search: {global: lhs, local: lm, starts: 6, max_evals: 300, seed: 7, threads: 1}
objective: {failure_penalty_deg: 30, grf_y: {sigma_bw: 0.12}, grf_x: {use: false, sigma_bw: 0.04}, weighting: likelihood}
report: {profile_max_free: 2, profile_inner_evals: 12, uncertainty: ar1}
diagnose: {candidates: [moment_delay, afo_damping], min_delta_bic: 8, heldout: [1]}
synthetic:
  noise_deg: 0.25
  seed: 5
  truth: {afo.k: 50, alpha: 0.85}
  pattern: {period: 1.2, consistent: true}
)";

Config load(const TempDir& dir, const std::string& text, const std::vector<std::string>& overrides = {}) {
  return load_config(dir.write("c.yaml", text), overrides);
}
}  // namespace

TEST(Config, EveryValueOfAHandWrittenConfigIsRead) {
  TempDir dir;
  const Config c = load(dir, kFull);
  const auto& m = c.model;
  EXPECT_EQ(m.free_coordinates, (std::vector<std::string>{"pelvis_tx", "pelvis_ty", "ankle_*"}));
  EXPECT_EQ(m.heel.law, core::ContactLaw::HuntCrossley);
  EXPECT_EQ(m.forefoot.law, core::ContactLaw::HuntCrossley);
  EXPECT_EQ(m.heel.cN, 1.5e6);
  EXPECT_EQ(m.heel.e, 0.35);
  EXPECT_EQ(m.heel.mu_st, 0.6);
  EXPECT_EQ(m.heel.v_impact_min, 0.02);
  EXPECT_EQ(m.forefoot.cN, 2.5e6);
  EXPECT_EQ(m.metatarsal_k, 310);
  EXPECT_EQ(m.metatarsal_c, 0.5);
  EXPECT_TRUE(m.afo);
  EXPECT_EQ(m.afo_k, 42);
  EXPECT_EQ(m.afo_theta0, 0.05);
  EXPECT_EQ(m.alpha, 0.9);
  EXPECT_EQ(m.moment_delay, 0.015);
  EXPECT_EQ(m.ground_offset, -0.002);
  EXPECT_TRUE(m.midfoot) << "model.midfoot puts the midfoot sphere on";
  EXPECT_EQ(m.midfoot_cN, 3.0e5);
  EXPECT_EQ(m.midfoot_radius, 0.012);
  EXPECT_EQ(m.output_dt, 0.005);
  EXPECT_EQ(m.end_trim, 0.03);
  EXPECT_EQ(m.initial_window, 0.05);
  EXPECT_EQ(m.integrator.rtol, 1e-6);
  EXPECT_EQ(m.integrator.atol, 1e-5);
  EXPECT_EQ(m.integrator.max_steps, 1000);

  ASSERT_EQ(c.parameters.size(), 5u);
  EXPECT_EQ(c.parameters[0].name, "afo.k");
  EXPECT_TRUE(c.parameters[0].log_scale) << "a stiffness takes the registry's log transform when the config does not say";
  EXPECT_EQ(c.parameters[1].name, "alpha");
  EXPECT_EQ(c.parameters[1].initial, 0.9) << "no initial: the model's value";
  EXPECT_FALSE(c.parameters[1].log_scale);
  EXPECT_TRUE(c.parameters[3].fixed);
  EXPECT_EQ(c.parameters[3].initial, 310);
  EXPECT_EQ(c.parameters[3].lower, 310);
  EXPECT_FALSE(c.parameters[3].log_scale) << "a fixed parameter needs no transform";
  EXPECT_EQ(c.parameters[4].name, "initial.ankle@0");

  EXPECT_EQ(c.search.global, "lhs");
  EXPECT_EQ(c.search.local, "lm");
  EXPECT_EQ(c.search.starts, 6);
  EXPECT_EQ(c.search.max_evals, 300);
  EXPECT_EQ(c.search.seed, 7u);
  EXPECT_EQ(c.search.threads, 1);
  EXPECT_EQ(c.objective.failure_penalty_deg, 30);
  EXPECT_TRUE(c.objective.ankle.use);
  EXPECT_EQ(c.objective.ankle.sigma, 1.0);
  EXPECT_TRUE(c.objective.grf_y.use);
  EXPECT_EQ(c.objective.grf_y.sigma, 0.12);
  EXPECT_FALSE(c.objective.grf_x.use);
  EXPECT_EQ(c.objective.grf_x.sigma, 0.04);
  EXPECT_EQ(c.objective.weighting, "likelihood");
  EXPECT_EQ(c.report.uncertainty, "ar1");
  EXPECT_EQ(c.report.profile_max_free, 2);
  EXPECT_EQ(c.report.profile_inner_evals, 12);
  EXPECT_EQ(c.diagnose.candidates, (std::vector<std::string>{"moment_delay", "afo_damping"}));
  EXPECT_EQ(c.diagnose.min_delta_bic, 8);
  EXPECT_EQ(c.diagnose_heldout, std::vector<int>{1});
  EXPECT_EQ(c.noise_deg, 0.25);
  EXPECT_EQ(c.synthetic_seed, 5u);
  ASSERT_EQ(c.truth.size(), 2u);
  EXPECT_EQ(c.truth[0].first, "afo.k");
  EXPECT_EQ(c.truth[0].second, 50);
  EXPECT_EQ(c.pattern.period, 1.2);
  EXPECT_TRUE(c.pattern.consistent);
  EXPECT_EQ(c.trial_files, std::vector<std::string>{dir.file("trial.csv")}) << "relative to the config's folder";
  EXPECT_TRUE(c.deprecations.empty());
}

TEST(Config, OverridesSetDottedKeysAndKeepParameterNamesWhole) {
  TempDir dir;
  const Config c = load(dir, kFull,
                        {"model.alpha=0.7", "parameters.afo.k.upper=200", "synthetic.truth.afo.k=80", "search.starts=3",
                         "model.contact.heel.cN=9e5"});
  EXPECT_EQ(c.model.alpha, 0.7);
  EXPECT_EQ(c.parameters[0].upper, 200);
  EXPECT_EQ(c.truth[0].second, 80);
  EXPECT_EQ(c.search.starts, 3);
  EXPECT_EQ(c.model.heel.cN, 9e5);
}

TEST(Config, DeprecatedExtensionSpellingIsReadInItsDisplayUnitAndSaysWhatToWrite) {
  TempDir dir;
  const Config c = load(dir, "extensions:\n  moment_delay: {delay_ms: 20}\n  afo_neutral_angle: {theta0_deg: 5}\n"
                             "  midfoot_contact: {cN: 1.0e6, radius_mm: 12}\n");
  EXPECT_DOUBLE_EQ(c.model.moment_delay, 0.020);
  EXPECT_DOUBLE_EQ(c.model.afo_theta0, 5.0 * M_PI / 180.0);
  EXPECT_TRUE(c.model.afo) << "the extension switches the AFO on, as it did";
  EXPECT_TRUE(c.model.midfoot);
  EXPECT_DOUBLE_EQ(c.model.midfoot_radius, 0.012);
  EXPECT_EQ(c.model.midfoot_cN, 1.0e6);
  ASSERT_EQ(c.deprecations.size(), 4u);
  EXPECT_NE(c.deprecations[0].find("extensions.moment_delay.delay_ms is deprecated"), std::string::npos) << c.deprecations[0];
  EXPECT_NE(c.deprecations[0].find("write model.moment_delay: 0.02 (s)"), std::string::npos) << c.deprecations[0];
  EXPECT_NE(c.deprecations[1].find("write model.afo.theta0: 0.08726646259971"), std::string::npos) << c.deprecations[1];
  EXPECT_NE(c.deprecations[2].find("write model.midfoot.radius: 0.012 (m)"), std::string::npos) << c.deprecations[2];
  // The one spelling gives the same model.
  const Config d = load(dir, "model:\n  moment_delay: 0.02\n");
  EXPECT_EQ(d.model.moment_delay, c.model.moment_delay);
  EXPECT_ERROR_WITH(load(dir, "model: {moment_delay: 0.02}\nextensions: {moment_delay: {delay_ms: 20}}\n"), ConfigError,
                    "c.yaml: extensions.moment_delay.delay_ms: sets moment_delay", "keep model.moment_delay");
}

TEST(Config, TheBodyCarryingModelKeys) {
  TempDir dir;
  const Config c = load(dir, "model:\n  other_foot: measured\n  initial_height: stance_contact\n"
                             "  contact: {heel: {friction: regularized, v_t: 0.02, mu_v: 0.1}, forefoot: {friction: stick_slip}}\n");
  EXPECT_EQ(c.model.other_foot, "measured");
  EXPECT_EQ(c.model.initial_height, "stance_contact");
  EXPECT_EQ(c.model.heel.friction, gaitid::core::FrictionLaw::Regularized);
  EXPECT_EQ(c.model.forefoot.friction, gaitid::core::FrictionLaw::StickSlip);
  EXPECT_EQ(c.model.heel.v_t, 0.02);
  EXPECT_EQ(c.model.heel.mu_v, 0.1);
  const Config d = load(dir, "model: {free: [ankle_r]}\n");
  EXPECT_EQ(d.model.other_foot, "contact") << "the default keeps the other foot's spheres";
  EXPECT_EQ(d.model.initial_height, "measured");
  EXPECT_EQ(d.model.heel.friction, gaitid::core::FrictionLaw::StickSlip);
}

TEST(Config, TheDiagnosisThresholdAndRoundsKeys) {
  TempDir dir;
  const Config c = load(dir, "diagnose: {threshold: bootstrap, bootstrap: {trials: 50, seed: 3, false_alarm: 0.1}, rounds: 2}\n");
  EXPECT_EQ(c.diagnose.bootstrap_trials, 50);
  EXPECT_EQ(c.diagnose.bootstrap_seed, 3u);
  EXPECT_EQ(c.diagnose.false_alarm, 0.1);
  EXPECT_EQ(c.diagnose.max_rounds, 2);
  EXPECT_EQ(load(dir, "diagnose: {threshold: bootstrap}\n").diagnose.bootstrap_trials, 400) << "the documented default";
  const Config d = load(dir, "diagnose: {bootstrap: {trials: 50}}\n");
  EXPECT_EQ(d.diagnose.bootstrap_trials, 0) << "the fixed rule stays the default";
  EXPECT_EQ(d.diagnose.max_rounds, 1);
  EXPECT_ERROR_WITH(load(dir, "diagnose: {threshold: bayes}\n"), ConfigError, "diagnose.threshold: expected bic or bootstrap, found 'bayes'");
  EXPECT_ERROR_WITH(load(dir, "diagnose: {uncertainty: robust}\n"), ConfigError, "diagnose.uncertainty: expected auto, white or ar1, found 'robust'");
  EXPECT_EQ(load(dir, "diagnose: {stride_check: off}\n").diagnose.stride_check, "off");
  EXPECT_EQ(d.diagnose.stride_check, "auto") << "the documented default";
  EXPECT_ERROR_WITH(load(dir, "diagnose: {stride_check: yes}\n"), ConfigError, "diagnose.stride_check: expected auto, on or off, found 'yes'");
  EXPECT_ERROR_WITH(load(dir, "diagnose: {threshold: bootstrap, bootstrap: {trials: 5}}\n"), ConfigError,
                    "diagnose.bootstrap.trials: expected at least 20");
  EXPECT_ERROR_WITH(load(dir, "diagnose: {bootstrap: {false_alarm: 1.5}}\n"), ConfigError, "diagnose.bootstrap.false_alarm");
  EXPECT_ERROR_WITH(load(dir, "diagnose: {rounds: 0}\n"), ConfigError, "diagnose.rounds: expected a whole number in [1, 100], found 0");
}

TEST(Config, BadInputNamesFileKeyExpectedAndFound) {
  TempDir dir;
  const std::string f = dir.file("c.yaml");
  EXPECT_ERROR_WITH(load(dir, "serch: {starts: 3}\n"), ConfigError, f + ": serch: unknown key (did you mean 'search'?)");
  EXPECT_ERROR_WITH(load(dir, "search: {startz: 3}\n"), ConfigError, "search.startz: unknown key (did you mean 'search.starts'?)");
  EXPECT_ERROR_WITH(load(dir, "model: {afo: {theta: 0.1}}\n"), ConfigError, "model.afo.theta: unknown key (did you mean 'model.afo.theta0'?)");
  EXPECT_ERROR_WITH(load(dir, "model: {contact: {heel: {cN: stiff}}}\n"), ConfigError,
                    "model.contact.heel.cN: expected a number, found 'stiff'");
  EXPECT_ERROR_WITH(load(dir, "model: {afo: {worn: perhaps}}\n"), ConfigError, "model.afo.worn: expected true or false, found 'perhaps'");
  EXPECT_ERROR_WITH(load(dir, "model: {midfoot: true}\n"), ConfigError, "model.midfoot: expected {cN: N/m^n, radius: m}");
  EXPECT_ERROR_WITH(load(dir, "model: {law: hertz}\n"), ConfigError, "model.law: expected source, hunt_crossley", "found 'hertz'");
  EXPECT_ERROR_WITH(load(dir, "model: {output_dt: 0}\n"), ConfigError, "model.output_dt: expected a number > 0, found 0");
  EXPECT_ERROR_WITH(load(dir, "parameters: {afo.kk: {initial: 1}}\n"), ConfigError,
                    "parameters.afo.kk: unknown parameter (did you mean 'afo.k'?)");
  EXPECT_ERROR_WITH(load(dir, "parameters: {alpha: {initial: 1, lower: 0.5}}\n"), ConfigError,
                    "parameters.alpha: a free parameter needs lower and upper");
  EXPECT_ERROR_WITH(load(dir, "parameters: {afo.k: {initial: 1, lower: 0, upper: 300}}\n"), ConfigError,
                    "parameters.afo.k: log scale needs a lower bound > 0");
  EXPECT_ERROR_WITH(load(dir, "search: {local: newton}\n"), ConfigError, "search.local: expected bobyqa, sbplx, neldermead or lm, found 'newton'");
  EXPECT_ERROR_WITH(load(dir, "diagnose: {candidates: [moment_dealy]}\n"), ConfigError, "diagnose.candidates",
                    "did you mean 'moment_delay'?");
  EXPECT_ERROR_WITH(load(dir, "synthetic: {truth: {afo.kk: 50}}\n"), ConfigError, "synthetic.truth.afo.kk: unknown parameter");
  EXPECT_ERROR_WITH(load(dir, "model: {other_foot: measurd}\n"), ConfigError, "model.other_foot: expected contact or measured, found 'measurd'");
  EXPECT_ERROR_WITH(load(dir, "model: {initial_height: floor}\n"), ConfigError, "model.initial_height: expected measured or stance_contact");
  EXPECT_ERROR_WITH(load(dir, "model: {contact: {heel: {friction: coulomb}}}\n"), ConfigError,
                    "model.contact.heel.friction: expected stick_slip or regularized, found 'coulomb'");
  EXPECT_ERROR_WITH(load(dir, "objective: {grf_weight: 0.01}\n"), ConfigError, "objective.grf_weight: replaced by objective.grf_y");
  EXPECT_ERROR_WITH(load(dir, "objective: {grf_y: {sigma_bw: 0}}\n"), ConfigError, "objective.grf_y.sigma_bw: expected a number > 0");
  EXPECT_ERROR_WITH(load(dir, "objective: {weighting: ml}\n"), ConfigError, "objective.weighting: expected fixed or likelihood, found 'ml'");
  EXPECT_ERROR_WITH(load(dir, "report: {uncertainty: bootstrap}\n"), ConfigError, "report.uncertainty: expected auto, white, ar1, newey_west or stride_jackknife");
  EXPECT_ERROR_WITH(load(dir, "model: [1, 2\n"), ConfigError, f + ": line ", "not valid YAML");
  EXPECT_ERROR_WITH(load_config(dir.file("none.yaml"), {}), ConfigError, "none.yaml: config file does not exist");
  EXPECT_ERROR_WITH(load(dir, "search: {starts: 3}\n", {"search.starts"}), ConfigError, "--set search.starts: expected dotted.key=value");
}

// Issue 18: ranges from the specification (physical values, whole-number budgets, 32-bit seeds), each
// message with the file, the key, the range and what was found, and --set named when it gave the value.
TEST(Config, ValuesOutsideTheirRangeAreErrorsBeforeAnySimulation) {
  TempDir dir;
  const std::string f = dir.file("c.yaml");
  EXPECT_ERROR_WITH(load(dir, "model: {contact: {heel: {e: 1.5}}}\n"), ConfigError, f + ": model.contact.heel.e: expected a number in (0, 1], found 1.5");
  EXPECT_ERROR_WITH(load(dir, "model: {contact: {heel: {cN: .nan}}}\n"), ConfigError, "model.contact.heel.cN: expected a number > 0, found nan");
  EXPECT_ERROR_WITH(load(dir, "model: {integrator: {max_steps: 1.0e308}}\n"), ConfigError, "model.integrator.max_steps: expected a whole number in [100,",
                    "found 1e+308");
  EXPECT_ERROR_WITH(load(dir, "model: {free: ankle_r}\n"), ConfigError, "model.free: expected a list of coordinate names", "'ankle_r'");
  EXPECT_ERROR_WITH(load(dir, "model: {free: [ankle_l]}\n"), ConfigError, "model.free: expected a list with the stance ankle", "found [ankle_l]");
  EXPECT_ERROR_WITH(load(dir, "search: {starts: 1.0e308}\n"), ConfigError, "search.starts: expected a whole number in [1, 100000000], found 1e+308");
  EXPECT_ERROR_WITH(load(dir, "search: {starts: .nan}\n"), ConfigError, "search.starts: expected a whole number", "found nan");
  EXPECT_ERROR_WITH(load(dir, "search: {max_evals: -5}\n"), ConfigError, "search.max_evals: expected a whole number in [1,", "found -5");
  EXPECT_ERROR_WITH(load(dir, "search: {seed: -1}\n"), ConfigError, "search.seed: expected a whole number in [0, 4294967295], found -1");
  EXPECT_ERROR_WITH(load(dir, "search: {threads: 10000}\n"), ConfigError, "search.threads: expected a whole number in [0, 1024], found 10000");
  EXPECT_ERROR_WITH(load(dir, "parameters: {alpha: {initial: 0.5, lower: -1, upper: 1}}\n"), ConfigError,
                    "parameters.alpha.lower: expected a number >= 0", "found -1");
  EXPECT_ERROR_WITH(load(dir, "synthetic: {pattern: {rate: 1.0e9}}\n"), ConfigError, "synthetic.pattern.rate: expected a number in (0, 100000], found 1000000000");
  EXPECT_ERROR_WITH(load(dir, "model: {alpha: 1}\n", {"model.contact.heel.e=1.5"}), ConfigError, "model.contact.heel.e", "found 1.5",
                    "(from --set model.contact.heel.e=...)");
  EXPECT_ERROR_WITH(load(dir, "model: {alpha: 1}\n", {"model.alpha=[1,"}), ConfigError, "--set model.alpha=[1,: expected a YAML value");
  std::filesystem::create_directories(dir.file("folder.yaml"));
  EXPECT_ERROR_WITH(load_config(dir.file("folder.yaml"), {}), ConfigError, "folder.yaml: expected a YAML config file, found a directory");
}
