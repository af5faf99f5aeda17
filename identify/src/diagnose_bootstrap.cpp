// The verdict's threshold calibrated by a parametric bootstrap (diagnose.hpp, Calibration).
//
// Null trials are the baseline fit's simulation plus AR(1) noise (per trial and channel, in each
// channel's sigma units) with the level and lag-1 autocorrelation estimated from the residual's first
// differences. Each
// is refitted by the baseline and by every candidate. The refits are Gauss-Newton solutions of the
// residual linearised where the diagnosis' own refits ended: for the baseline at its fit, for a
// candidate at every point of its profile (the extension held at the point's value, the baseline
// parameters refitted there on the measured trial), with the extension's parameter free within the
// point's cell (half-way to its neighbours). The residual's dependence on the parameters does not
// depend on the measured data, so one linearisation per profile point serves every null trial; the
// profile's points carry the extension's nonlinearity (a sphere that touches only above some
// stiffness, a one-sided damping) and the search over its whole range, which a single local refit
// from the off value would miss. A null trial costs no simulation; the linearisations cost
// (free parameters + 2) simulations per profile point.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>

#include "diagnose_detail.hpp"
#include "parallel.hpp"

namespace gaitid::identify::detail {

std::array<double, 3> channel_rss(const std::vector<double>& residuals, const std::vector<ResidualBlock>& blocks) {
  std::array<double, 3> ss{0, 0, 0};
  for (const auto& b : blocks)
    for (std::size_t k = 0; k < b.count; ++k) ss[static_cast<std::size_t>(b.channel)] += residuals[b.begin + k] * residuals[b.begin + k];
  return ss;
}

std::array<double, 3> channel_counts(const std::vector<ResidualBlock>& blocks) {
  std::array<double, 3> n{0, 0, 0};
  for (const auto& b : blocks) n[static_cast<std::size_t>(b.channel)] += static_cast<double>(b.count);
  return n;
}

double lr_statistic(const std::array<double, 3>& rss0, const std::array<double, 3>& rss1, const std::array<double, 3>& n,
                    bool likelihood) {
  // 2 (ln L1 - ln L0) with the noise variance profiled out: per channel (weighting "likelihood": each
  // channel's variance unknown) or one for all residuals (weighting "fixed": the sigmas give the ratios).
  double lr = 0.0;
  if (likelihood) {
    for (int c = 0; c < 3; ++c)
      if (n[c] > 0) lr += n[c] * std::log(std::max(rss0[c], 1e-300) / std::max(rss1[c], 1e-300));
  } else {
    const double a = rss0[0] + rss0[1] + rss0[2], b = rss1[0] + rss1[1] + rss1[2];
    lr = (n[0] + n[1] + n[2]) * std::log(std::max(a, 1e-300) / std::max(b, 1e-300));
  }
  return lr;
}

namespace {

/// Pseudo-inverse by SVD (columns with no effect, e.g. a sphere that never touches, get none).
Eigen::MatrixXd pinv(const Eigen::MatrixXd& A) {
  if (A.cols() == 0) return Eigen::MatrixXd(0, A.rows());
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& sv = svd.singularValues();
  Eigen::VectorXd inv(sv.size());
  for (int i = 0; i < sv.size(); ++i) inv(i) = sv(i) > 1e-9 * std::max(1e-300, sv(0)) ? 1.0 / sv(i) : 0.0;
  return svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
}

/// One profile point linearised.
struct Point {
  bool valid = false;
  Eigen::VectorXd d;           ///< residual there minus the baseline's (measured trial)
  Eigen::MatrixXd J, Jpinv;    ///< d residual / d baseline unit coordinates
  Eigen::VectorXd s;           ///< d residual / d profile coordinate
  Eigen::MatrixXd A, Apinv;    ///< [J s]
  double dlo = 0, dhi = 0;     ///< the cell: the profile coordinate may move this far
  std::vector<double> u;       ///< baseline unit coordinates there
};

struct Linearised {
  std::vector<Point> points;
};

/// Quantile with `m` samples strictly above it (the (B - m)-th smallest); -inf samples count as below all.
double upper_order(const std::vector<double>& sorted, int m) {
  const int B = static_cast<int>(sorted.size());
  if (B == 0) return std::numeric_limits<double>::infinity();
  const int i = std::clamp(B - 1 - m, 0, B - 1);
  return sorted[static_cast<std::size_t>(i)];
}

}  // namespace

Calibration calibrate_by_bootstrap(const std::vector<std::shared_ptr<const StanceModel>>& fit,
                                   const std::vector<ParameterSpec>& baseline, const std::vector<double>& u0,
                                   const Evaluation& e0, const Eigen::MatrixXd& J0, const ObjectiveOptions& oo,
                                   const std::vector<BootstrapCandidate>& cands, const std::vector<Headline>& headline,
                                   const DiagnoseOptions& opt, const std::atomic<bool>* cancel) {
  const auto t0 = std::chrono::steady_clock::now();
  Calibration cal;
  cal.trials = opt.bootstrap_trials;
  cal.seed = opt.bootstrap_seed;
  cal.false_alarm = opt.false_alarm;
  const ParameterTransform base_tf(baseline);
  const int p = base_tf.n_free();
  const Eigen::Index n = static_cast<Eigen::Index>(e0.residuals.size());
  // The statistic as diagnose computes it: one noise variance for all residuals with weighting "fixed"
  // (the channels' sigmas give their ratios), one per channel with "likelihood".
  const bool likelihood = oo.weighting == "likelihood";
  const std::array<double, 3> nc = channel_counts(e0.blocks);
  std::vector<int> ch_of(static_cast<std::size_t>(n), 0);
  for (const auto& b : e0.blocks)
    for (std::size_t k = 0; k < b.count; ++k) ch_of[b.begin + k] = static_cast<int>(b.channel);

  // The noise model, per channel: an AR(1) series estimated from the residual's first differences,
  // which a smooth misfit (an effect the baseline lacks) barely reaches, so that the null trials are
  // not made of the very effect they should calibrate against. For AR(1) noise of level sigma and
  // lag-1 autocorrelation rho the differences have variance 2 sigma^2 (1 - rho) and lag-1
  // autocorrelation -(1 - rho) / 2 (white noise: -1/2).
  std::array<double, 3> sigma{0, 0, 0}, rho{0, 0, 0};
  {
    std::array<double, 3> dd{0, 0, 0}, dlag{0, 0, 0}, m{0, 0, 0};
    for (const auto& b : e0.blocks) {
      const auto c = static_cast<std::size_t>(b.channel);
      for (std::size_t k = 0; k + 1 < b.count; ++k) {
        const double d1 = e0.residuals[b.begin + k + 1] - e0.residuals[b.begin + k];
        dd[c] += d1 * d1;
        m[c] += 1;
        if (k + 2 < b.count) dlag[c] += d1 * (e0.residuals[b.begin + k + 2] - e0.residuals[b.begin + k + 1]);
      }
    }
    for (std::size_t c = 0; c < 3; ++c) {
      if (nc[c] <= 0 || m[c] <= 0) continue;
      const double r1 = dd[c] > 0 ? dlag[c] / dd[c] : -0.5;
      rho[c] = std::clamp(1.0 + 2.0 * r1, 0.0, 0.95);
      sigma[c] = std::sqrt(dd[c] / m[c] / (2.0 * (1.0 - rho[c])));
      cal.channels.push_back(channel_name(static_cast<Channel>(c)));
      // Reported in the channel's own unit: deg, or body weights (sigma units times the channel's sigma).
      cal.noise_sigma.push_back(sigma[c] * oo.channel(static_cast<Channel>(c)).sigma);
      cal.noise_lag1.push_back(rho[c]);
    }
  }

  // Linearise every candidate's profile points (simulations, in parallel).
  struct Job { std::size_t c, g; };
  std::vector<Job> jobs;
  std::vector<Linearised> lin(cands.size());
  for (std::size_t c = 0; c < cands.size(); ++c) {
    lin[c].points.resize(cands[c].grid.size());
    for (std::size_t g = 0; g < cands[c].grid.size(); ++g) jobs.push_back({c, g});
  }
  const Eigen::Map<const Eigen::VectorXd> r0(e0.residuals.data(), n);
  std::atomic<long> evals{0};
  parallel_for(jobs.size(), opt.refit.threads, [&](std::size_t ji) {
    if (cancel && cancel->load()) return;
    const BootstrapCandidate& bc = cands[jobs[ji].c];
    const std::size_t g = jobs[ji].g;
    Point& pt = lin[jobs[ji].c].points[g];
    const std::vector<double>& vals = bc.point_values[g];
    if (vals.size() != baseline.size() + 1 || !std::isfinite(bc.profile_cost[g])) return;
    auto to_u = [&](double v) { return bc.log_scale ? std::log(v) : v; };
    auto from_u = [&](double u) { return bc.log_scale ? std::exp(u) : u; };
    auto objective_at = [&](double x) {
      std::vector<ParameterSpec> ps = baseline;
      ParameterSpec xs;
      xs.name = bc.parameter;
      xs.initial = xs.lower = xs.upper = x;
      xs.fixed = true;
      ps.push_back(xs);
      return Objective(fit, ParameterTransform(ps), oo);
    };
    const double ug = to_u(bc.grid[g]);
    const Objective obj = objective_at(bc.grid[g]);
    pt.u = obj.transform().to_unit(vals);
    const Evaluation eg = obj.evaluate_unit(pt.u);
    ++evals;
    if (eg.failed || static_cast<Eigen::Index>(eg.residuals.size()) != n) return;
    const Eigen::Map<const Eigen::VectorXd> rg(eg.residuals.data(), n);
    pt.d = rg - r0;
    pt.J.resize(n, p);
    for (int k = 0; k < p; ++k) {
      std::vector<double> u = pt.u;
      const double h = u[static_cast<std::size_t>(k)] + 1e-3 <= 1.0 ? 1e-3 : -1e-3;
      u[static_cast<std::size_t>(k)] += h;
      const Evaluation ek = obj.evaluate_unit(u);
      ++evals;
      if (ek.failed) return;
      pt.J.col(k) = (Eigen::Map<const Eigen::VectorXd>(ek.residuals.data(), n) - rg) / h;
    }
    const double span = to_u(bc.upper) - to_u(bc.lower);
    const double hx = ug + 1e-3 * span <= to_u(bc.upper) ? 1e-3 * span : -1e-3 * span;
    const Evaluation ex = objective_at(from_u(ug + hx)).evaluate_unit(pt.u);
    ++evals;
    if (ex.failed) return;
    pt.s = (Eigen::Map<const Eigen::VectorXd>(ex.residuals.data(), n) - rg) / hx;
    // The cell: half-way to the neighbouring profile points (the profile's ends at its bounds).
    pt.dlo = g > 0 ? 0.5 * (to_u(bc.grid[g - 1]) - ug) : 0.0;
    pt.dhi = g + 1 < bc.grid.size() ? 0.5 * (to_u(bc.grid[g + 1]) - ug) : 0.0;
    pt.A.resize(n, p + 1);
    pt.A.leftCols(p) = pt.J;
    pt.A.col(p) = pt.s;
    pt.Apinv = pinv(pt.A);
    pt.Jpinv = pinv(pt.J);
    pt.valid = true;
  });
  cal.evaluations = evals.load();
  const Eigen::MatrixXd J0pinv = pinv(J0);

  // The null trials.
  const int B = std::max(0, opt.bootstrap_trials);
  std::vector<double> S(static_cast<std::size_t>(B), 0.0), Ss(static_cast<std::size_t>(B), -std::numeric_limits<double>::infinity());
  std::vector<int> largest(static_cast<std::size_t>(B), -1);
  int shifted_trials = 0;
  auto rss_of = [&](const Eigen::VectorXd& r) {
    std::array<double, 3> ss{0, 0, 0};
    for (Eigen::Index i = 0; i < n; ++i) ss[static_cast<std::size_t>(ch_of[static_cast<std::size_t>(i)])] += r(i) * r(i);
    return ss;
  };
  Eigen::VectorXd eps(n), y(n), res(n);
  for (int b = 0; b < B; ++b) {
    if (cancel && cancel->load()) { cal.trials = b; break; }
    std::mt19937_64 rng(static_cast<std::uint64_t>(opt.bootstrap_seed) * 1000003ULL + static_cast<std::uint64_t>(b));
    std::normal_distribution<double> w(0.0, 1.0);
    for (const auto& bl : e0.blocks) {
      const auto c = static_cast<std::size_t>(bl.channel);
      double prev = 0.0;
      for (std::size_t k = 0; k < bl.count; ++k) {
        const double x = k == 0 ? sigma[c] * w(rng) : rho[c] * prev + sigma[c] * std::sqrt(1.0 - rho[c] * rho[c]) * w(rng);
        eps(static_cast<Eigen::Index>(bl.begin + k)) = x;
        prev = x;
      }
    }
    const Eigen::VectorXd z0 = -(J0pinv * eps);
    res = eps + J0 * z0;
    const std::array<double, 3> rss0 = rss_of(res);
    std::vector<double> head0;
    for (const auto& h : headline) head0.push_back(base_tf.value_at(h.k, u0[static_cast<std::size_t>(h.k)] + z0(h.k)));
    bool any_shift = false;
    for (std::size_t c = 0; c < cands.size(); ++c) {
      double best = -std::numeric_limits<double>::infinity(), best_ratio = 0.0;
      for (const Point& pt : lin[c].points) {
        if (!pt.valid) continue;
        y = eps + pt.d;
        Eigen::VectorXd z = -(pt.Apinv * y);
        double dx = z(p);
        if (dx < pt.dlo || dx > pt.dhi) {
          dx = std::clamp(dx, pt.dlo, pt.dhi);
          y += pt.s * dx;
          z.head(p) = -(pt.Jpinv * y);
          res = y + pt.J * z.head(p);
        } else {
          res = y + pt.A * z;
        }
        const double lr = lr_statistic(rss0, rss_of(res), nc, likelihood);
        if (lr > best) {
          double ratio = 0.0;
          for (std::size_t j = 0; j < headline.size(); ++j) {
            const int k = headline[j].k;
            const double dv = base_tf.value_at(k, pt.u[static_cast<std::size_t>(k)] + z(k)) - head0[j];
            const double hw = dv >= 0 ? headline[j].hw_hi : headline[j].hw_lo;
            if (hw > 0 && std::isfinite(hw)) ratio = std::max(ratio, std::abs(dv) / hw);
          }
          best = lr;
          best_ratio = ratio;
        }
      }
      best = std::max(best, 0.0);  // nested: a candidate can always fall back on the baseline
      if (best > S[static_cast<std::size_t>(b)]) {
        S[static_cast<std::size_t>(b)] = best;
        largest[static_cast<std::size_t>(b)] = static_cast<int>(c);
      }
      if (best_ratio > 1.0 && best > 0.0) {
        any_shift = true;
        Ss[static_cast<std::size_t>(b)] = std::max(Ss[static_cast<std::size_t>(b)], best);
      }
    }
    shifted_trials += any_shift;
  }
  const int Bd = cal.trials;
  S.resize(static_cast<std::size_t>(Bd));
  Ss.resize(static_cast<std::size_t>(Bd));
  cal.null_shift_rate = Bd > 0 ? static_cast<double>(shifted_trials) / Bd : 0.0;
  for (const auto& c : cands) cal.candidates.push_back(c.name);
  cal.largest_count.assign(cands.size(), 0);
  for (int b = 0; b < Bd; ++b)
    if (largest[static_cast<std::size_t>(b)] >= 0) ++cal.largest_count[static_cast<std::size_t>(largest[static_cast<std::size_t>(b)])];
  std::vector<double> Ssort = S, Sssort = Ss;
  std::sort(Ssort.begin(), Ssort.end());
  std::sort(Sssort.begin(), Sssort.end());
  cal.null_largest = Ssort;
  for (double q : {0.5, 0.9, 0.95, 0.99}) cal.quantiles.push_back(upper_order(Ssort, static_cast<int>(std::floor((1.0 - q) * Bd))));
  // The two thresholds at one level: the largest level at which the null trials alarm (named: the
  // largest statistic above the first; or flagged: the largest statistic among the candidates that move
  // a headline parameter past its interval above the second) no more often than false_alarm.
  const int budget = static_cast<int>(std::floor(opt.false_alarm * Bd));
  cal.threshold_named_only = upper_order(Ssort, budget);
  cal.threshold = cal.threshold_named_only;
  cal.flag_threshold = std::numeric_limits<double>::infinity();
  cal.level = Bd > 0 ? static_cast<double>(budget) / Bd : 0.0;
  for (int m = budget; m >= 0; --m) {
    const double T = upper_order(Ssort, m), Ts = std::max(upper_order(Sssort, m), 0.0);
    int alarms = 0;
    for (int b = 0; b < Bd; ++b) alarms += S[static_cast<std::size_t>(b)] > T || Ss[static_cast<std::size_t>(b)] > Ts;
    if (alarms <= budget || m == 0) {
      cal.threshold = T;
      cal.flag_threshold = Ts;
      cal.level = Bd > 0 ? static_cast<double>(m) / Bd : 0.0;
      cal.null_alarm_rate = Bd > 0 ? static_cast<double>(alarms) / Bd : 0.0;
      break;
    }
  }
  cal.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return cal;
}

}  // namespace gaitid::identify::detail
