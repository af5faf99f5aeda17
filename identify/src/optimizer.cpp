#include "gaitid/identify/optimizer.hpp"

#include <algorithm>
#include <stdexcept>

#include "nlopt_adapter.hpp"

namespace gaitid::identify {

namespace detail {

nlopt::algorithm nlopt_local_algorithm(const std::string& name) {
  if (name == "bobyqa") return nlopt::LN_BOBYQA;
  if (name == "sbplx") return nlopt::LN_SBPLX;
  if (name == "neldermead") return nlopt::LN_NELDERMEAD;
  throw std::invalid_argument("search.local: expected " + names_text(local_optimizer_names()) + ", found '" + name + "'");
}

std::string nlopt_result_text(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "CONVERGENCE (success)";
    case nlopt::STOPVAL_REACHED: return "CONVERGENCE (stopval reached)";
    case nlopt::FTOL_REACHED: return "CONVERGENCE (ftol reached)";
    case nlopt::XTOL_REACHED: return "CONVERGENCE (xtol_rel reached)";
    case nlopt::MAXEVAL_REACHED: return "NO_CONVERGENCE (evaluation budget reached)";
    case nlopt::MAXTIME_REACHED: return "NO_CONVERGENCE (time budget reached)";
    case nlopt::FORCED_STOP: return "USER_STOP (interrupted or time budget)";
    case nlopt::ROUNDOFF_LIMITED: return "CONVERGENCE (roundoff limited)";
    default: return "FAILURE (nlopt code " + std::to_string(static_cast<int>(r)) + ")";
  }
}

bool nlopt_converged(nlopt::result r) {
  return r == nlopt::SUCCESS || r == nlopt::STOPVAL_REACHED || r == nlopt::FTOL_REACHED || r == nlopt::XTOL_REACHED ||
         r == nlopt::ROUNDOFF_LIMITED;
}

double NloptCallback::call(const std::vector<double>& u, std::vector<double>&, void* data) {
  auto* c = static_cast<NloptCallback*>(data);
  if (c->problem->stop && c->problem->stop()) c->opt->force_stop();
  const double cost = c->problem->evaluate(u).cost;
  ++c->evaluations;
  if (cost < c->best) {
    c->best = cost;
    c->best_u = u;
  }
  return cost;
}

}  // namespace detail

NloptLocal::NloptLocal(const std::string& algorithm, const NloptSettings& settings) : algorithm_(algorithm), settings_(settings) {
  detail::nlopt_local_algorithm(algorithm);  // checks the name
}

LocalResult NloptLocal::minimize(const LocalProblem& problem, const std::vector<double>& u0) const {
  const int d = problem.dimension;
  LocalResult r;
  detail::NloptCallback ctx;
  ctx.problem = &problem;
  nlopt::opt o(detail::nlopt_local_algorithm(algorithm_), static_cast<unsigned>(d));
  ctx.opt = &o;
  o.set_lower_bounds(std::vector<double>(static_cast<std::size_t>(d), 0.0));
  o.set_upper_bounds(std::vector<double>(static_cast<std::size_t>(d), 1.0));
  o.set_min_objective(detail::NloptCallback::call, &ctx);
  o.set_maxeval(static_cast<int>(std::max<long>(settings_.max_evaluations, 2 * d + 2)));
  if (settings_.xtol_rel > 0) o.set_xtol_rel(settings_.xtol_rel);
  if (settings_.ftol_abs > 0) o.set_ftol_abs(settings_.ftol_abs);
  o.set_initial_step(std::vector<double>(static_cast<std::size_t>(d), settings_.initial_step));
  std::vector<double> u = u0;
  double f = std::numeric_limits<double>::quiet_NaN();
  nlopt::result res;
  try {
    res = o.optimize(u, f);
  } catch (const nlopt::forced_stop&) {
    res = nlopt::FORCED_STOP;
  } catch (const std::exception&) {
    res = nlopt::FAILURE;  // a forced stop or roundoff: u holds the best point NLopt returned
  }
  r.evaluations = ctx.evaluations;
  r.u_best = ctx.best_u.empty() ? u0 : ctx.best_u;
  r.cost_best = ctx.best;
  r.u_returned = u;
  r.cost_returned = f;
  r.converged = detail::nlopt_converged(res);
  r.stopped = res == nlopt::FORCED_STOP || res == nlopt::MAXEVAL_REACHED;
  r.termination = detail::nlopt_result_text(res);
  return r;
}

std::unique_ptr<LocalOptimizer> make_local_optimizer(const std::string& name, const LocalSettings& settings) {
  if (name == "lm") return std::make_unique<LevenbergMarquardt>(settings.lm);
  return std::make_unique<NloptLocal>(name, settings.nlopt);
}

const std::vector<std::string>& local_optimizer_names() {
  static const std::vector<std::string> names{"bobyqa", "sbplx", "neldermead", "lm"};
  return names;
}

const std::vector<std::string>& global_search_names() {
  static const std::vector<std::string> names{"lhs", "crs2", "mlsl", "isres", "none"};
  return names;
}

const std::vector<std::string>& jacobian_names() {
  static const std::vector<std::string> names{"differences", "sensitivities"};
  return names;
}

void check_jacobian_name(const std::string& name, const std::string& where) {
  const auto& names = jacobian_names();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw std::invalid_argument(where + "search.jacobian: expected " + names_text(names) + ", found '" + name + "'");
}

std::string names_text(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return s;
}

}  // namespace gaitid::identify
