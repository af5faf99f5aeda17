// The parameter table (identify/parameter_registry.hpp) against a hand-written map of names to
// ModelOptions fields, the source study's Tab. 4.2/4.3 (../shared/reference/NOTES.md) and the
// diagnosis catalogue's documented entries (README).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <limits>
#include <set>
#include <vector>

#include "gaitid/identify/parameter_registry.hpp"
#include "gaitid/identify/parameters.hpp"
#include "gaitid/identify/report.hpp"

using namespace gaitid::identify;

namespace {
/// Each parameter's field, written out by hand (not from the table).
const std::map<std::string, std::function<double(const ModelOptions&)>>& by_hand() {
  static const std::map<std::string, std::function<double(const ModelOptions&)>> m = {
      {"contact.heel.cN", [](const ModelOptions& o) { return o.heel.cN; }},
      {"contact.heel.n", [](const ModelOptions& o) { return o.heel.n; }},
      {"contact.heel.e", [](const ModelOptions& o) { return o.heel.e; }},
      {"contact.heel.cT", [](const ModelOptions& o) { return o.heel.cT; }},
      {"contact.heel.nT", [](const ModelOptions& o) { return o.heel.nT; }},
      {"contact.heel.eT", [](const ModelOptions& o) { return o.heel.eT; }},
      {"contact.heel.mu_st", [](const ModelOptions& o) { return o.heel.mu_st; }},
      {"contact.heel.mu_sl", [](const ModelOptions& o) { return o.heel.mu_sl; }},
      {"contact.heel.v_t", [](const ModelOptions& o) { return o.heel.v_t; }},
      {"contact.heel.mu_v", [](const ModelOptions& o) { return o.heel.mu_v; }},
      {"contact.forefoot.cN", [](const ModelOptions& o) { return o.forefoot.cN; }},
      {"contact.forefoot.n", [](const ModelOptions& o) { return o.forefoot.n; }},
      {"contact.forefoot.e", [](const ModelOptions& o) { return o.forefoot.e; }},
      {"contact.forefoot.cT", [](const ModelOptions& o) { return o.forefoot.cT; }},
      {"contact.forefoot.nT", [](const ModelOptions& o) { return o.forefoot.nT; }},
      {"contact.forefoot.eT", [](const ModelOptions& o) { return o.forefoot.eT; }},
      {"contact.forefoot.mu_st", [](const ModelOptions& o) { return o.forefoot.mu_st; }},
      {"contact.forefoot.mu_sl", [](const ModelOptions& o) { return o.forefoot.mu_sl; }},
      {"contact.forefoot.v_t", [](const ModelOptions& o) { return o.forefoot.v_t; }},
      {"contact.forefoot.mu_v", [](const ModelOptions& o) { return o.forefoot.mu_v; }},
      {"afo.k", [](const ModelOptions& o) { return o.afo_k; }},
      {"afo.c", [](const ModelOptions& o) { return o.afo_c; }},
      {"afo.theta0", [](const ModelOptions& o) { return o.afo_theta0; }},
      {"afo.k_pf", [](const ModelOptions& o) { return o.afo_k_pf; }},
      {"metatarsal.k", [](const ModelOptions& o) { return o.metatarsal_k; }},
      {"metatarsal.c", [](const ModelOptions& o) { return o.metatarsal_c; }},
      {"midfoot.cN", [](const ModelOptions& o) { return o.midfoot_cN; }},
      {"midfoot.radius", [](const ModelOptions& o) { return o.midfoot_radius; }},
      {"moment_delay", [](const ModelOptions& o) { return o.moment_delay; }},
      {"ground_offset", [](const ModelOptions& o) { return o.ground_offset; }},
      {"activation_tau", [](const ModelOptions& o) { return o.activation_tau; }},
      {"contact.heel.pad_n", [](const ModelOptions& o) { return o.heel_pad_n; }},
      {"foot.heel_drop", [](const ModelOptions& o) { return o.foot_heel_drop; }},
      {"alpha", [](const ModelOptions& o) { return o.alpha; }},
      {"initial.ankle", [](const ModelOptions& o) { return o.initial_ankle_offset; }},
      {"initial.ankle_velocity", [](const ModelOptions& o) { return o.initial_ankle_velocity_offset; }},
      {"foot.heel.dx", [](const ModelOptions& o) { return o.foot_heel_dx; }},
      {"foot.metatarsal.dx", [](const ModelOptions& o) { return o.foot_metatarsal_dx; }},
      {"foot.toe.dlength", [](const ModelOptions& o) { return o.foot_toe_dlength; }},
      {"segment.thigh.dlength", [](const ModelOptions& o) { return o.thigh_dlength; }},
      {"segment.shank.dlength", [](const ModelOptions& o) { return o.shank_dlength; }},
      // core::gait coordinate indices: pelvis_rot 2, lumbar 3, hip_r 4, knee_r 5, hip_l 8, knee_l 9.
      {"kinematics.pelvis_rot.c0", [](const ModelOptions& o) { return o.kinematic_correction[2][0]; }},
      {"kinematics.pelvis_rot.c1", [](const ModelOptions& o) { return o.kinematic_correction[2][1]; }},
      {"kinematics.pelvis_rot.c2", [](const ModelOptions& o) { return o.kinematic_correction[2][2]; }},
      {"kinematics.lumbar.c0", [](const ModelOptions& o) { return o.kinematic_correction[3][0]; }},
      {"kinematics.lumbar.c1", [](const ModelOptions& o) { return o.kinematic_correction[3][1]; }},
      {"kinematics.lumbar.c2", [](const ModelOptions& o) { return o.kinematic_correction[3][2]; }},
      {"kinematics.hip_r.c0", [](const ModelOptions& o) { return o.kinematic_correction[4][0]; }},
      {"kinematics.hip_r.c1", [](const ModelOptions& o) { return o.kinematic_correction[4][1]; }},
      {"kinematics.hip_r.c2", [](const ModelOptions& o) { return o.kinematic_correction[4][2]; }},
      {"kinematics.knee_r.c0", [](const ModelOptions& o) { return o.kinematic_correction[5][0]; }},
      {"kinematics.knee_r.c1", [](const ModelOptions& o) { return o.kinematic_correction[5][1]; }},
      {"kinematics.knee_r.c2", [](const ModelOptions& o) { return o.kinematic_correction[5][2]; }},
      {"kinematics.hip_l.c0", [](const ModelOptions& o) { return o.kinematic_correction[8][0]; }},
      {"kinematics.hip_l.c1", [](const ModelOptions& o) { return o.kinematic_correction[8][1]; }},
      {"kinematics.hip_l.c2", [](const ModelOptions& o) { return o.kinematic_correction[8][2]; }},
      {"kinematics.knee_l.c0", [](const ModelOptions& o) { return o.kinematic_correction[9][0]; }},
      {"kinematics.knee_l.c1", [](const ModelOptions& o) { return o.kinematic_correction[9][1]; }},
      {"kinematics.knee_l.c2", [](const ModelOptions& o) { return o.kinematic_correction[9][2]; }},
  };
  return m;
}
}  // namespace

