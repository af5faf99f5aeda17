#include "gaitid/identify/objective.hpp"

#include "parallel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gaitid::identify {

Objective::Objective(std::vector<std::shared_ptr<const StanceModel>> models, ParameterTransform transform,
                     ObjectiveOptions options)
    : models_(std::move(models)), transform_(std::move(transform)), options_(options) {
  for (const auto& s : transform_.specs()) names_.push_back(s.name);
  trial_specs_.assign(models_.size(), {});
  trial_names_.assign(models_.size(), {});
  for (std::size_t i = 0; i < names_.size(); ++i) {
    int trial = -1;
    const std::string base = split_trial_suffix(names_[i], &trial);
    if (trial >= static_cast<int>(models_.size()))
      throw std::invalid_argument("parameters." + names_[i] + ": trial index " + std::to_string(trial) + ", but the fit has " +
                                  std::to_string(models_.size()) + " trial(s), numbered from 0");
    for (std::size_t j = 0; j < models_.size(); ++j)
      if (trial < 0 || trial == static_cast<int>(j)) {
        for (std::size_t q = 0; q < trial_names_[j].size(); ++q)
          if (trial_names_[j][q] == base)
            throw std::invalid_argument("parameters." + names_[i] + ": " + base + " of trial " + std::to_string(j) +
                                        " is already set by parameters." + names_[trial_specs_[j][q]]);
        trial_specs_[j].push_back(i);
        trial_names_[j].push_back(base);
      }
  }
  for (const auto& names : trial_names_) trial_bindings_.emplace_back(names);
}

std::vector<double> Objective::trial_values(std::size_t j, const std::vector<double>& values) const {
  std::vector<double> v;
  v.reserve(trial_specs_[j].size());
  for (std::size_t i : trial_specs_[j]) v.push_back(values[i]);
  return v;
}

StanceSimulation Objective::simulate_trial(std::size_t j, const std::vector<double>& values) const {
  return models_[j]->simulate(models_[j]->options_with(trial_bindings_[j], trial_values(j, values)));
}

ModelOptions Objective::trial_options(std::size_t j, const std::vector<double>& values) const {
  return models_[j]->options_with(trial_bindings_[j], trial_values(j, values));
}

Evaluation Objective::evaluate_unit(const std::vector<double>& u, int threads) const { return evaluate_values(transform_.to_values(u), threads); }

std::vector<Evaluation> Objective::evaluate_units(const std::vector<std::vector<double>>& us, int threads) const {
  std::vector<Evaluation> es(us.size());
  const int t = detail::thread_count(threads);
  if (us.size() == 1)
    es[0] = evaluate_unit(us[0], t);
  else if (t > 1)
    detail::parallel_for(us.size(), t, [&](std::size_t i) { es[i] = evaluate_unit(us[i]); });
  else
    for (std::size_t i = 0; i < us.size(); ++i) es[i] = evaluate_unit(us[i]);
  return es;
}

const char* channel_name(Channel c) {
  switch (c) {
    case Channel::Ankle: return "ankle";
    case Channel::GrfY: return "grf_y";
    case Channel::GrfX: return "grf_x";
    default: return "?";
  }
}

std::vector<double> channel_rmse(const Evaluation& e) {
  const int nc = static_cast<int>(Channel::kCount);
  std::vector<double> ss(nc, 0.0), n(nc, 0.0);
  for (const auto& b : e.blocks)
    for (std::size_t k = 0; k < b.count; ++k) {
      const double d = e.residuals[b.begin + k] * b.scale;
      ss[static_cast<std::size_t>(b.channel)] += d * d;
      n[static_cast<std::size_t>(b.channel)] += 1.0;
    }
  std::vector<double> out(nc, std::numeric_limits<double>::quiet_NaN());
  for (int c = 0; c < nc; ++c)
    if (n[static_cast<std::size_t>(c)] > 0) out[static_cast<std::size_t>(c)] = std::sqrt(ss[static_cast<std::size_t>(c)] / n[static_cast<std::size_t>(c)]);
  return out;
}

double ankle_rmse_deg(const Evaluation& e) { return channel_rmse(e)[static_cast<std::size_t>(Channel::Ankle)]; }

