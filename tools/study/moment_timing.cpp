// gaitid_moment_timing: is the lead of the measured ankle moment (diagnose's moment_delay of about
// -33 ms on subject01 and Moore strides, issue 13) in the data's processing or in the model?
//
// For every stance trial of a config (the trials diagnose sees: the same loader, windows and
// calibrations), the stance ankle moment is computed by gaitid's own planar inverse dynamics
// (lab::inverse_dynamics: the trial's coordinates and GRF, smoothing splines at 6 Hz) and compared with
// the lab's moment (the trial's ankle_moment) by cross-correlation over the stance window, both
// resampled at 1 ms. A positive lag: the lab's moment leads gaitid's (lab(t) ~ gaitid(t + lag)).
// A lag near 0 says the lab's moment is consistent in timing with the kinematics and GRF the model is
// given, so a lead the diagnosis finds belongs to the forward model; a lag near the diagnosis' lead
// says the lab's processing put it there. Both computations share the kinematics: a lead of the
// kinematics against the forces (synchronisation) is not seen here.
//
// Moore 2015's CSV has no COP columns that the moore2015 format reads by default; name them:
//   --set 'trial.cop_x={r: {column: RightCOP_x}, l: {column: LeftCOP_x}}'
// (the tool counts the COP's jumps inside stance: that file's COP jumps by metres under full load).
//
//   gaitid_moment_timing CONFIG [--set key=value]... [--cutoff HZ] [--max-lag MS]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "config.hpp"
#include "gaitid/core/gait_model.hpp"
#include "gaitid/lab/inverse_dynamics.hpp"
#include "gaitid/lab/trial_formats.hpp"

using namespace gaitid;

namespace {
double at(const std::vector<double>& t, const std::vector<double>& y, double x) {
  if (t.empty() || x < t.front() || x > t.back()) return std::numeric_limits<double>::quiet_NaN();
  std::size_t j = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), x) - t.begin());
  if (j >= t.size()) return y.back();
  if (j == 0) return y.front();
  const double w = (x - t[j - 1]) / (t[j] - t[j - 1]);
  return (1 - w) * y[j - 1] + w * y[j];
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ma = 0, mb = 0;
  int n = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::isfinite(a[i]) && std::isfinite(b[i])) ma += a[i], mb += b[i], ++n;
  if (n < 10) return std::numeric_limits<double>::quiet_NaN();
  ma /= n, mb /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::isfinite(a[i]) && std::isfinite(b[i])) {
      sab += (a[i] - ma) * (b[i] - mb);
      saa += (a[i] - ma) * (a[i] - ma);
      sbb += (b[i] - mb) * (b[i] - mb);
    }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2) {
      std::printf("usage: gaitid_moment_timing CONFIG [--set key=value]... [--cutoff HZ] [--max-lag MS]\n");
      return 2;
    }
    std::vector<std::string> sets;
    double cutoff = 6.0, max_lag_ms = 150.0;
    for (int i = 2; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--set" && i + 1 < argc) sets.push_back(argv[++i]);
      else if (a == "--cutoff" && i + 1 < argc) cutoff = std::stod(argv[++i]);
      else if (a == "--max-lag" && i + 1 < argc) max_lag_ms = std::stod(argv[++i]);
      else throw std::invalid_argument("unknown argument '" + a + "'");
    }
    const config::Config c = config::load_config(argv[1], sets);
    const std::vector<identify::Trial> trials = lab::load_trials(c.trial_spec);
    std::printf("%s: %zu stance trials; gaitid inverse dynamics (coordinates and GRF at %.1f Hz) against the lab's ankle moment\n",
                c.path.c_str(), trials.size(), cutoff);
      std::printf("  trial                        stance (s)       lag (ms, + lab leads)  r at lag  r at 0   peak |M| gaitid / lab (N m)\n");
    double sum = 0;
    int n = 0;
    for (const auto& tr : trials) {
      const std::string side = tr.stance_side;
      const core::Model model = core::build_gait_model(tr.subject, core::ContactParams{}, core::ContactParams{});
      lab::InverseDynamicsOptions o;
      o.cutoff_hz = cutoff;
      o.grf_cutoff_hz = cutoff;
      const lab::InverseDynamicsResult id = lab::inverse_dynamics(model, tr, o);
      const std::vector<double>& m_id = id.tau.at("ankle_" + side);
      const std::vector<double>& m_lab = tr.ankle_moment.at(side);
      const double dt = 0.001;
      std::vector<double> a;
      for (double t = tr.stance_start; t <= tr.stance_end; t += dt) a.push_back(at(tr.time, m_id, t));
      const int L = static_cast<int>(std::lround(max_lag_ms));
      double best_r = -2, r0 = 0;
      int best = 0;
      for (int l = -L; l <= L; ++l) {
        std::vector<double> b;
        for (std::size_t i = 0; i < a.size(); ++i) b.push_back(at(tr.time, m_lab, tr.stance_start + i * dt - l * dt));
        const double r = correlation(a, b);
        if (l == 0) r0 = r;
        if (std::isfinite(r) && r > best_r) best_r = r, best = l;
      }
      double pa = 0, pb = 0;
      for (std::size_t i = 0; i < a.size(); ++i) {
        if (std::isfinite(a[i])) pa = std::max(pa, std::abs(a[i]));
        const double b = at(tr.time, m_lab, tr.stance_start + i * dt);
        if (std::isfinite(b)) pb = std::max(pb, std::abs(b));
      }
      // The centre of pressure's jumps inside stance (> 0.1 m from one sample to the next): a foot's
      // COP moves a few mm per sample; a jump is a bad COP, and the moment about the ankle with it.
      int jumps = 0, samples = 0;
      const auto cop = tr.cop_x.find(side);
      if (cop != tr.cop_x.end())
        for (std::size_t i = 1; i < tr.time.size(); ++i)
          if (tr.time[i] >= tr.stance_start && tr.time[i] <= tr.stance_end) {
            ++samples;
            jumps += std::abs(cop->second[i] - cop->second[i - 1]) > 0.1;
          }
      std::printf("  %-28s %.3f-%.3f      %6d                 %.4f    %.4f   %.1f / %.1f   COP jumps %d of %d\n", tr.name.c_str(),
                  tr.stance_start, tr.stance_end, best, best_r, r0, pa, pb, jumps, samples);
      sum += best, ++n;
    }
    if (n > 0) std::printf("  mean lag %.1f ms over %d stances\n", sum / n, n);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gaitid_moment_timing: %s\n", e.what());
    return 1;
  }
}
