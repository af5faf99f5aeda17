// gaitid_stride_spread: a config's fit repeated on one stance window at a time (trial.strides = [j]),
// and for every free parameter the spread of its value across the strides against the median standard
// error the report gave. Geometry and stiffness cannot change from stride to stride, so an honest
// interval has spread / median SE near 1 (issue 12 asks 0.5-2); the ankle residual's correlation made
// the white-noise intervals 1.4-14.7x too narrow on Moore 2015. Also each stride's ankle RMSE and GRF
// agreement. Minutes: a study, not a test.
//   gaitid_stride_spread CONFIG --strides 2,3,...,12 [--threads N] [--set key=value]...
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "config.hpp"
#include "gaitid/identify/fit.hpp"
#include "gaitid/identify/report.hpp"
#include "gaitid/lab/trial_formats.hpp"

using namespace gaitid;

namespace {
double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return 0.5 * (v[(v.size() - 1) / 2] + v[v.size() / 2]);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: gaitid_stride_spread CONFIG --strides a,b,c [--threads N] [--set key=value]...\n");
    return 2;
  }
  const std::string config = argv[1];
  std::vector<int> strides;
  std::vector<std::string> sets;
  int threads = 0;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--strides") && i + 1 < argc) {
      std::stringstream ss(argv[++i]);
      for (std::string s; std::getline(ss, s, ',');) strides.push_back(std::atoi(s.c_str()));
    } else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--set") && i + 1 < argc) {
      sets.push_back(argv[++i]);
    } else {
      std::fprintf(stderr, "gaitid_stride_spread: unknown argument '%s'\n", argv[i]);
      return 2;
    }
  }
  if (strides.size() < 2) {
    std::fprintf(stderr, "gaitid_stride_spread: give at least two strides with --strides\n");
    return 2;
  }
  std::vector<std::string> names;
  std::vector<std::vector<double>> values, ses;
  std::string method;
  bool profiled = false;
  std::printf("%-8s %9s %9s %9s %9s %9s %8s\n", "stride", "ankle", "Fy %BW", "Fy r", "impulse", "Fx %BW", "wall s");
  for (int j : strides) {
    std::vector<std::string> s = sets;
    s.push_back("trial.strides=[" + std::to_string(j) + "]");
    const config::Config c = config::load_config(config, s);
    identify::FitSetup setup = config::fit_setup(c, lab::load_trials(c.trial_spec));
    if (threads > 0) setup.search.threads = threads;
    const identify::FitOutcome out = identify::Fit(std::move(setup)).run();
    const identify::FitReport& rep = out.report;
    method = rep.uncertainty_method;
    for (const auto& p : rep.parameters) profiled = profiled || p.profiled;
    const auto& t = rep.trials.front();
    std::printf("%-8d %9.3f %9.2f %9.3f %9.3f %9.2f %8.1f\n", j, t.rmse_deg, 100 * t.vertical.rmse_bw, t.vertical.r,
                t.vertical.impulse_ratio, 100 * t.fore_aft.rmse_bw, rep.wall_s);
    std::fflush(stdout);
    std::size_t k = 0;
    for (const auto& p : rep.parameters) {
      if (p.fixed) continue;
      if (names.size() <= k) {
        names.push_back(p.name);
        values.emplace_back();
        ses.emplace_back();
      }
      values[k].push_back(p.log_scale ? std::log(p.value) : p.value);
      // Standard error in the space the interval is symmetric in (log for log-scaled parameters).
      // Where the report profiled it (report.profile_max_free), the profile-likelihood interval: it follows
      // the cost across its jumps and into other minima within the threshold, where the Jacobian's cannot.
      const double lo = p.profiled ? p.profile_lo : p.ci_lo, hi = p.profiled ? p.profile_hi : p.ci_hi;
      ses[k].push_back(!p.identifiable && !p.profiled ? std::numeric_limits<double>::infinity()
                       : p.log_scale ? 0.5 * (std::log(hi) - std::log(lo)) / 1.96 : 0.5 * (hi - lo) / 1.96);
      ++k;
    }
  }
  std::printf("\nintervals: %s%s; spread across %zu strides against the median reported standard error (log space for log-scaled)\n",
              method.c_str(), profiled ? " (profile likelihood where profiled)" : "", strides.size());
  std::printf("%-24s %12s %12s %12s %8s\n", "parameter", "median", "spread (sd)", "median SE", "ratio");
  for (std::size_t k = 0; k < names.size(); ++k) {
    double m = 0, v = 0;
    for (double x : values[k]) m += x / values[k].size();
    for (double x : values[k]) v += (x - m) * (x - m) / (values[k].size() - 1);
    const double sd = std::sqrt(v), se = median(ses[k]);
    std::printf("%-24s %12.4g %12.4g %12.4g %8.3f\n", names[k].c_str(), median(values[k]), sd, se, sd / se);
  }
  return 0;
}
