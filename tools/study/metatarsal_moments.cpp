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
#include "gaitid/io/table.hpp"
#include "gaitid/lab/trial_formats.hpp"

using namespace gaitid;

namespace {
/// d y / d t at each sample: central differences, one-sided at the ends.
std::vector<double> rate_of(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = t.size();
  std::vector<double> r(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 < n ? k + 1 : n - 1;
    if (b > a) r[k] = (y[b] - y[a]) / (t[b] - t[a]);
  }
  return r;
}

double max_abs(const std::vector<double>& v, double scale = 1.0) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(scale * x));
  return m;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: gaitid_metatarsal_moments CONFIG [--set key=value]... [--series]\n");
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
      const std::vector<double> rate = rate_of(s.t, s.mtp);
      const double th_max = max_abs(s.mtp), rate_max = max_abs(rate), spring_max = max_abs(s.mtp, o.metatarsal_k),
                   damper_max = max_abs(rate, o.metatarsal_c), ankle_max = max_abs(s.applied_moment);
      // The measured angle at the simulation's output times (linear, clamped at the trial's ends), and its rate.
      double meas_max = NAN, meas_rate_max = NAN;
      std::vector<double> m(n, NAN), mrate(n, NAN);
      const auto it = trial.coordinates.find("mtp_" + trial.stance_side);
      if (it != trial.coordinates.end() && it->second.size() == trial.time.size()) {
        for (std::size_t k = 0; k < n; ++k) m[k] = io::interpolate(trial.time, it->second, s.t[k]);
        mrate = rate_of(s.t, m);
        meas_max = max_abs(m);
        meas_rate_max = max_abs(mrate);
      }
      double work = 0;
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