Evaluation Objective::evaluate_values(const std::vector<double>& values, int threads) const {
  ++evals_;
  std::vector<StanceSimulation> sims(models_.size());
  if (threads > 1 && models_.size() > 1)
    detail::parallel_for(models_.size(), threads, [&](std::size_t j) { sims[j] = simulate_trial(j, values); });
  else
    for (std::size_t j = 0; j < models_.size(); ++j) sims[j] = simulate_trial(j, values);
  return assemble(sims, nullptr, nullptr, 0, nullptr);
}

Evaluation Objective::evaluate_unit_jacobian(const std::vector<double>& u, Eigen::MatrixXd& J, int threads, double eps) const {
  ++evals_;
  const int p = transform_.n_free();
  if (static_cast<int>(u.size()) != p) throw std::invalid_argument("Objective::evaluate_unit_jacobian: expected " + std::to_string(p) + " unit coordinates");
  const std::vector<double> values = transform_.to_values(u);
  std::vector<double> step(static_cast<std::size_t>(p));
  std::vector<std::vector<double>> moved(static_cast<std::size_t>(p));
  for (int k = 0; k < p; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    step[kk] = u[kk] + eps <= 1.0 ? eps : -eps;
    std::vector<double> uk = u;
    uk[kk] += step[kk];
    moved[kk] = transform_.to_values(uk);
  }
  // Per trial, the directions that move its parameters (a stride's own parameter moves no other).
  std::vector<std::vector<int>> cols(models_.size());
  std::vector<StanceSimulation> sims(models_.size());
  std::vector<StanceDerivatives> ds(models_.size());
  auto run = [&](std::size_t j) {
    const std::vector<double> v0 = trial_values(j, values);
    std::vector<ModelOptions> dirs;
    std::vector<double> steps;
    for (int k = 0; k < p; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const std::vector<double> vk = trial_values(j, moved[kk]);
      if (vk == v0) continue;
      cols[j].push_back(k);
      dirs.push_back(models_[j]->options_with(trial_bindings_[j], vk));
      steps.push_back(step[kk]);
    }
    sims[j] = models_[j]->simulate_sensitivities(models_[j]->options_with(trial_bindings_[j], v0), dirs, steps, ds[j]);
  };
  if (threads > 1 && models_.size() > 1) detail::parallel_for(models_.size(), threads, run);
  else
    for (std::size_t j = 0; j < models_.size(); ++j) run(j);
  return assemble(sims, &ds, &cols, p, &J);
}

