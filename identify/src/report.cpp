#include "gaitid/identify/report.hpp"

#include "parallel.hpp"
#include "profile_likelihood.hpp"
#include "report_format.hpp"

#include "gaitid/identify/parameter_registry.hpp"

#include <algorithm>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace gaitid::identify {

using detail::fmt;

double source_hand_tuned(const std::string& n) {
  const ParameterInfo* p = find_parameter(split_trial_suffix(n));
  return p && p->has_source_value ? p->source_value : -1.0;
}

namespace {
void trapezoid_work(const std::vector<double>& t, const std::vector<double>& moment, const std::vector<double>& w,
                    double& pos, double& neg) {
  pos = neg = 0.0;
  for (std::size_t k = 1; k < t.size() && k < w.size(); ++k) {
    const double p0 = moment[k - 1] * w[k - 1], p1 = moment[k] * w[k];
    const double e = 0.5 * (p0 + p1) * (t[k] - t[k - 1]);
    (e > 0 ? pos : neg) += e;
  }
}
}  // namespace

FitReport make_report(const Objective& objective, const SearchResult& s, const ReportOptions& options) {
  FitReport r;
  const ParameterTransform& tf = objective.transform();
  const auto& specs = tf.specs();
  r.cost_initial = s.cost_initial;
  r.cost_final = s.cost_final;
  r.evaluations = s.evaluations;
  r.failures = s.failures;
  r.wall_s = s.wall_s;
  r.termination = s.termination;
  r.interrupted = s.interrupted;
  r.seed = s.options_used.seed;
  const SearchOptions& o = s.options_used;
  r.settings = {{"global search", o.global}, {"local search", o.local},
                {"starts", std::to_string(o.starts)}, {"evaluation budget", std::to_string(o.max_evals)},
                {"local budget", std::to_string(o.local_max_evals)},
                {"time budget (s)", o.max_time_s > 0 ? fmt(o.max_time_s) : "none"},
                {"xtol_rel", fmt(o.xtol_rel)}, {"seed", std::to_string(o.seed)},
                {"threads", o.threads > 0 ? std::to_string(o.threads) : "all cores"}};

  // Residual Jacobian in the unit box. The cost of a stance simulation with stick-slip contact is
  // not smooth: a touch-down or a re-stick that happens or not (a grazing event) changes the rest of
  // the stance discontinuously, so a small difference step can straddle a jump and report an
  // absurdly tight interval. Two defences: each column takes the side of the difference that does
  // not jump (identify::jump_aware_unit_jacobian), and the step is the interval's own scale: a first
  // pass at 0.01 of the box, then twice again with each parameter's step set to its standard error
  // (kept within [3e-3, 0.1] of the box). For a smooth cost this changes nothing.
  const int p = tf.n_free();
  const Evaluation best = objective.evaluate_unit(s.u_best);
  const int n = static_cast<int>(best.residuals.size());
  r.n_residuals = n;
  r.n_free = p;
  double rr = 0.0;
  for (double v : best.residuals) rr += v * v;
  r.s2 = n > p ? rr / (n - p) : std::numeric_limits<double>::infinity();
  Eigen::MatrixXd cov_u = Eigen::MatrixXd::Constant(p, p, std::numeric_limits<double>::infinity());
  std::vector<bool> ident(static_cast<std::size_t>(p), true);
  std::vector<double> steps(static_cast<std::size_t>(p), 1e-2);
  std::vector<int> jumps;
  for (int pass = 0; pass < 3 && p > 0; ++pass) {
    const Eigen::MatrixXd J = jump_aware_unit_jacobian(objective, s.u_best, best.residuals, steps, jumps);
    r.jacobian_steps = steps;
    r.jacobian_jumps = jumps;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd sv = svd.singularValues();
    r.singular_values.assign(sv.data(), sv.data() + sv.size());
    const double smax = sv.size() ? sv(0) : 0.0;
    Eigen::MatrixXd inv = Eigen::MatrixXd::Zero(p, p);
    std::fill(ident.begin(), ident.end(), true);
    for (int i = 0; i < sv.size(); ++i) {
      if (sv(i) > 1e-3 * smax && sv(i) > 1e-9) {
        inv += svd.matrixV().col(i) * svd.matrixV().col(i).transpose() / (sv(i) * sv(i));
      } else {
        // Parameters that dominate a null direction cannot be identified from these data.
        for (int k = 0; k < p; ++k)
          if (std::abs(svd.matrixV()(k, i)) > 0.3) ident[static_cast<std::size_t>(k)] = false;
      }
    }
    cov_u = r.s2 * inv;
    for (int k = 0; k < p; ++k) {
      const double se = std::sqrt(std::max(0.0, cov_u(k, k)));
      steps[static_cast<std::size_t>(k)] = std::isfinite(se) && se > 0.0 ? std::clamp(se, 3e-3, 0.1) : 0.1;
    }
  }
  int k = 0;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const ParameterSpec& sp = specs[i];
    ParameterReport pr;
    pr.name = sp.name;
    pr.value = s.values_best[i];
    pr.initial = sp.initial;
    pr.lower = sp.lower;
    pr.upper = sp.upper;
    pr.fixed = sp.fixed;
    pr.log_scale = sp.log_scale;
    pr.source_value = source_hand_tuned(sp.name);
    if (!sp.fixed) {
      const double u = s.u_best[static_cast<std::size_t>(k)];
      const double span = std::abs(sp.upper - sp.lower);
      if (std::abs(pr.value - sp.lower) <= 1e-3 * span) pr.at_bound = "lower";
      if (std::abs(pr.value - sp.upper) <= 1e-3 * span) pr.at_bound = "upper";
      const double var = cov_u(k, k);
      // Also not identifiable in practice: a 95 % interval wider than the whole search box.
      pr.identifiable = ident[static_cast<std::size_t>(k)] && std::isfinite(var) && var > 0.0 &&
                        1.96 * std::sqrt(var) < 0.5;
      if (pr.identifiable) {
        const double se_u = std::sqrt(var);
        pr.stderr_ = std::abs(tf.dvalue_du(k, u)) * se_u;
        pr.ci_lo = tf.value_at(k, u - 1.96 * se_u);
        pr.ci_hi = tf.value_at(k, u + 1.96 * se_u);
      } else {
        pr.ci_lo = -std::numeric_limits<double>::infinity();
        pr.ci_hi = std::numeric_limits<double>::infinity();
        r.unidentifiable.push_back(sp.name);
      }
      ++k;
    } else {
      pr.stderr_ = 0.0;
      pr.ci_lo = pr.ci_hi = pr.value;
    }
    r.parameters.push_back(pr);
  }
  // Profile-likelihood intervals (small fits): both sides of every free parameter in parallel.
  if (p > 0 && p <= options.profile_max_free && n > p && std::isfinite(r.s2)) detail::add_profile_intervals(objective, s, cov_u, rr, options, r);
  for (int a = 0; a < p; ++a)
    for (int b = a + 1; b < p; ++b) {
      const double d = std::sqrt(cov_u(a, a) * cov_u(b, b));
      if (!(d > 0.0) || !std::isfinite(d)) continue;
      const double c = cov_u(a, b) / d;
      if (std::abs(c) > 0.9) {
        const std::string na = specs[static_cast<std::size_t>(tf.free_indices()[static_cast<std::size_t>(a)])].name;
        const std::string nb = specs[static_cast<std::size_t>(tf.free_indices()[static_cast<std::size_t>(b)])].name;
        r.correlated_pairs.push_back(na + " ~ " + nb + ": r = " + fmt(c));
      }
    }

  // Per-trial curves, sub-phases, toe off and energies at the best point.
  for (std::size_t ti = 0; ti < objective.models().size(); ++ti) {
    const auto& model = objective.models()[ti];
    const Trial& trial = model->trial();
    TrialFit tfit;
    tfit.name = trial.name;
    tfit.provenance = trial.provenance;
    tfit.synthetic = trial.synthetic;
    tfit.orthosis = trial.orthosis;
    tfit.stance_start = trial.stance_start;
    tfit.stance_end = trial.stance_end;
    const StanceSimulation sim = objective.simulate_trial(ti, s.values_best);
    tfit.simulation_ok = sim.ok();
    tfit.simulation_message = sim.message;
    const auto& meas = model->measured_ankle();
    double ss = 0;
    for (std::size_t i = 0; i < sim.t.size(); ++i) {
      tfit.t.push_back(sim.t[i]);
      tfit.measured_deg.push_back(meas[i] * 180.0 / M_PI);
      tfit.simulated_deg.push_back(sim.ankle[i] * 180.0 / M_PI);
      tfit.moment.push_back(sim.applied_moment[i]);
      tfit.afo_moment.push_back(sim.afo_moment[i]);
      tfit.ankle_rad.push_back(sim.ankle[i]);
      tfit.ankle_velocity.push_back(sim.ankle_velocity[i]);
      const double d = tfit.simulated_deg.back() - tfit.measured_deg.back();
      ss += d * d;
    }
    tfit.rmse_deg = sim.t.empty() ? 0.0 : std::sqrt(ss / static_cast<double>(sim.t.size()));
    const double T = trial.stance_end - trial.stance_start;
    const std::vector<std::tuple<std::string, double, double>> phases = {
        {"loading response", 0.0, 0.16}, {"mid-stance", 0.16, 0.48}, {"terminal stance", 0.48, 0.81}, {"pre-swing", 0.81, 1.0001}};
    for (const auto& [pname, a, b] : phases) {
      PhaseReport ph{pname, a, std::min(b, 1.0), 0, 0, 0};
      double s2 = 0, s1 = 0;
      for (std::size_t i = 0; i < tfit.t.size(); ++i) {
        const double f = (tfit.t[i] - trial.stance_start) / T;
        if (f < a || f >= b) continue;
        const double d = tfit.simulated_deg[i] - tfit.measured_deg[i];
        s2 += d * d;
        s1 += d;
        ++ph.samples;
      }
      if (ph.samples) {
        ph.rmse_deg = std::sqrt(s2 / ph.samples);
        ph.bias_deg = s1 / ph.samples;
      }
      tfit.phases.push_back(ph);
    }
    tfit.toe_off_measured = trial.stance_end;
    tfit.toe_off_simulated = sim.toe_off;
    trapezoid_work(tfit.t, tfit.moment, tfit.ankle_velocity, tfit.muscle_work_pos, tfit.muscle_work_neg);
    std::vector<double> unscaled;
    const double alpha = objective.trial_options(ti, s.values_best).alpha;
    for (double m : tfit.moment) unscaled.push_back(alpha != 0.0 ? m / alpha : 0.0);
    trapezoid_work(tfit.t, unscaled, tfit.ankle_velocity, tfit.muscle_work_unscaled_pos, tfit.muscle_work_unscaled_neg);
    double ret = 0, sto = 0;
    trapezoid_work(tfit.t, tfit.afo_moment, tfit.ankle_velocity, ret, sto);
    tfit.afo_returned = ret;
    tfit.afo_stored = -sto;
    r.trials.push_back(tfit);
  }
  return r;
}

}  // namespace gaitid::identify