TEST(ParameterRegistry, EachNameSetsItsOwnFieldAndNoOther) {
  ASSERT_EQ(parameter_table().size(), by_hand().size());
  for (const auto& row : parameter_table()) {
    ASSERT_TRUE(by_hand().count(row.name)) << row.name << " is in the table but not in the hand-written map";
    ModelOptions o;
    const ModelOptions before = o;
    apply_parameter(o, row.name, 1234.5);
    EXPECT_EQ(by_hand().at(row.name)(o), 1234.5) << row.name;
    EXPECT_EQ(get_parameter(o, row.name), 1234.5) << row.name;
    for (const auto& [other, read] : by_hand())
      if (other != row.name) {
        EXPECT_EQ(read(o), read(before)) << "setting " << row.name << " changed " << other;
      }
  }
}

TEST(ParameterRegistry, AfoAndMidfootParametersSwitchTheirElementOn) {
  for (const auto& row : parameter_table()) {
    ModelOptions o;
    apply_parameter(o, row.name, 0.5);
    EXPECT_EQ(o.afo, row.name.rfind("afo.", 0) == 0) << row.name;
    EXPECT_EQ(o.midfoot, row.name.rfind("midfoot.", 0) == 0) << row.name;
  }
}

TEST(ParameterRegistry, BindingAppliesLikeTheNames) {
  const std::vector<std::string> names{"afo.k", "alpha", "contact.heel.cN", "moment_delay"};
  const std::vector<double> values{42.0, 0.9, 3e5, 0.01};
  ModelOptions a, b;
  ParameterBinding(names).apply(a, values);
  for (std::size_t i = 0; i < names.size(); ++i) apply_parameter(b, names[i], values[i]);
  EXPECT_EQ(a.afo_k, b.afo_k);
  EXPECT_TRUE(a.afo);
  EXPECT_EQ(a.alpha, 0.9);
  EXPECT_EQ(a.heel.cN, 3e5);
  EXPECT_EQ(a.moment_delay, 0.01);
  EXPECT_THROW(ParameterBinding({"afo.kk"}), std::invalid_argument);
}

