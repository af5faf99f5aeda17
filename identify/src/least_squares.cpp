#include "gaitid/identify/optimizer.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace gaitid::identify {

LocalResult LevenbergMarquardt::minimize(const LocalProblem& problem, const std::vector<double>& u0) const {
  const LmSettings& o = settings_;
  std::vector<double> u = u0;
  LocalResult out;
  auto eval = [&](const std::vector<double>& x) {
    ++out.evaluations;
    Evaluation e = problem.evaluate(x);
    if (e.cost < out.cost_best) {
      out.cost_best = e.cost;
      out.u_best = x;
    }
    return e;
  };
  auto halt = [&] {
    if ((problem.stop && problem.stop()) || (o.max_evaluations > 0 && out.evaluations >= o.max_evaluations)) {
      out.stopped = true;
      return true;
    }
    return false;
  };
  const int p = static_cast<int>(u.size());
  Evaluation cur = eval(u);
  double lambda = 1e-2;
  double h = o.step;
  double cap = 1.0;  // largest step (max norm on the unit box) after a failed simulation
  for (int it = 0; it < o.max_iterations && p > 0; ++it) {
    if (halt()) break;
    const int n = static_cast<int>(cur.residuals.size());
    const Eigen::Map<const Eigen::VectorXd> r(cur.residuals.data(), n);
    Eigen::MatrixXd J(n, p);
    bool complete = true;
    for (int k = 0; k < p && complete; ++k) {
      if (halt()) { complete = false; break; }
      double hk = u[static_cast<std::size_t>(k)] + h <= 1.0 ? h : -h;
      std::vector<double> uh = u;
      uh[static_cast<std::size_t>(k)] += hk;
      Evaluation e = eval(uh);
      if (e.failed && !cur.failed && u[static_cast<std::size_t>(k)] - hk >= 0.0 && u[static_cast<std::size_t>(k)] - hk <= 1.0) {
        // The simulation failed on this side (its penalty is no slope): difference on the other.
        if (halt()) { complete = false; break; }
        hk = -hk;
        uh[static_cast<std::size_t>(k)] = u[static_cast<std::size_t>(k)] + hk;
        e = eval(uh);
      }
      if (e.residuals.size() != cur.residuals.size()) { complete = false; break; }
      for (int i = 0; i < n; ++i) J(i, k) = (e.residuals[static_cast<std::size_t>(i)] - r(i)) / hk;
    }
    if (!complete) break;
    ++out.iterations;
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 4 && !improved; ++tries) {
      if (halt()) break;
      Eigen::MatrixXd A = JtJ;
      for (int k = 0; k < p; ++k) A(k, k) += lambda * std::max(JtJ(k, k), 1e-12);
      Eigen::VectorXd step = A.ldlt().solve(-g);
      // A step that ran into a failing simulation caps the next ones at half its length (max norm
      // on the unit box); a successful step lets the cap grow again. Without failures, no cap.
      const double len = step.cwiseAbs().maxCoeff();
      if (len > cap) step *= cap / len;
      std::vector<double> un = u;
      double moved = 0.0;
      for (int k = 0; k < p; ++k) {
        un[static_cast<std::size_t>(k)] = std::clamp(u[static_cast<std::size_t>(k)] + step(k), 0.0, 1.0);
        moved = std::max(moved, std::abs(un[static_cast<std::size_t>(k)] - u[static_cast<std::size_t>(k)]));
      }
      const Evaluation e = eval(un);
      if (e.cost < cur.cost) {
        const double gain = cur.cost - e.cost;
        u = un;
        cur = e;
        lambda = std::max(1e-6, lambda / 3.0);
        cap = std::min(1.0, 2.0 * cap);
        improved = true;
        if (o.adaptive) h = std::clamp(moved, o.min_step, o.step);
        if (gain < o.ftol_abs) {
          out.converged = true;
          it = o.max_iterations;
        }
      } else {
        if (e.failed && !cur.failed) cap = 0.5 * std::max(moved, 1e-6);
        lambda *= 4.0;
      }
    }
    if (!improved) {
      if (!out.stopped && o.retry_step > h) {
        h = o.retry_step;  // the same point, a wider Jacobian
        continue;
      }
      if (!out.stopped) out.converged = true;
      break;
    }
    if (!o.adaptive) h = o.step;
  }
  out.u_returned = u;
  out.cost_returned = cur.cost;
  if (out.u_best.empty()) out.u_best = u0;
  out.termination = out.converged ? "CONVERGENCE (Levenberg-Marquardt: no step lowers the RMSE by ftol_abs)"
                    : out.stopped ? "USER_STOP (stopped or evaluation budget)"
                                  : "NO_CONVERGENCE (iteration budget reached)";
  return out;
}

}  // namespace gaitid::identify
