#include "gaitid/identify/optimizer.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace gaitid::identify {

LocalResult LevenbergMarquardt::minimize(const LocalProblem& problem, const std::vector<double>& u0) const {
  const LmSettings& o = settings_;
  std::vector<double> u = u0;
  LocalResult out;
  auto count = [&](const std::vector<double>& x, const Evaluation& e) {
    ++out.evaluations;
    if (e.cost < out.cost_best) {
      out.cost_best = e.cost;
      out.u_best = x;
    }
  };
  auto eval = [&](const std::vector<double>& x) {
    Evaluation e = problem.evaluate(x);
    count(x, e);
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
  // The columns' points are independent: evaluated as one batch (in parallel where the problem can),
  // then, for a column whose simulation failed on its side (a penalty is no slope), the other side as a
  // second batch. The evaluation budget caps each batch; a Jacobian it cuts short ends the polish, as the
  // column-by-column loop did. Results are taken in column order, so the best point found and the counts
  // do not depend on the batch's threads.
  auto run_batch = [&](const std::vector<std::vector<double>>& us) {
    std::vector<Evaluation> es;
    if (problem.evaluate_batch && us.size() > 1) {
      es = problem.evaluate_batch(us);
      for (std::size_t i = 0; i < us.size(); ++i) count(us[i], es[i]);
    } else {
      for (const auto& x : us) es.push_back(eval(x));
    }
    return es;
  };
  auto room = [&](std::size_t want) {
    if (o.max_evaluations <= 0) return want;
    return static_cast<std::size_t>(std::clamp<long>(o.max_evaluations - out.evaluations, 0L, static_cast<long>(want)));
  };
  // J at u by forward differences of step h; false (J emptied) where the budget or a stop cut it short.
  Eigen::MatrixXd J;
  bool wide = false;  // the next Jacobian by differences although problem.jacobian is given
  auto build_jacobian = [&](const Eigen::Map<const Eigen::VectorXd>& r) {
    const auto n = r.size();
    if (problem.jacobian && !wide) {
      if (halt()) return false;
      Eigen::MatrixXd Js;
      const Evaluation e = problem.jacobian(u, Js);
      // Counted, but not a candidate for the best point: its nominal is simulate()'s only within the
      // integrator's tolerance, and u's own evaluation is already known.
      ++out.evaluations;
      if (!e.failed && Js.rows() == n && Js.cols() == p && Js.allFinite()) {
        J = std::move(Js);
        ++out.jacobians;
        ++out.sensitivity_jacobians;
        return true;
      }
      wide = true;  // no derivative here (a failed or grazing run): differences, at least retry_step wide
      h = std::max(h, o.retry_step);
    }
    J.resize(n, p);
    std::vector<double> hk(static_cast<std::size_t>(p));
    std::vector<std::vector<double>> pts;
    for (int k = 0; k < p; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      hk[kk] = u[kk] + h <= 1.0 ? h : -h;
      pts.push_back(u);
      pts.back()[kk] += hk[kk];
    }
    const std::size_t m = room(pts.size());
    pts.resize(m);
    std::vector<Evaluation> col = run_batch(pts);
    bool complete = m == static_cast<std::size_t>(p);
    if (complete) {
      std::vector<int> retry;
      std::vector<std::vector<double>> rpts;
      for (int k = 0; k < p; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        if (col[kk].failed && !cur.failed && u[kk] - hk[kk] >= 0.0 && u[kk] - hk[kk] <= 1.0) {
          retry.push_back(k);
          rpts.push_back(u);
          rpts.back()[kk] = u[kk] - hk[kk];
        }
      }
      if (!retry.empty()) {
        if (problem.stop && problem.stop()) {
          out.stopped = true;
          complete = false;
        } else {
          const std::size_t mr = room(rpts.size());
          rpts.resize(mr);
          const std::vector<Evaluation> again = run_batch(rpts);
          for (std::size_t i = 0; i < mr; ++i) {
            const auto kk = static_cast<std::size_t>(retry[i]);
            hk[kk] = -hk[kk];
            col[kk] = again[i];
          }
          if (mr < retry.size()) {
            out.stopped = true;
            complete = false;
          }
        }
      }
    } else {
      out.stopped = true;
    }
    for (int k = 0; k < p && complete; ++k) {
      const Evaluation& e = col[static_cast<std::size_t>(k)];
      if (e.residuals.size() != cur.residuals.size()) { complete = false; break; }
      for (Eigen::Index i = 0; i < n; ++i) J(i, k) = (e.residuals[static_cast<std::size_t>(i)] - r(i)) / hk[static_cast<std::size_t>(k)];
    }
    if (!complete) J.resize(0, 0);
    else ++out.jacobians;
    return complete;
  };
  // The hint is the first iteration's Jacobian; every other iteration builds its own at u.
  bool use_hint = p > 0 && problem.jacobian_hint.size() == cur.residuals.size() * static_cast<std::size_t>(p) && !cur.failed;
  if (use_hint) {
    J = Eigen::Map<const Eigen::MatrixXd>(problem.jacobian_hint.data(), static_cast<Eigen::Index>(cur.residuals.size()), p);
    use_hint = J.allFinite();
    if (!use_hint) J.resize(0, 0);
  }
  for (int it = 0; it < o.max_iterations && p > 0; ++it) {
    if (halt()) break;
    const int n = static_cast<int>(cur.residuals.size());
    const Eigen::Map<const Eigen::VectorXd> r(cur.residuals.data(), n);
    const bool built_here = !use_hint;  // the step is along a Jacobian built at u (not the hint)
    use_hint = false;
    if (built_here && !build_jacobian(r)) break;
    ++out.iterations;
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    const double lambda_in = lambda, cap_in = cap;
    bool improved = false;
    double gain = 0.0;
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
      Evaluation e = eval(un);
      if (e.cost < cur.cost) {
        gain = cur.cost - e.cost;
        u = std::move(un);
        cur = std::move(e);
        lambda = std::max(1e-6, lambda / 3.0);
        cap = std::min(1.0, 2.0 * cap);
        improved = true;
        wide = false;
        if (o.adaptive) h = std::clamp(moved, o.min_step, o.step);
      } else {
        if (e.failed && !cur.failed) cap = 0.5 * std::max(moved, 1e-6);
        lambda *= 4.0;
      }
    }
    if (improved && gain < o.ftol_abs) {
      if (built_here) {
        out.converged = true;
        break;
      }
      continue;  // a small gain along the hint says nothing of the minimum: a Jacobian built at the new point decides
    }
    // Far above the level that matters and not coming down fast enough to reach it, even were every
    // iteration left to gain as much as this one: not polished further. Not after a step that found
    // nothing: that goes on to the retries below (a stall is no evidence of where the minimum lies).
    if (improved && built_here && cur.cost - static_cast<double>(o.max_iterations - it - 1) * gain > o.give_up_above) {
      out.gave_up = true;
      break;
    }
    if (!improved) {
      if (out.stopped) break;
      if (!built_here) {  // the hint found nothing: a Jacobian built at the same point, the iteration not counted
        lambda = lambda_in;
        cap = cap_in;
        --it;
        continue;
      }
      if (problem.jacobian && !wide) {
        wide = true;  // the same point, a Jacobian by differences (across the jumps the derivative does not see)
        h = std::max(h, o.retry_step);
        continue;
      }
      if (o.retry_step > h) {
        h = o.retry_step;  // the same point, a wider Jacobian
        continue;
      }
      out.converged = true;
      break;
    }
    if (!o.adaptive) h = o.step;
  }
  if (J.size() > 0 && J.allFinite()) out.jacobian.assign(J.data(), J.data() + J.size());
  out.failed_returned = cur.failed;
  out.u_returned = u;
  out.cost_returned = cur.cost;
  if (out.u_best.empty()) out.u_best = u0;
  out.termination = out.converged ? "CONVERGENCE (Levenberg-Marquardt: no step lowers the RMSE by ftol_abs)"
                    : out.stopped ? "USER_STOP (stopped or evaluation budget)"
                    : out.gave_up ? "GAVE_UP (the cost stays above give_up_above)"
                                  : "NO_CONVERGENCE (iteration budget reached)";
  return out;
}

}  // namespace gaitid::identify