TEST(ParameterRegistry, KnownNamesValidationAndSuggestionsComeFromTheTable) {
  std::vector<std::string> table;
  for (const auto& r : parameter_table()) table.push_back(r.name);
  EXPECT_EQ(known_parameter_names(), table);
  EXPECT_EQ(parameter_name_error("afo.k"), "");
  EXPECT_EQ(parameter_name_error("initial.ankle@3"), "");
  EXPECT_EQ(parameter_name_error("afo.kk"), "unknown parameter (did you mean 'afo.k'?)");
  EXPECT_EQ(parameter_name_error("moment_dealy"), "unknown parameter (did you mean 'moment_delay'?)");
}

TEST(ParameterRegistry, HandTunedValuesAreTheSourceStudys) {
  // Tab. 4.2 (contact), Tab. 4.3 (metatarsal spring), and the orthosis result k 50, c 0, alpha 0.85.
  const std::map<std::string, double> source = {
      {"contact.heel.cN", 6.5e5}, {"contact.forefoot.cN", 1.0e9}, {"contact.heel.cT", 6.5e5}, {"contact.forefoot.cT", 1.0e9},
      {"contact.heel.e", 0.4},    {"contact.forefoot.e", 0.2},    {"contact.heel.eT", 0.01},  {"contact.forefoot.eT", 0.1},
      {"contact.heel.n", 1.5},    {"contact.forefoot.n", 1.5},    {"contact.heel.mu_st", 0.5}, {"contact.forefoot.mu_st", 0.9},
      {"metatarsal.k", 22.5},     {"afo.k", 50.0},                {"afo.c", 0.0},             {"alpha", 0.85}};
  for (const auto& r : parameter_table()) {
    const auto it = source.find(r.name);
    EXPECT_EQ(r.has_source_value, it != source.end()) << r.name;
    if (it != source.end()) {
      EXPECT_EQ(r.source_value, it->second) << r.name;
    }
    EXPECT_EQ(source_hand_tuned(r.name), it != source.end() ? it->second : -1.0) << r.name;
  }
  EXPECT_EQ(source_hand_tuned("contact.heel.cN@1"), 6.5e5) << "a per-trial copy has its base's value";
}

TEST(ParameterRegistry, StiffnessesDefaultToALogTransform) {
  const std::set<std::string> log{"contact.heel.cN", "contact.heel.cT", "contact.forefoot.cN", "contact.forefoot.cT",
                                  "afo.k",           "afo.k_pf",        "metatarsal.k",        "midfoot.cN"};
  for (const auto& r : parameter_table()) EXPECT_EQ(r.log_default, log.count(r.name) > 0) << r.name;
}

