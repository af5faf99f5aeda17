// The trial section's reader (tools/config/trial_config.cpp): YAML -> lab::TrialSpec, the format's
// defaults first and the config's keys on top, on hand-written sections; and its errors.
#include <gtest/gtest.h>

#include <cmath>

#include "gaitid/io/data_dir.hpp"
#include "gaitid/test/expect_error.hpp"
#include "trial_config.hpp"

using namespace gaitid;
using gaitid::config::parse_trial_spec;

namespace {
constexpr double kDeg = M_PI / 180.0;
const char* kOpenSim = R"(format: opensim
name: walk
files: {coordinates: ik.mot, moments: id.sto, grf: grf.mot, model: "${data}/m.osim"}
subject: {mass: 70, height: 1.75}
)";
lab::TrialSpec parse(const std::string& yaml) { return parse_trial_spec(YAML::Load(yaml), "dir/c.yaml", "dir"); }
}  // namespace

TEST(TrialConfig, FormatDefaultsThenTheConfigsKeys) {
  const lab::TrialSpec s = parse(std::string(kOpenSim) + R"(strides: [1, 2]
pad_s: all
belt_speed: -1.2
floor_y: -0.0075
columns:
  hip_r: {column: hip_flex, sign: -1, offset_deg: 10}
  mtp_r: {constant: 5}
  pelvis_tx: {column: px, unit: mm}
)");
  EXPECT_EQ(s.format, "opensim");
  EXPECT_EQ(s.name, "walk");
  EXPECT_EQ(s.files.at("coordinates"), "dir/ik.mot") << "relative to the config's folder";
  EXPECT_EQ(s.files.at("model"), io::data_dir() + "/m.osim") << "${data} is the data folder";
  EXPECT_EQ(s.mass, 70);
  EXPECT_EQ(s.height, 1.75);
  EXPECT_EQ(s.strides, (std::vector<int>{1, 2}));
  EXPECT_LT(s.pad_s, 0) << "all: the whole recording";
  EXPECT_EQ(s.belt_mode, "value");
  EXPECT_EQ(s.belt_value, -1.2);
  EXPECT_EQ(s.marker_events.belt_speed, -1.2) << "marker events use the given belt speed";
  EXPECT_EQ(s.floor_y, -0.0075);
  // opensim's defaults (the pelvis origin; knee - = flexion as the model's) ...
  EXPECT_EQ(s.pelvis_reference, "origin");
  EXPECT_EQ(s.columns.at("knee_r").column, "knee_angle_r");
  EXPECT_EQ(s.moments.at("r").column, "ankle_angle_r_moment");
  EXPECT_EQ(s.grf.at("l").column, "1_ground_force_vy");
  EXPECT_EQ(s.markers.at("heel_r"), "R.Heel");
  // ... and the config's columns on top, in SI.
  const lab::ColumnMap& hip = s.columns.at("hip_r");
  EXPECT_EQ(hip.column, "hip_flex");
  EXPECT_EQ(hip.sign, -1);
  EXPECT_DOUBLE_EQ(hip.offset, 10 * kDeg);
  EXPECT_TRUE(s.columns.at("mtp_r").constant);
  EXPECT_DOUBLE_EQ(s.columns.at("mtp_r").value, 5 * kDeg) << "a constant angle is in degrees unless unit: rad";
  EXPECT_EQ(s.columns.at("pelvis_tx").unit, "mm");
}

TEST(TrialConfig, Moore2015AndGatk2dDefaults) {
  const lab::TrialSpec m = parse("format: moore2015\nfiles: {data: d.csv, events: e.csv}\nsubject: {mass: 80, height: 1.8}\n");
  EXPECT_EQ(m.pelvis_reference, "com");
  EXPECT_EQ(m.belt_mode, "column");
  EXPECT_EQ(m.columns.at("ankle_r").sign, -1);
  EXPECT_DOUBLE_EQ(m.columns.at("ankle_r").offset, -90 * kDeg) << "Moore's ankle: -(value) - 90 deg";
  EXPECT_TRUE(m.columns.at("pelvis_rot").constant);
  const lab::TrialSpec g = parse("format: gatk2d\nfiles: {data: raw.txt}\nsubject: {mass: 67.2}\n");
  EXPECT_TRUE(g.columns.at("hip_r").from_markers);
  EXPECT_TRUE(g.moments.at("r").from_inverse_dynamics);
  EXPECT_EQ(g.height, -1) << "gatk2d estimates the height from the leg markers";
  const lab::TrialSpec c = parse("file: t.csv\n");
  EXPECT_EQ(c.format, "gaitid_csv");
  EXPECT_EQ(c.csv_files, std::vector<std::string>{"dir/t.csv"});
}

TEST(TrialConfig, BadSectionsNameTheKey) {
  using gaitid::config::ConfigError;
  EXPECT_ERROR_WITH(parse("format: opensym\n"), std::runtime_error,
                    "dir/c.yaml: trial.format: expected gaitid_csv, opensim, moore2015, gatk2d or c3d, found 'opensym' (did you mean 'opensim'?)");
  EXPECT_ERROR_WITH(parse("format: opensim\nfiles: {coordinate: a}\n"), std::runtime_error,
                    "trial.files.coordinate: unknown key (did you mean 'trial.files.coordinates'?)");
  EXPECT_ERROR_WITH(parse(std::string(kOpenSim) + "columns: {hip_r: {column: h, sign: 2}}\n"), std::runtime_error,
                    "trial.columns.hip_r.sign: expected 1 or -1, found 2");
  EXPECT_ERROR_WITH(parse(std::string(kOpenSim) + "columns: {hip_r: {column: h, unit: furlong}}\n"), std::runtime_error,
                    "trial.columns.hip_r.unit: expected deg, rad, found 'furlong'");
  EXPECT_ERROR_WITH(parse(std::string(kOpenSim) + "columns: {pelvis_tx: {column: p, offset_deg: 1}}\n"), std::runtime_error,
                    "trial.columns.pelvis_tx.offset_deg: only angles take offset_deg");
  EXPECT_ERROR_WITH(parse(std::string(kOpenSim) + "stance: 0\nstrides: [1]\n"), std::runtime_error,
                    "trial.stance: give stance: N or strides: [...], not both");
  EXPECT_ERROR_WITH(parse(std::string(kOpenSim) + "pelvis_tilt: double_support\n"), std::runtime_error,
                    "trial.pelvis_tilt: double_support is for formats without a measured pelvis angle (moore2015)");
  EXPECT_ERROR_WITH(parse("file: t.csv\nsubject: {mass: 70}\n"), std::runtime_error, "trial.subject: only for lab formats");
  EXPECT_ERROR_WITH(parse("format: moore2015\nfiles: {data: d.csv, events: e.csv}\nsubject: {mass: 80, height: 1.8}\nevents: markers\n"),
                    std::runtime_error, "trial.events: markers: moore2015 has no foot markers");
  EXPECT_ERROR_WITH(parse("format: gatk2d\nfiles: {data: raw.txt}\nsubject: {mass: 67.2}\nstance_side: l\nmoments: {l: {from: inverse_dynamics}}\n"), std::runtime_error,
                    "trial.stance_side: gatk2d holds the right leg only: expected r");
  EXPECT_ERROR_WITH(parse("format: opensim\nfiles: {coordinates: a}\nsubject: {mass: 70, height: 17.5}\n"), std::runtime_error,
                    "trial.subject.height: expected a height in metres (0.5-2.6), found 17.5");
}