Evaluation Objective::assemble(const std::vector<StanceSimulation>& sims, const std::vector<StanceDerivatives>* ds,
                               const std::vector<std::vector<int>>* cols, int p, Eigen::MatrixXd* J) const {
  Evaluation ev;
  std::vector<std::vector<double>> jac;  // per residual row: p derivatives (only with ds)
  for (const auto& sim : sims)
    if (!sim.ok()) ev.failed = true;
  const double penalty = options_.failure_penalty_deg;
  auto clamp = [&](double r) {
    if (!std::isfinite(r) || std::abs(r) > penalty) return r >= 0 ? penalty : -penalty;
    return r;
  };
  // Every trial's ankle block first (the angle residuals stay a prefix), then the force channels.
  for (int c = 0; c < static_cast<int>(Channel::kCount); ++c) {
    const Channel ch = static_cast<Channel>(c);
    const ChannelOptions& co = options_.channel(ch);
    if (!co.use) continue;
    for (std::size_t j = 0; j < models_.size(); ++j) {
      const auto& model = models_[j];
      const StanceSimulation& sim = sims[j];
      const std::vector<double>& meas = ch == Channel::Ankle ? model->measured_ankle()
                                        : ch == Channel::GrfY ? model->measured_grf()
                                                              : model->measured_grf_x();
      if (meas.empty()) continue;  // not measured in this trial
      const std::vector<double>& simv = ch == Channel::Ankle ? sim.ankle : ch == Channel::GrfY ? sim.grf_y : sim.grf_x;
      ResidualBlock b;
      b.channel = ch;
      b.trial = j;
      b.begin = ev.residuals.size();
      b.count = meas.size();
      const double unit_num = ch == Channel::Ankle ? 180.0 : 1.0, unit_den = ch == Channel::Ankle ? M_PI : 1.0;  // rad -> deg; N
      b.scale = ch == Channel::Ankle ? co.sigma : co.sigma * model->trial().subject.mass * 9.81;
      for (std::size_t k = 0; k < meas.size(); ++k) {
        double r = penalty;
        bool live = false;  // the residual moves with the simulation (not a penalty, not clamped)
        // (sim - meas) * 180 / pi as before the force channels: the same rounding, the same fits.
        if (k < simv.size() && std::isfinite(simv[k])) {
          const double raw = (simv[k] - meas[k]) * unit_num / unit_den / b.scale;
          r = clamp(raw);
          live = r == raw;
        }
        ev.residuals.push_back(r);
        if (ds) {
          std::vector<double> row(static_cast<std::size_t>(p), 0.0);
          const StanceDerivatives& d = (*ds)[j];
          const std::vector<std::vector<double>>& dv = ch == Channel::Ankle ? d.ankle : ch == Channel::GrfY ? d.grf_y : d.grf_x;
          const std::vector<int>& cj = (*cols)[j];
          if (live && sim.ok())
            for (std::size_t i = 0; i < cj.size() && i < dv.size(); ++i)
              if (k < dv[i].size()) row[static_cast<std::size_t>(cj[i])] = dv[i][k] * unit_num / unit_den / b.scale;
          jac.push_back(std::move(row));
        }
      }
      ev.blocks.push_back(b);
    }
  }
  if (ev.failed) ++failures_;
  double ss = 0.0;
  for (double r : ev.residuals) ss += r * r;
  ev.cost = ev.residuals.empty() ? 0.0 : std::sqrt(ss / static_cast<double>(ev.residuals.size()));
  if (options_.weighting == "likelihood" && !ev.residuals.empty()) {
    // The likelihood with an unknown variance per channel, profiled: sum_c n_c / 2 ln (RSS_c / n_c), as
    // the geometric mean of the channels' RMSE (sigma units) weighted by their sample counts. Changing a
    // sigma scales it by a constant, so the sigmas only steer Levenberg-Marquardt's steps, never the optimum.
    const int nc = static_cast<int>(Channel::kCount);
    std::vector<double> css(static_cast<std::size_t>(nc), 0.0), cn(static_cast<std::size_t>(nc), 0.0);
    for (const auto& b : ev.blocks)
      for (std::size_t k = 0; k < b.count; ++k) {
        css[static_cast<std::size_t>(b.channel)] += ev.residuals[b.begin + k] * ev.residuals[b.begin + k];
        cn[static_cast<std::size_t>(b.channel)] += 1.0;
      }
    double lg = 0.0, n = 0.0;
    for (int c = 0; c < nc; ++c)
      if (cn[static_cast<std::size_t>(c)] > 0) {
        lg += 0.5 * cn[static_cast<std::size_t>(c)] * std::log(std::max(css[static_cast<std::size_t>(c)], 1e-300) / cn[static_cast<std::size_t>(c)]);
        n += cn[static_cast<std::size_t>(c)];
      }
    ev.cost = std::exp(lg / n);
  }
  if (J) {
    J->setZero(static_cast<Eigen::Index>(ev.residuals.size()), p);
    for (std::size_t i = 0; i < jac.size(); ++i)
      for (int k = 0; k < p; ++k) (*J)(static_cast<Eigen::Index>(i), k) = jac[i][static_cast<std::size_t>(k)];
  }
  return ev;
}

namespace {
/// The residuals at each of `us`, on up to `threads` threads (<= 0: all cores), in the order given.
std::vector<std::vector<double>> residuals_at(const Objective& objective, const std::vector<std::vector<double>>& us, int threads) {
  std::vector<Evaluation> es = objective.evaluate_units(us, threads);
  std::vector<std::vector<double>> rs(es.size());
  for (std::size_t i = 0; i < es.size(); ++i) rs[i] = std::move(es[i].residuals);
  return rs;
}
}  // namespace