TEST(ParameterRegistry, TheCatalogueIsTheTablesExtensionsWithTheDocumentedKeysAndUnits) {
  // README, "Diagnosis": extension, config key, unit.
  const std::vector<std::tuple<std::string, std::string, std::string, std::string>> readme = {
      {"afo_damping", "c", "N m s/rad", "afo.c"},
      {"afo_neutral_angle", "theta0_deg", "deg", "afo.theta0"},
      {"afo_bilinear", "k_pf", "N m/rad", "afo.k_pf"},
      {"metatarsal_damping", "c", "N m s/rad", "metatarsal.c"},
      {"midfoot_contact", "cN", "N/m^n", "midfoot.cN"},
      {"moment_delay", "delay_ms", "ms", "moment_delay"},
      {"ground_offset", "offset_mm", "mm", "ground_offset"},
      {"activation_lag", "tau_ms", "ms", "activation_tau"},
      {"heel_pad_exponent", "n", "1", "contact.heel.pad_n"},
      {"heel_drop", "drop_mm", "mm", "foot.heel_drop"}};
  const auto& cat = extension_catalogue();
  ASSERT_EQ(cat.size(), readme.size());
  for (std::size_t i = 0; i < cat.size(); ++i) {
    EXPECT_EQ(cat[i].name, std::get<0>(readme[i]));
    EXPECT_EQ(cat[i].parameter.key, std::get<1>(readme[i]));
    EXPECT_EQ(cat[i].parameter.unit, std::get<2>(readme[i]));
    EXPECT_EQ(cat[i].parameter.parameter, std::get<3>(readme[i]));
    EXPECT_NE(find_parameter(cat[i].parameter.parameter), nullptr);
  }
  // Unit conversions: 20 ms is 0.02 s, 5 deg is 5 pi/180 rad, 3 mm is 0.003 m.
  ModelOptions o;
  enable_extension(o, find_extension("moment_delay"), 20.0);
  EXPECT_NEAR(o.moment_delay, 0.020, 1e-15);
  enable_extension(o, find_extension("afo_neutral_angle"), 5.0);
  EXPECT_NEAR(o.afo_theta0, 5.0 * M_PI / 180.0, 1e-15);
  EXPECT_TRUE(o.afo);
  enable_extension(o, find_extension("ground_offset"), 3.0);
  EXPECT_NEAR(o.ground_offset, 0.003, 1e-15);
  // Off values: what leaves the model unchanged.
  ModelOptions base;
  base.afo_k = 40.0;
  EXPECT_EQ(extension_off_value(find_extension("afo_bilinear"), base), 40.0) << "k_pf off = the dorsiflexion stiffness";
  EXPECT_EQ(extension_off_value(find_extension("midfoot_contact"), base), 1e3) << "the softest sphere";
  EXPECT_EQ(extension_off_value(find_extension("moment_delay"), base), 0.0);
  EXPECT_EQ(extension_off_value(find_extension("activation_lag"), base), 0.0) << "no lag";
  EXPECT_EQ(extension_off_value(find_extension("heel_pad_exponent"), base), 1.5) << "the heel's own exponent";
  EXPECT_EQ(extension_off_value(find_extension("heel_drop"), base), 0.0);
  EXPECT_FALSE(extension_enabled(base, find_extension("heel_pad_exponent")));
  enable_extension(o, find_extension("activation_lag"), 25.0);
  EXPECT_NEAR(o.activation_tau, 0.025, 1e-15);
  enable_extension(o, find_extension("heel_drop"), 4.0);
  EXPECT_NEAR(o.foot_heel_drop, 0.004, 1e-15);
  EXPECT_FALSE(extension_enabled(base, find_extension("midfoot_contact")));
  apply_parameter(base, "midfoot.radius", 0.02);
  EXPECT_TRUE(extension_enabled(base, find_extension("midfoot_contact")));
  EXPECT_THROW(find_extension("moment_dealy"), std::invalid_argument);
}

// Issue 18: the physical ranges, against the values the contact laws and the integrator can take
// (core/include/gaitid/core/model.hpp: e in (0, 1], eT in [0, 1], cN > 0, mu >= 0; CVODES: rtol in (0, 1)).
TEST(ParameterRegistry, DefaultsAreInsideTheirRanges) {
  const ModelOptions o;
  EXPECT_TRUE(model_option_problems(o, "r").empty());
  EXPECT_TRUE(model_option_problems(o, "").empty());
}

