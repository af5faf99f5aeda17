#include "gaitid/identify/objective.hpp"

#include <cmath>
#include <stdexcept>

namespace gaitid::identify {

Objective::Objective(std::vector<std::shared_ptr<const StanceModel>> models, ParameterTransform transform,
                     ObjectiveOptions options)
    : models_(std::move(models)), transform_(std::move(transform)), options_(options) {
  for (const auto& s : transform_.specs()) names_.push_back(s.name);
}

Evaluation Objective::evaluate_unit(const std::vector<double>& u) const { return evaluate_values(transform_.to_values(u)); }

Evaluation Objective::evaluate_values(const std::vector<double>& values) const {
  ++evals_;
  Evaluation ev;
  const std::vector<std::string>& nm = names_;
  for (const auto& model : models_) {
    StanceSimulation sim = model->simulate(nm, values);
    const auto& meas = model->measured_ankle();
    const std::size_t n = meas.size();
    if (!sim.ok()) ev.failed = true;
    for (std::size_t k = 0; k < n; ++k) {
      double r = options_.failure_penalty_deg;
      if (k < sim.ankle.size() && std::isfinite(sim.ankle[k])) {
        r = (sim.ankle[k] - meas[k]) * 180.0 / M_PI;
        if (!std::isfinite(r) || std::abs(r) > options_.failure_penalty_deg)
          r = r >= 0 ? options_.failure_penalty_deg : -options_.failure_penalty_deg;
      }
      ev.residuals.push_back(r);
    }
    if (options_.grf_weight > 0.0 && !model->measured_grf().empty()) {
      for (std::size_t k = 0; k < n; ++k) {
        const double s = k < sim.grf_y.size() ? sim.grf_y[k] : 0.0;
        ev.residuals.push_back(options_.grf_weight * (s - model->measured_grf()[k]));
      }
    }
  }
  if (ev.failed) ++failures_;
  double ss = 0.0;
  for (double r : ev.residuals) ss += r * r;
  ev.cost = ev.residuals.empty() ? 0.0 : std::sqrt(ss / static_cast<double>(ev.residuals.size()));
  return ev;
}

Eigen::MatrixXd unit_jacobian(const Objective& objective, const std::vector<double>& u, const std::vector<double>& r0) {
  return unit_jacobian(objective, u, r0, std::vector<double>(static_cast<std::size_t>(objective.transform().n_free()), 2e-3));
}

Eigen::MatrixXd unit_jacobian(const Objective& objective, const std::vector<double>& u, const std::vector<double>& r0,
                              const std::vector<double>& steps) {
  const int p = objective.transform().n_free();
  const int n = static_cast<int>(r0.size());
  if (static_cast<int>(steps.size()) != p) throw std::invalid_argument("unit_jacobian: one step per free parameter expected");
  Eigen::MatrixXd J(n, p);
  for (int k = 0; k < p; ++k) {
    const double h = steps[static_cast<std::size_t>(k)];
    std::vector<double> up = u, um = u;
    const double hp = up[static_cast<std::size_t>(k)] + h <= 1.0 ? h : 0.0;
    const double hm = um[static_cast<std::size_t>(k)] - h >= 0.0 ? h : 0.0;
    up[static_cast<std::size_t>(k)] += hp;
    um[static_cast<std::size_t>(k)] -= hm;
    const std::vector<double> rp = hp > 0 ? objective.evaluate_unit(up).residuals : r0;
    const std::vector<double> rm = hm > 0 ? objective.evaluate_unit(um).residuals : r0;
    for (int i = 0; i < n; ++i) J(i, k) = (rp[static_cast<std::size_t>(i)] - rm[static_cast<std::size_t>(i)]) / (hp + hm);
  }
  return J;
}

Eigen::MatrixXd jump_aware_unit_jacobian(const Objective& objective, const std::vector<double>& u, const std::vector<double>& r0,
                                         const std::vector<double>& steps, std::vector<int>& jump) {
  const int p = objective.transform().n_free();
  const int n = static_cast<int>(r0.size());
  if (static_cast<int>(steps.size()) != p) throw std::invalid_argument("jump_aware_unit_jacobian: one step per free parameter expected");
  const Eigen::Map<const Eigen::VectorXd> r0v(r0.data(), n);
  Eigen::MatrixXd J(n, p);
  jump.assign(static_cast<std::size_t>(p), 0);
  for (int k = 0; k < p; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const double h = steps[kk];
    const bool fwd = u[kk] + h <= 1.0, bwd = u[kk] - h >= 0.0;
    Eigen::VectorXd f, b;
    if (fwd) {
      std::vector<double> up = u;
      up[kk] += h;
      const std::vector<double> rp = objective.evaluate_unit(up).residuals;
      f = (Eigen::Map<const Eigen::VectorXd>(rp.data(), n) - r0v) / h;
    }
    if (bwd) {
      std::vector<double> um = u;
      um[kk] -= h;
      const std::vector<double> rm = objective.evaluate_unit(um).residuals;
      b = (r0v - Eigen::Map<const Eigen::VectorXd>(rm.data(), n)) / h;
    }
    if (fwd && bwd) {
      const double nf = f.norm(), nb = b.norm();
      if ((f - b).norm() <= 0.5 * std::max(nf, nb)) {
        J.col(k) = 0.5 * (f + b);
      } else if (nf <= nb) {
        J.col(k) = f;
        jump[kk] = -1;
      } else {
        J.col(k) = b;
        jump[kk] = +1;
      }
    } else if (fwd) {
      J.col(k) = f;
    } else if (bwd) {
      J.col(k) = b;
    } else {
      J.col(k).setZero();  // a box narrower than the step: no information
    }
  }
  return J;
}

}  // namespace gaitid::identify
