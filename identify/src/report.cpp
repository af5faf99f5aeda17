#include "gaitid/identify/report.hpp"

#include "parallel.hpp"
#include "profile_likelihood.hpp"
#include "residual_covariance.hpp"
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
using detail::NeweyWest;
using detail::newey_west;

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

GrfPeak extremum(const std::vector<double>& t, const std::vector<double>& f, double t0, double T, double from, double to, bool max) {
  GrfPeak pk;
  for (std::size_t i = 0; i < t.size() && i < f.size(); ++i) {
    const double pct = (t[i] - t0) / T;
    if (pct < from || pct > to || !std::isfinite(f[i])) continue;
    if (!std::isfinite(pk.value_N) || (max ? f[i] > pk.value_N : f[i] < pk.value_N)) {
      pk.value_N = f[i];
      pk.time_pct = 100 * pct;
    }
  }
  return pk;
}

GrfComparison compare_grf(const std::vector<double>& t, const std::vector<double>& sim, const std::vector<double>& meas,
                          double bw, double t0, double T, bool vertical) {
  GrfComparison c;
  if (meas.empty()) return c;
  c.measured = true;
  const std::size_t n = std::min(sim.size(), meas.size());
  if (n < 2) return c;
  double ss = 0, sb = 0, ms = 0, mm = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = sim[i] - meas[i];
    ss += d * d;
    sb += d;
    ms += sim[i];
    mm += meas[i];
  }
  c.rmse_N = std::sqrt(ss / n);
  c.rmse_bw = c.rmse_N / bw;
  c.bias_N = sb / n;
  ms /= n;
  mm /= n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (sim[i] - ms) * (meas[i] - mm);
    sxx += (sim[i] - ms) * (sim[i] - ms);
    syy += (meas[i] - mm) * (meas[i] - mm);
  }
  c.r = sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : std::numeric_limits<double>::quiet_NaN();
  if (vertical) {
    double is = 0, im = 0;
    for (std::size_t i = 1; i < n; ++i) {
      const double dt = t[i] - t[i - 1];
      is += 0.5 * (sim[i] + sim[i - 1]) * dt;
      im += 0.5 * (meas[i] + meas[i - 1]) * dt;
    }
    c.impulse_ratio = im != 0 ? is / im : std::numeric_limits<double>::quiet_NaN();
    auto peaks = [&](const std::vector<double>& f, GrfPeak& p1, GrfPeak& v, GrfPeak& p2) {
      p1 = extremum(t, f, t0, T, 0.0, 0.5, true);
      p2 = extremum(t, f, t0, T, 0.5, 1.0, true);
      if (std::isfinite(p1.time_pct) && std::isfinite(p2.time_pct))
        v = extremum(t, f, t0, T, p1.time_pct / 100, p2.time_pct / 100, false);
    };
    peaks(meas, c.peak1_measured, c.valley_measured, c.peak2_measured);
    peaks(sim, c.peak1_simulated, c.valley_simulated, c.peak2_simulated);
  }
  return c;
}

}  // namespace

ParameterReport parameter_row(const ParameterSpec& sp, double value, double u) {
  ParameterReport pr;
  pr.name = sp.name;
  pr.value = value;
  pr.initial = sp.initial;
  pr.lower = sp.lower;
  pr.upper = sp.upper;
  pr.fixed = sp.fixed;
  pr.log_scale = sp.log_scale;
  if (!sp.fixed) {
    if (u <= 1e-3) pr.at_bound = "lower";
    if (u >= 1.0 - 1e-3) pr.at_bound = "upper";
  }
  return pr;
}