TEST(ParameterRegistry, ValuesOutsideThePhysicalRangeAreNamed) {
  struct Case {
    std::string key;
    std::function<void(ModelOptions&)> set;
    std::string expected, found;
  };
  const double nan = std::nan("");
  const std::vector<Case> cases = {
      {"model.contact.heel.e", [](ModelOptions& o) { o.heel.e = 1.5; }, "a number in (0, 1]", "1.5"},
      {"model.contact.heel.e", [](ModelOptions& o) { o.heel.e = 0.0; }, "a number in (0, 1]", "0"},
      {"model.contact.forefoot.cN", [&](ModelOptions& o) { o.forefoot.cN = nan; }, "a number > 0", "nan"},
      {"model.contact.heel.cN", [](ModelOptions& o) { o.heel.cN = -1.0; }, "a number > 0", "-1"},
      {"model.contact.heel.mu_st", [](ModelOptions& o) { o.heel.mu_st = -0.1; }, "a number >= 0", "-0.1"},
      {"model.contact.heel.eT", [](ModelOptions& o) { o.heel.eT = 2.0; }, "a number in [0, 1]", "2"},
      {"model.metatarsal.k", [](ModelOptions& o) { o.metatarsal_k = -300.0; }, "a number >= 0", "-300"},
      {"model.integrator.rtol", [](ModelOptions& o) { o.integrator.rtol = 0.0; }, "a number in (0, 1)", "0"},
      {"model.integrator.max_steps", [](ModelOptions& o) { o.integrator.max_steps = 1; }, "a whole number >= 100", "1"},
      {"model.output_dt", [](ModelOptions& o) { o.output_dt = std::numeric_limits<double>::infinity(); }, "a number in (0, 1]", "inf"},
      {"model.activation_tau", [](ModelOptions& o) { o.activation_tau = -0.01; }, "a number in [0, 0.5]", "-0.01"},
      {"model.contact.heel.pad_n", [](ModelOptions& o) { o.heel_pad_n = 0.5; }, "0 (off: contact.heel.n) or a number in [1, 3]", "0.5"},
      {"model.contact.heel.pad_n", [](ModelOptions& o) { o.heel_pad_n = 3.5; }, "a number in [0, 3]", "3.5"},
      {"model.contact.heel.pad_depth", [](ModelOptions& o) { o.heel_pad_depth = 0.0; }, "a number in (0, 0.05]", "0"},
      {"model.foot.heel_drop", [](ModelOptions& o) { o.foot_heel_drop = 0.08; }, "a number in [-0.03, 0.05]", "0.08"},
  };
  for (const auto& c : cases) {
    ModelOptions o;
    c.set(o);
    const auto p = model_option_problems(o, "r");
    ASSERT_EQ(p.size(), 1u) << c.key;
    EXPECT_EQ(p[0].key, c.key);
    EXPECT_EQ(p[0].expected, c.expected) << c.key;
    EXPECT_EQ(p[0].found, c.found) << c.key;
  }
}

TEST(ParameterRegistry, TheStanceAnkleMustBeFree) {
  ModelOptions o;
  o.free_coordinates = {"ankle_l", "mtp_r"};
  ASSERT_EQ(model_option_problems(o, "r").size(), 1u);
  EXPECT_EQ(model_option_problems(o, "r")[0].key, "model.free");
  EXPECT_TRUE(model_option_problems(o, "l").empty());  // a left stance: ankle_l moves the fit
  EXPECT_TRUE(model_option_problems(o, "").empty());   // side not known yet: either ankle
  o.free_coordinates = {};
  EXPECT_EQ(model_option_problems(o, "").size(), 1u);
  o.free_coordinates = {"ankle_*", "ankel_r"};
  ASSERT_EQ(model_option_problems(o, "r").size(), 1u);
  EXPECT_EQ(model_option_problems(o, "r")[0].found, "'ankel_r'");
}
