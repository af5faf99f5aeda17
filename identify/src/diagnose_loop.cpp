// The moment-angle loop of the stance ankle as evidence for damping (diagnose.hpp, MomentLoop).
#include <algorithm>
#include <cmath>
#include <random>

#include "diagnose_detail.hpp"
#include "gaitid/core/dynamics.hpp"

namespace gaitid::identify {

using detail::kDeg;

double moment_angle_work(const std::vector<double>& t, const std::vector<double>& theta, const std::vector<double>& applied,
                         const core::JointSpring* afo) {
  const std::size_t n = std::min({t.size(), theta.size(), applied.size()});
  if (n < 2) return 0.0;
  auto moment = [&](std::size_t k) {
    if (!afo) return applied[k];
    const std::size_t a = k > 0 ? k - 1 : k, b = k + 1 < n ? k + 1 : k;
    const double rate = (theta[b] - theta[a]) / (t[b] - t[a]);
    return applied[k] + core::spring_torque(*afo, theta[k], rate);
  };
  double w = 0.0, m0 = moment(0);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double m1 = moment(k + 1);
    w += 0.5 * (m0 + m1) * (theta[k + 1] - theta[k]);
    m0 = m1;
  }
  return w;
}

namespace {
/// Integral of (reference - theta) d(theta), trapezoid (rad^2): the loop the measured angle traces
/// against the simulated one; > 0 where the measured angle lags the simulation as a damper makes it.
double angle_loop(const std::vector<double>& reference, const std::vector<double>& theta) {
  double a = 0.0;
  for (std::size_t k = 0; k + 1 < theta.size() && k + 1 < reference.size(); ++k)
    a += 0.5 * ((reference[k] - theta[k]) + (reference[k + 1] - theta[k + 1])) * (theta[k + 1] - theta[k]);
  return a;
}
}  // namespace

