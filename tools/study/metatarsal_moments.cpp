// gaitid_metatarsal_moments: is a fitted metatarsal spring-damper physically plausible? (issue 13: the
// diagnosis names metatarsal_damping on subject01 at its refit bound, c = 60 N m s/rad.)
//
// Simulates every stance trial of a config with each `parameters` entry at its `initial` value (a
// diagnosis' DIR/extended.yaml holds the extended model's fitted values there) and prints, per trial,
// the stance metatarsal joint's angle and rate (central differences of the simulated angle at the
// output step), the spring's moment k theta and the damper's c theta_dot at their peaks, the work the
// damper dissipates over stance (integral of c theta_dot^2 dt) and the peak applied ankle moment, all
// from the same simulation. A damper whose moment dwarfs the spring's, or the ankle's, stands in for
// something else the model lacks. The measured metatarsal angle (the trial's mtp coordinate of the
// stance side, over the same window) gives its range and rate beside the simulated ones.
//   gaitid_metatarsal_moments CONFIG [--set key=value]... [--series]
// --series: also each output sample (t, simulated and measured metatarsal angle and rate).
// A parameter's value: --set parameters.metatarsal.c.initial=0 (the extended model without its damper).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "config.hpp"
#include "gaitid/identify/fit.hpp"
#include "gaitid/identify/forward_model.hpp"
#include "gaitid/lab/trial_formats.hpp"

using namespace gaitid;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: gaitid_metatarsal_moments CONFIG [--set key=value]...\n");
    return 2;
  }
  const std::string config_path = argv[1];
  std::vector<std::string> sets;
  bool series = false;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--series")) {
      series = true;
    } else if (!std::strcmp(argv[i], "--set") && i + 1 < argc) {
      sets.push_back(argv[++i]);
    } else {
      std::fprintf(stderr, "gaitid_metatarsal_moments: unknown argument '%s'\n", argv[i]);
      return 2;
    }
  }
  try {
    const config::Config c = config::load_config(config_path, sets);
    const identify::FitSetup setup = config::fit_setup(c, lab::load_trials(c.trial_spec));
    std::vector<std::string> names;
    std::vector<double> values;
    for (const auto& p : setup.parameters) {
      names.push_back(p.name);
      values.push_back(p.initial);
    }
    std::printf("%-28s %7s %9s %9s %9s %10s %10s %10s %9s %10s\n", "trial", "mtp max", "rate max", "measured", "measured", "spring max",
                "damper max", "damper W", "c", "ankle max");
    std::printf("%-28s %7s %9s %9s %9s %10s %10s %10s %9s %10s\n", "", "deg", "deg/s", "deg", "deg/s", "N m", "N m", "J", "N m s/rad", "N m");
    for (const auto& trial : setup.trials) {
      const identify::StanceModel model(trial, setup.model);
      const identify::ModelOptions o = model.options_with(names, values);
      const identify::StanceSimulation s = model.simulate(names, values);
      if (!s.ok()) {
        std::printf("%-28s simulation failed: %s\n", trial.name.c_str(), s.message.c_str());
        continue;
      }
      const std::size_t n = s.t.size();
      double th_max = 0, rate_max = 0, spring_max = 0, damper_max = 0, work = 0, ankle_max = 0;
      std::vector<double> rate(n, 0.0);
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 < n ? k + 1 : n - 1;
        rate[k] = b > a ? (s.mtp[b] - s.mtp[a]) / (s.t[b] - s.t[a]) : 0.0;
        th_max = std::max(th_max, std::abs(s.mtp[k]));
        rate_max = std::max(rate_max, std::abs(rate[k]));
        spring_max = std::max(spring_max, std::abs(o.metatarsal_k * s.mtp[k]));
        damper_max = std::max(damper_max, std::abs(o.metatarsal_c * rate[k]));
        if (k < s.applied_moment.size()) ankle_max = std::max(ankle_max, std::abs(s.applied_moment[k]));
      }
      // The measured angle at the simulation's output times (linear), and its rate likewise.
      double meas_max = NAN, meas_rate_max = NAN;
      std::vector<double> m(n, NAN), mrate(n, NAN);
      const auto it = trial.coordinates.find("mtp_" + trial.stance_side);
      if (it != trial.coordinates.end() && it->second.size() == trial.time.size()) {
        for (std::size_t k = 0; k < n; ++k) {
          const auto j = static_cast<std::size_t>(std::upper_bound(trial.time.begin(), trial.time.end(), s.t[k]) - trial.time.begin());
          if (j == 0 || j >= trial.time.size()) { m[k] = j == 0 ? it->second.front() : it->second.back(); continue; }
          const double w = (s.t[k] - trial.time[j - 1]) / (trial.time[j] - trial.time[j - 1]);
          m[k] = it->second[j - 1] + w * (it->second[j] - it->second[j - 1]);
        }
        meas_max = meas_rate_max = 0;
        for (std::size_t k = 0; k < n; ++k) {
          const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 < n ? k + 1 : n - 1;
          meas_max = std::max(meas_max, std::abs(m[k]));
          if (b > a) mrate[k] = (m[b] - m[a]) / (s.t[b] - s.t[a]);
          if (b > a) meas_rate_max = std::max(meas_rate_max, std::abs(mrate[k]));
        }
      }
      for (std::size_t k = 0; k + 1 < n; ++k)
        work += o.metatarsal_c * 0.5 * (rate[k] * rate[k] + rate[k + 1] * rate[k + 1]) * (s.t[k + 1] - s.t[k]);
      std::printf("%-28s %7.2f %9.1f %9.2f %9.1f %10.2f %10.2f %10.3f %9.3g %10.2f\n", trial.name.c_str(), th_max * 180 / M_PI,
                  rate_max * 180 / M_PI, meas_max * 180 / M_PI, meas_rate_max * 180 / M_PI, spring_max, damper_max, work, o.metatarsal_c, ankle_max);
      if (series) {
        std::printf("  %8s %10s %10s %12s %12s\n", "t s", "sim deg", "meas deg", "sim deg/s", "meas deg/s");
        for (std::size_t k = 0; k < n; ++k)
          std::printf("  %8.3f %10.2f %10.2f %12.1f %12.1f\n", s.t[k], s.mtp[k] * 180 / M_PI, m[k] * 180 / M_PI, rate[k] * 180 / M_PI,
                      mrate[k] * 180 / M_PI);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gaitid_metatarsal_moments: %s\n", e.what());
    return 1;
  }
  return 0;
}
