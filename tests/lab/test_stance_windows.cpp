// Stance windows and the trials cut from them (tools/lab stance_windows), on hand-made windows and a
// hand-made trial with known samples.
#include <gtest/gtest.h>

#include <cmath>

#include "gaitid/lab/stance_windows.hpp"
#include "gaitid/test/expect_error.hpp"

using namespace gaitid;
using namespace gaitid::lab;

namespace {
identify::Trial recording() {
  identify::Trial t;
  t.name = "walk";
  for (int i = 0; i <= 200; ++i) t.time.push_back(0.01 * i);
  for (const char* c : core::gait::kCoordinateNames) t.coordinates[c].assign(t.time.size(), 0.0);
  for (double x : t.time) t.ankle_moment["r"].push_back(-10 * x);
  t.grf_y["r"].assign(t.time.size(), 500.0);
  return t;
}
TrialSpec spec() {
  TrialSpec s;
  s.config_path = "c.yaml";
  s.stance_side = "r";
  return s;
}
}  // namespace

TEST(StanceWindows, OnlyCompleteWindowsCount) {
  std::vector<io::StanceWindow> w(3);
  w[0].start = 0.0, w[0].end = 0.4, w[0].starts_in_contact = true;
  w[1].start = 1.1, w[1].end = 1.5;
  w[2].start = 2.1, w[2].end = 2.3, w[2].ends_in_contact = true;
  EXPECT_EQ(complete_windows(w), (Windows{{1.1, 1.5}}));
}

TEST(StanceWindows, StridesAndWindowSelect) {
  const Windows all{{0.1, 0.5}, {1.1, 1.5}};
  TrialSpec s = spec();
  s.strides = {1};
  EXPECT_EQ(select_windows(SpecContext{"c.yaml"}, s, all, "grf.mot"), (Windows{{1.1, 1.5}}));
  s.strides = {2};
  EXPECT_ERROR_WITH(select_windows(SpecContext{"c.yaml"}, s, all, "grf.mot"), std::runtime_error,
                    "c.yaml: trial.strides: stride 2 does not exist: grf.mot has 2 complete right stance windows (0..1): "
                    "[0.100, 0.500], [1.100, 1.500]");
  s.has_window = true;
  s.window = {1.0, 1.2};
  EXPECT_EQ(select_windows(SpecContext{"c.yaml"}, s, all, "grf.mot"), (Windows{{1.1, 1.5}})) << "the first heel strike inside";
  s.window = {0.6, 0.9};
  EXPECT_ERROR_WITH(select_windows(SpecContext{"c.yaml"}, s, all, "grf.mot"), std::runtime_error,
                    "trial.window: no heel strike of the right foot in [0.600, 0.900] s");
}

TEST(StanceWindows, CutKeepsThePadAndSnapsTheWindow) {
  const identify::Trial full = recording();
  TrialSpec s = spec();
  s.pad_s = 0.2;
  s.strides = {0};
  const auto one = cut_windows(SpecContext{"c.yaml"}, s, full, {{1.1, 1.5}});
  ASSERT_EQ(one.size(), 1u);
  const identify::Trial& t = one[0];
  EXPECT_EQ(t.name, "walk") << "one stride keeps the name";
  EXPECT_NEAR(t.time.front(), 0.9, 1e-12);
  EXPECT_NEAR(t.time.back(), 1.7, 1e-12);
  EXPECT_EQ(t.time.size(), 81u);
  EXPECT_EQ(t.stance_start, 1.1);
  EXPECT_EQ(t.stance_end, 1.5);
  EXPECT_NEAR(t.ankle_moment.at("r").front(), -9.0, 1e-12) << "every series cut alike";
  // Several strides: one trial each, named by stride; pad_s < 0 keeps the whole recording.
  s.strides = {0, 3};
  s.pad_s = -1;
  const auto two = cut_windows(SpecContext{"c.yaml"}, s, full, {{0.2, 0.6}, {1.1, 1.5}});
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].name, "walk_stride0");
  EXPECT_EQ(two[1].name, "walk_stride3");
  EXPECT_EQ(two[1].time.size(), full.time.size());
  // crop: [a, b] with 1e-9 s of slack.
  EXPECT_EQ(crop(full, 0.5, 0.53).time.size(), 4u);
}