MomentLoop moment_loop(const Objective& obj, const std::vector<double>& values, int draws, unsigned seed) {
  MomentLoop L;
  struct TrialPath {
    std::vector<double> t, sim, meas, applied;
    bool has_afo = false;
    core::JointSpring afo;
  };
  std::vector<TrialPath> paths;
  // The ankle residual's noise model: AR(1) from its first differences, pooled over the trials (as
  // the bootstrap's, diagnose_bootstrap.cpp): a smooth misfit barely reaches them.
  double dd = 0, dlag = 0, m = 0;
  for (std::size_t j = 0; j < obj.models().size(); ++j) {
    const StanceModel& model = *obj.models()[j];
    const StanceSimulation sim = obj.simulate_trial(j, values);
    if (!sim.ok()) return L;
    TrialPath p;
    const std::size_t n = std::min({sim.ankle.size(), model.measured_ankle().size(), sim.applied_moment.size(), model.output_times().size()});
    p.t.assign(model.output_times().begin(), model.output_times().begin() + static_cast<std::ptrdiff_t>(n));
    p.sim.assign(sim.ankle.begin(), sim.ankle.begin() + static_cast<std::ptrdiff_t>(n));
    p.meas.assign(model.measured_ankle().begin(), model.measured_ankle().begin() + static_cast<std::ptrdiff_t>(n));
    p.applied.assign(sim.applied_moment.begin(), sim.applied_moment.begin() + static_cast<std::ptrdiff_t>(n));
    const ModelOptions o = obj.trial_options(j, values);
    if (o.afo) {
      p.has_afo = true;
      p.afo.k = o.afo_k;
      p.afo.k_neg = o.afo_k_pf;
      p.afo.c = o.afo_c;
      p.afo.theta0 = o.afo_theta0;
    }
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const double d1 = (p.sim[k + 1] - p.meas[k + 1]) - (p.sim[k] - p.meas[k]);
      dd += d1 * d1;
      m += 1;
      if (k + 2 < n) dlag += d1 * ((p.sim[k + 2] - p.meas[k + 2]) - (p.sim[k + 1] - p.meas[k + 1]));
    }
    paths.push_back(std::move(p));
  }
  if (paths.empty() || m <= 0) return L;
  const double r1 = dd > 0 ? dlag / dd : -0.5;
  const double rho = std::clamp(1.0 + 2.0 * r1, 0.0, 0.95);
  const double sigma = std::sqrt(dd / m / (2.0 * (1.0 - rho)));
  L.noise_sigma_deg = sigma / kDeg;
  L.noise_lag1 = rho;
  std::vector<double> w_sim;
  for (const auto& p : paths) {
    const core::JointSpring* afo = p.has_afo ? &p.afo : nullptr;
    const double wm = moment_angle_work(p.t, p.meas, p.applied, afo), ws = moment_angle_work(p.t, p.sim, p.applied, afo);
    w_sim.push_back(ws);
    L.work_measured_J += wm;
    L.work_simulated_J += ws;
    L.trial_difference_J.push_back(wm - ws);
    L.angle_loop_rad2 += angle_loop(p.sim, p.meas);
    for (std::size_t k = 0; k + 1 < p.t.size(); ++k) {
      const double rate = (p.sim[k + 1] - p.sim[k]) / (p.t[k + 1] - p.t[k]);
      L.rate_squared_integral += rate * rate * (p.t[k + 1] - p.t[k]);
    }
  }
  L.difference_J = L.work_measured_J - L.work_simulated_J;
  L.equivalent_damping = L.rate_squared_integral > 0 ? L.difference_J / L.rate_squared_integral : 0.0;
  // Null draws: the simulated angle plus the noise model, each trial its own series.
  L.draws = std::max(20, draws);
  std::vector<double> null(static_cast<std::size_t>(L.draws), 0.0), null_a(static_cast<std::size_t>(L.draws), 0.0);
  std::vector<double> noisy;
  for (int b = 0; b < L.draws; ++b) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed) * 1000003ULL + 7919ULL * static_cast<std::uint64_t>(b + 1));
    std::normal_distribution<double> w(0.0, 1.0);
    double diff = 0.0;
    for (std::size_t j = 0; j < paths.size(); ++j) {
      const TrialPath& p = paths[j];
      noisy = p.sim;
      double prev = 0.0;
      for (std::size_t k = 0; k < noisy.size(); ++k) {
        const double x = k == 0 ? sigma * w(rng) : rho * prev + sigma * std::sqrt(1.0 - rho * rho) * w(rng);
        noisy[k] += x;
        prev = x;
      }
      diff += moment_angle_work(p.t, noisy, p.applied, p.has_afo ? &p.afo : nullptr) - w_sim[j];
      null_a[static_cast<std::size_t>(b)] += angle_loop(p.sim, noisy);
    }
    null[static_cast<std::size_t>(b)] = diff;
  }
  double mean = 0, var = 0;
  for (double x : null) mean += x;
  mean /= L.draws;
  for (double x : null) var += (x - mean) * (x - mean);
  L.null_mean_J = mean;
  L.null_sd_J = std::sqrt(var / std::max(1, L.draws - 1));
  std::vector<double> sorted = null;
  std::sort(sorted.begin(), sorted.end());
  auto quantile = [&](double q) {
    const double pos = q * (L.draws - 1);
    const auto i = static_cast<std::size_t>(std::floor(pos));
    const double f = pos - static_cast<double>(i);
    return i + 1 < sorted.size() ? (1 - f) * sorted[i] + f * sorted[i + 1] : sorted.back();
  };
  L.null_lo_J = quantile(0.025);
  L.null_hi_J = quantile(0.975);
  int beyond = 0;
  for (double x : null) beyond += std::abs(x - mean) >= std::abs(L.difference_J - mean);
  L.p_two_sided = (1.0 + beyond) / (1.0 + L.draws);
  L.outside = L.difference_J < L.null_lo_J || L.difference_J > L.null_hi_J;
  std::sort(null_a.begin(), null_a.end());
  L.angle_loop_null_lo = null_a[static_cast<std::size_t>(0.025 * (L.draws - 1))];
  L.angle_loop_null_hi = null_a[static_cast<std::size_t>(0.975 * (L.draws - 1))];
  L.computed = true;
  return L;
}

}  // namespace gaitid::identify