FitReport make_report(const Objective& objective, const SearchResult& s, const ReportOptions& options) {
  FitReport r;
  const ParameterTransform& tf = objective.transform();
  const auto& specs = tf.specs();
  r.cost_initial = s.cost_initial;
  r.ankle_rmse_initial_deg = s.ankle_rmse_initial_deg;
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
  if (o.local == "lm") r.settings.push_back({"Jacobian", o.jacobian});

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
  Eigen::MatrixXd J_last, inv_last;
  for (int pass = 0; pass < 3 && p > 0; ++pass) {
    const Eigen::MatrixXd J = jump_aware_unit_jacobian(objective, s.u_best, best.residuals, steps, jumps, options.threads);
    J_last = J;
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
    inv_last = inv;
    for (int k = 0; k < p; ++k) {
      const double se = std::sqrt(std::max(0.0, cov_u(k, k)));
      steps[static_cast<std::size_t>(k)] = std::isfinite(se) && se > 0.0 ? std::clamp(se, 3e-3, 0.1) : 0.1;
    }
  }
  // Channels and the interval method.
  r.weighting = objective.options().weighting;
  r.uncertainty_method = options.uncertainty == "auto" ? (detail::any_measured(objective.models()) ? "ar1" : "white") : options.uncertainty;
  if (r.uncertainty_method != "white" && r.uncertainty_method != "newey_west" && r.uncertainty_method != "ar1")
    throw std::invalid_argument("report.uncertainty: expected auto, white, newey_west or ar1, found '" + options.uncertainty + "'");
  const NeweyWest nw = newey_west(best, J_last.rows() == n ? J_last : Eigen::MatrixXd(), r.uncertainty_method != "white",
                                  r.uncertainty_method == "ar1");
  {
    const std::vector<double> rm = channel_rmse(best);
    for (int c = 0; c < static_cast<int>(Channel::kCount); ++c) {
      const Channel ch = static_cast<Channel>(c);
      if (!objective.options().channel(ch).use || !std::isfinite(rm[static_cast<std::size_t>(c)])) continue;
      ChannelReport cr;
      cr.name = channel_name(ch);
      cr.unit = ch == Channel::Ankle ? "deg" : "N";
      for (const auto& b : best.blocks)
        if (b.channel == ch) {
          cr.sigma = b.scale;
          cr.samples += static_cast<int>(b.count);
        }
      cr.rmse = rm[static_cast<std::size_t>(c)];
      if (ch == Channel::Ankle) r.ankle_rmse_deg = cr.rmse;
      cr.lag1 = nw.lag1[static_cast<std::size_t>(c)];
      cr.bandwidth = nw.bandwidth[static_cast<std::size_t>(c)];
      r.channels.push_back(cr);
    }
  }
  std::vector<double> inflation(static_cast<std::size_t>(p), 1.0);  // Newey-West variance over the white one
  if (r.uncertainty_method != "white" && p > 0 && nw.S.rows() == p) {
    const Eigen::MatrixXd cov_nw = inv_last * nw.S * inv_last;
    for (int k = 0; k < p; ++k)
      if (cov_u(k, k) > 0.0 && std::isfinite(cov_u(k, k))) inflation[static_cast<std::size_t>(k)] = cov_nw(k, k) / cov_u(k, k);
    cov_u = cov_nw;
    std::ostringstream note;
    if (r.uncertainty_method == "ar1") {
      note << "sandwich (J^T J)^-1 J^T Sigma J (J^T J)^-1 with each trial's and channel's residual an AR(1) series (lag-1";
      for (const auto& c : r.channels) note << " " << c.name << " " << fmt(c.lag1);
      note << ", bias-corrected)";
    } else {
      note << "Newey-West sandwich over each trial's and channel's residual series (Bartlett weights; lags";
      for (const auto& c : r.channels) note << " " << c.name << " " << c.bandwidth << " (lag-1 " << fmt(c.lag1) << ")";
      note << ")";
    }
    note << ": the residual of measured data is model error, correlated over many samples, so s^2 (J^T J)^-1 would be too narrow";
    double lo = 1e300, hi = 0;
    for (double f : inflation) { lo = std::min(lo, std::sqrt(f)); hi = std::max(hi, std::sqrt(f)); }
    if (p > 0) note << "; standard errors " << fmt(lo) << "-" << fmt(hi) << " times the white-noise ones";
    r.uncertainty_note = note.str();
  } else {
    r.uncertainty_note = "s^2 (J^T J)^-1: independent residuals (gaitid's synthetic trials carry white noise)";
  }
  int k = 0;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const ParameterSpec& sp = specs[i];
    const double u = sp.fixed ? 0.0 : s.u_best[static_cast<std::size_t>(k)];
    ParameterReport pr = parameter_row(sp, s.values_best[i], u);
    pr.source_value = source_hand_tuned(sp.name);
    if (!sp.fixed) {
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
    if (pr.at_bound != "no")
      r.warnings.push_back(pr.name + " = " + fmt(pr.value) + " is at its " + pr.at_bound + " bound: the data ask for a value outside [" +
                           fmt(pr.lower) + ", " + fmt(pr.upper) + "], and its interval is cut there");
    r.parameters.push_back(pr);
  }
  // Profile-likelihood intervals (small fits): both sides of every free parameter in parallel.
  // An interrupted search (a signal) reports its best point at once: no profile (minutes of refits).
  if (p > 0 && p <= options.profile_max_free && n > p && std::isfinite(r.s2) && !s.interrupted) detail::add_profile_intervals(objective, s, cov_u, rr, options, r, inflation);
  for (int a = 0; a < p; ++a) {
    r.correlation_names.push_back(specs[static_cast<std::size_t>(tf.free_indices()[static_cast<std::size_t>(a)])].name);
    std::vector<double> row;
    for (int b = 0; b < p; ++b) {
      const double d = std::sqrt(cov_u(a, a) * cov_u(b, b));
      row.push_back(d > 0.0 && std::isfinite(d) ? cov_u(a, b) / d : std::numeric_limits<double>::quiet_NaN());
    }
    r.correlation.push_back(row);
  }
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

  // Other minima of near-equal cost: the starts' end points, distinct from the best and from each
  // other (more than 5 % of the box apart in some parameter), re-evaluated with this objective and
  // kept within chi2(1, 0.95) s^2 (times the largest variance inflation) of the best sum of squares.
  if (p > 0 && std::isfinite(r.s2)) {
    double infl = 1.0;
    for (double f : inflation) infl = std::max(infl, f);
    std::vector<const StartResult*> cand;
    for (const auto& st : s.starts)
      if (st.u_best.size() == static_cast<std::size_t>(p) && std::isfinite(st.cost_best)) cand.push_back(&st);
    std::stable_sort(cand.begin(), cand.end(), [](const StartResult* a, const StartResult* b) { return a->cost_best < b->cost_best; });
    std::vector<std::vector<double>> kept{s.u_best};
    // Distinct: more than three standard errors (and 5 % of the box) from every point kept in some
    // parameter; closer ones are the same minimum reached to within the search's tolerance.
    auto distinct = [&](const std::vector<double>& u) {
      for (const auto& v : kept) {
        bool far = false;
        for (int i = 0; i < p; ++i) {
          const double se = std::sqrt(std::max(0.0, cov_u(i, i)));
          const double tol = std::max(0.05, std::isfinite(se) ? 3.0 * se : 0.05);
          far = far || std::abs(u[static_cast<std::size_t>(i)] - v[static_cast<std::size_t>(i)]) > tol;
        }
        if (!far) return false;
      }
      return true;
    };
    int tried = 0;
    for (const StartResult* st : cand) {
      if (tried >= 8 || r.minima.size() >= 4) break;
      if (!distinct(st->u_best)) continue;
      ++tried;
      const Evaluation e = objective.evaluate_unit(st->u_best);
      double rss = 0.0;
      for (double x : e.residuals) rss += x * x;
      kept.push_back(st->u_best);
      if (rss - rr > 3.8415 * r.s2 * infl || e.failed) continue;
      r.minima.push_back({e.cost, (rss - rr) / r.s2, tf.to_values(st->u_best)});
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
    tfit.alpha = alpha;
    for (double m : tfit.moment) unscaled.push_back(alpha != 0.0 ? m / alpha : 0.0);
    trapezoid_work(tfit.t, unscaled, tfit.ankle_velocity, tfit.muscle_work_unscaled_pos, tfit.muscle_work_unscaled_neg);
    double ret = 0, sto = 0;
    trapezoid_work(tfit.t, tfit.afo_moment, tfit.ankle_velocity, ret, sto);
    tfit.afo_returned = ret;
    tfit.afo_stored = -sto;
    // What the contact did: ground reaction force against the measured one, penetration of each sphere.
    tfit.body_weight_N = trial.subject.mass * 9.81;
    const std::size_t nt = sim.t.size();
    auto head = [nt](const std::vector<double>& v) { return std::vector<double>(v.begin(), v.begin() + std::min(nt, v.size())); };
    tfit.grf_y_simulated = head(sim.grf_y);
    tfit.grf_x_simulated = head(sim.grf_x);
    tfit.grf_y_measured = head(model->measured_grf());
    tfit.grf_x_measured = head(model->measured_grf_x());
    tfit.vertical = compare_grf(tfit.t, tfit.grf_y_simulated, tfit.grf_y_measured, tfit.body_weight_N, trial.stance_start, T, true);
    tfit.fore_aft = compare_grf(tfit.t, tfit.grf_x_simulated, tfit.grf_x_measured, tfit.body_weight_N, trial.stance_start, T, false);
    tfit.sphere_names = sim.sphere_names;
    tfit.sphere_fn = sim.sphere_fn;
    tfit.sphere_contact = sim.sphere_contact;
    for (std::size_t c = 0; c < sim.sphere_names.size(); ++c) {
      SphereFit sf;
      sf.name = sim.sphere_names[c];
      sf.radius = c < sim.sphere_radius.size() ? sim.sphere_radius[c] : 0.0;
      for (double d : sim.sphere_depth[c]) sf.max_depth = std::max(sf.max_depth, d);
      tfit.max_penetration_ratio = std::max(tfit.max_penetration_ratio, sf.ratio());
      if (sf.ratio() > 1.0)
        tfit.warnings.push_back(sf.name + " penetrates " + fmt(1e3 * sf.max_depth) + " mm, more than its radius (" + fmt(1e3 * sf.radius) +
                                " mm): the contact does not behave like a foot on a floor");
      tfit.spheres.push_back(sf);
    }
    if (tfit.vertical.measured && std::isfinite(tfit.vertical.impulse_ratio) && std::abs(tfit.vertical.impulse_ratio - 1.0) > 0.2)
      tfit.warnings.push_back("the simulated vertical impulse is " + fmt(tfit.vertical.impulse_ratio) +
                              " times the measured one (more than 20 % off): the contact does not carry the body as measured");
    r.trials.push_back(tfit);
  }
  for (const auto& t : r.trials)
    for (const auto& w : t.warnings) r.warnings.push_back(t.name + ": " + w);
  return r;
}

}  // namespace gaitid::identify