Eigen::MatrixXd unit_jacobian(const Objective& objective, const std::vector<double>& u, const std::vector<double>& r0, int threads) {
  const int p = objective.transform().n_free();
  const int n = static_cast<int>(r0.size());
  Eigen::MatrixXd J(n, p);
  const double h = 2e-3;
  std::vector<double> hp(static_cast<std::size_t>(p)), hm(static_cast<std::size_t>(p));
  std::vector<std::vector<double>> pts;
  std::vector<int> at_p(static_cast<std::size_t>(p), -1), at_m(static_cast<std::size_t>(p), -1);
  for (int k = 0; k < p; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    hp[kk] = u[kk] + h <= 1.0 ? h : 0.0;
    hm[kk] = u[kk] - h >= 0.0 ? h : 0.0;
    if (hp[kk] > 0) {
      at_p[kk] = static_cast<int>(pts.size());
      pts.push_back(u);
      pts.back()[kk] += hp[kk];
    }
    if (hm[kk] > 0) {
      at_m[kk] = static_cast<int>(pts.size());
      pts.push_back(u);
      pts.back()[kk] -= hm[kk];
    }
  }
  const std::vector<std::vector<double>> rs = residuals_at(objective, pts, threads);
  for (int k = 0; k < p; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const std::vector<double>& rp = at_p[kk] >= 0 ? rs[static_cast<std::size_t>(at_p[kk])] : r0;
    const std::vector<double>& rm = at_m[kk] >= 0 ? rs[static_cast<std::size_t>(at_m[kk])] : r0;
    for (int i = 0; i < n; ++i) J(i, k) = (rp[static_cast<std::size_t>(i)] - rm[static_cast<std::size_t>(i)]) / (hp[kk] + hm[kk]);
  }
  return J;
}

Eigen::MatrixXd jump_aware_unit_jacobian(const Objective& objective, const std::vector<double>& u, const std::vector<double>& r0,
                                         const std::vector<double>& steps, std::vector<int>& jump, int threads) {
  const int p = objective.transform().n_free();
  const int n = static_cast<int>(r0.size());
  if (static_cast<int>(steps.size()) != p) throw std::invalid_argument("jump_aware_unit_jacobian: one step per free parameter expected");
  const Eigen::Map<const Eigen::VectorXd> r0v(r0.data(), n);
  Eigen::MatrixXd J(n, p);
  jump.assign(static_cast<std::size_t>(p), 0);
  // Every column's points first (they do not depend on each other's results), evaluated as one batch.
  struct Probe { std::size_t index; double h; int side; };
  std::vector<std::vector<Probe>> probes(static_cast<std::size_t>(p));
  std::vector<std::vector<double>> pts;
  for (int k = 0; k < p; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    for (double frac : {1.0, 0.25}) {
      const double h = steps[kk] * frac;
      for (int side : {+1, -1}) {
        const double uk = u[kk] + side * h;
        if (uk < 0.0 || uk > 1.0) continue;
        probes[kk].push_back({pts.size(), h, side});
        pts.push_back(u);
        pts.back()[kk] = uk;
      }
    }
  }
  const std::vector<std::vector<double>> rs_all = residuals_at(objective, pts, threads);
  for (int k = 0; k < p; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    // One-sided differences at h and h/4 on either side (inside the box): the fit often ends at the
    // edge of a smooth piece, or inside a narrow one, so a step can straddle a jump on one side or
    // on both; a shorter step stays inside the piece.
    struct Diff { Eigen::VectorXd d; int side; };
    std::vector<Diff> diffs;
    for (const Probe& pr : probes[kk]) {
      const std::vector<double>& rs = rs_all[pr.index];
      diffs.push_back({(Eigen::Map<const Eigen::VectorXd>(rs.data(), n) - r0v) / (pr.side * pr.h), pr.side});
    }
    if (diffs.empty()) {
      J.col(k).setZero();  // a box narrower than the step: no information
      continue;
    }
    // Agreement of the two differences at the full step (forward and backward): their mean, the
    // central difference. Otherwise the difference with the smallest norm: the smooth side.
    if (diffs.size() >= 2 && diffs[0].side == +1 && diffs[1].side == -1) {
      const Eigen::VectorXd& f = diffs[0].d;
      const Eigen::VectorXd& b = diffs[1].d;
      if ((f - b).norm() <= 0.5 * std::max(f.norm(), b.norm())) {
        J.col(k) = 0.5 * (f + b);
        continue;
      }
    }
    std::size_t best = 0;
    for (std::size_t i = 1; i < diffs.size(); ++i)
      if (diffs[i].d.norm() < diffs[best].d.norm()) best = i;
    J.col(k) = diffs[best].d;
    jump[kk] = -diffs[best].side;  // the jump lies on the other side (or on both: the shorter step won)
  }
  return J;
}

}  // namespace gaitid::identify
