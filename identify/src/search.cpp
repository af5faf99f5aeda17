#include "gaitid/identify/search.hpp"

#include "nlopt_adapter.hpp"
#include "parallel.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <random>
#include <stdexcept>

namespace gaitid::identify {

namespace {
using Clock = std::chrono::steady_clock;

struct Shared {
  const Objective& objective;
  const SearchOptions& opt;
  const std::atomic<bool>* cancel;
  const std::function<void(const Progress&)>& progress;
  Clock::time_point start;
  Shared(const Objective& o, const SearchOptions& so, const std::atomic<bool>* c,
         const std::function<void(const Progress&)>& p)
      : objective(o), opt(so), cancel(c), progress(p), start(Clock::now()), last_report(start) {}
  std::atomic<long> evals{0};
  std::mutex mutex;
  double best = std::numeric_limits<double>::infinity();
  Clock::time_point last_report;
  bool time_up() const {
    return opt.max_time_s > 0.0 &&
           std::chrono::duration<double>(Clock::now() - start).count() > opt.max_time_s;
  }
  bool stop() const { return (cancel && cancel->load()) || time_up() || evals.load() >= opt.max_evals; }
  void note(double cost) {
    const long e = ++evals;
    std::lock_guard<std::mutex> lock(mutex);
    best = std::min(best, cost);
    const auto now = Clock::now();
    if (progress && std::chrono::duration<double>(now - last_report).count() > 0.5) {
      last_report = now;
      const double el = std::chrono::duration<double>(now - start).count();
      progress({e, best, el > 0 ? e / el : 0.0, el, opt.max_time_s > 0 ? opt.max_time_s - el : -1.0});
    }
  }
};

/// The local polish of one start through the optimizer interface (optimizer.hpp), every evaluation
/// counted against the search's budget and progress. search.local: lm is Levenberg-Marquardt on the
/// residual vector: its Jacobian starts at a step of 1 % of the box and follows the accepted steps down
/// to 0.1 %: steps that large carry it across the small jumps that contact events put into the cost,
/// where BOBYQA's quadratic model, built from points a jump apart, stalls (measured on the diagnosis'
/// hidden-effect trials: from 8 random starts, 4 reached the minimum in about 32 evaluations each,
/// against 1 of 4 BOBYQA polishes in 80).
/// `threads()` says, at each evaluation, how many threads the polish may use now (the threads its round
/// leaves idle: more as the round's other polishes finish); results do not depend on it.
StartResult polish(Shared& sh, const std::vector<double>& u0, int budget, const std::function<int()>& threads) {
  const int d = static_cast<int>(u0.size());
  if (sh.cancel && sh.cancel->load()) {
    // Interrupted (a signal): not even the start's first evaluation, so that a round of hundreds of
    // starts ends at once. Only a cancel: a run without one polishes exactly as before.
    StartResult r;
    r.u_start = r.u_best = u0;
    r.cost_best = std::numeric_limits<double>::infinity();
    r.termination = "USER_STOP (interrupted before this start)";
    return r;
  }
  LocalProblem problem;
  problem.dimension = d;
  // A single evaluation (a trial step) simulates its strides on the threads this polish was given;
  // a batch (the Jacobian's columns) spreads its points over them instead.
  problem.evaluate = [&sh, &threads](const std::vector<double>& u) {
    Evaluation e = sh.objective.evaluate_unit(u, threads());
    sh.note(e.cost);
    return e;
  };
  problem.stop = [&] { return sh.stop(); };
  problem.evaluate_batch = [&sh, &threads](const std::vector<std::vector<double>>& us) {
    std::vector<Evaluation> es = sh.objective.evaluate_units(us, threads());
    for (const auto& e : es) sh.note(e.cost);
    return es;
  };
  if (sh.opt.jacobian == "sensitivities")
    problem.jacobian = [&sh, &threads](const std::vector<double>& u, Eigen::MatrixXd& J) {
      Evaluation e = sh.objective.evaluate_unit_jacobian(u, J, threads());
      sh.note(e.cost);
      return e;
    };
  LocalSettings settings;
  settings.nlopt.max_evaluations = budget;
  settings.nlopt.xtol_rel = sh.opt.xtol_rel;
  settings.nlopt.ftol_abs = sh.opt.ftol_abs;
  settings.nlopt.initial_step = 0.1;
  settings.lm.max_iterations = std::max(1, budget);
  settings.lm.max_evaluations = std::max(budget, d + 2);
  settings.lm.step = 1e-2;
  settings.lm.min_step = 1e-3;
  settings.lm.adaptive = true;
  settings.lm.ftol_abs = sh.opt.ftol_abs;
  const LocalResult lr = make_local_optimizer(sh.opt.local, settings)->minimize(problem, u0);
  StartResult r;
  r.u_start = u0;
  r.evaluations = static_cast<int>(lr.evaluations);
  r.sensitivity_jacobians = lr.sensitivity_jacobians;
  r.u_best = lr.u_best;
  r.cost_best = lr.cost_best;
  r.termination = lr.termination;
  if (sh.opt.local == "lm")
    r.termination = lr.converged ? lr.termination
                    : ((sh.cancel && sh.cancel->load()) || sh.time_up()) ? "USER_STOP (interrupted or time budget)"
                                                                         : "NO_CONVERGENCE (evaluation budget reached)";
  return r;
}
}  // namespace

SearchResult run_search(const Objective& objective, const SearchOptions& opt, const std::atomic<bool>* cancel,
                        const std::function<void(const Progress&)>& progress) {
  check_jacobian_name(opt.jacobian);
  SearchResult out;
  out.options_used = opt;
  const int d = objective.transform().n_free();
  const long evals0 = objective.evaluations(), fails0 = objective.failures();
  Shared sh(objective, opt, cancel, progress);
  const std::vector<double> u_init = objective.transform().initial_unit();
  {
    const Evaluation e = objective.evaluate_unit(u_init);
    out.cost_initial = e.cost;
    if (!e.failed) out.ankle_rmse_initial_deg = ankle_rmse_deg(e);
  }
  sh.note(out.cost_initial);
  if (d == 0) {
    out.u_best = u_init;
    out.cost_final = out.cost_initial;
    out.termination = "CONVERGENCE (no free parameters)";
  } else if (opt.global == "lhs" || opt.global == "none") {
    const int n_starts = opt.global == "none" ? 1 : std::max(1, opt.starts);
    std::vector<std::vector<double>> starts{u_init};
    std::mt19937 rng(opt.seed);
    std::uniform_real_distribution<double> unif(0.0, 1.0);
    const int m = n_starts - 1;
    std::vector<std::vector<int>> perms(static_cast<std::size_t>(d));
    for (auto& p : perms) {
      p.resize(static_cast<std::size_t>(m));
      for (int i = 0; i < m; ++i) p[static_cast<std::size_t>(i)] = i;
      std::shuffle(p.begin(), p.end(), rng);
    }
    for (int i = 0; i < m; ++i) {
      std::vector<double> u(static_cast<std::size_t>(d));
      for (int k = 0; k < d; ++k) u[static_cast<std::size_t>(k)] = (perms[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] + unif(rng)) / m;
      starts.push_back(u);
    }
    // Screen the starts, then polish the best ones: each start's budget is fixed in advance, so
    // the result does not depend on thread timing.
    std::vector<double> start_cost(starts.size(), 0.0);
    start_cost[0] = out.cost_initial;
    detail::parallel_for(starts.size() - 1, opt.threads, [&](std::size_t i) {
      if (sh.stop()) { start_cost[i + 1] = std::numeric_limits<double>::infinity(); return; }
      start_cost[i + 1] = objective.evaluate_unit(starts[i + 1]).cost;
      sh.note(start_cost[i + 1]);
    });
    std::vector<std::size_t> order(starts.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return start_cost[a] < start_cost[b]; });
    // Polish in rounds, best screened starts first: each round takes as many starts as the budget
    // left gives full polishes (at least one in the first round), and a round starts only when the
    // previous one left budget for another full polish. A polish that converges early (Levenberg-
    // Marquardt typically stops after 15-40 evaluations) so hands its budget to further starts. The
    // evaluation counts of a round do not depend on thread timing, so neither does the result.
    const int total_threads = detail::thread_count(opt.threads);
    long remaining = std::max<long>(0, opt.max_evals - static_cast<long>(starts.size()));
    const long per = std::max(1, opt.local_max_evals);
    std::vector<StartResult> results;
    std::size_t next = 0;
    while (next < starts.size() && (results.empty() || !sh.stop())) {
      const long fit_in = results.empty() ? std::max<long>(1, remaining / per) : remaining / per;
      if (fit_in < 1) break;
      const std::size_t count = static_cast<std::size_t>(std::min<long>(fit_in, static_cast<long>(starts.size() - next)));
      const int budget = static_cast<int>(std::min<long>(per, std::max<long>(1, remaining / static_cast<long>(count))));
      std::vector<StartResult> round(count);
      // Threads the round's polishes leave idle evaluate a polish's Jacobian columns and its trial
      // steps' strides: a round of one polish (every reweighting round of a likelihood fit) gets them
      // all, and as a round's polishes finish, those still running share the freed threads.
      std::atomic<int> finished{0};
      const std::function<int()> share = [&finished, total_threads, count] {
        const int left = std::max(1, static_cast<int>(count) - finished.load());
        return std::max(1, total_threads / left);
      };
      detail::parallel_for(count, opt.threads, [&](std::size_t i) {
        round[i] = polish(sh, starts[order[next + i]], budget, share);
        round[i].cost_start = start_cost[order[next + i]];
        ++finished;
      });
      for (auto& r : round) {
        remaining -= r.evaluations;
        results.push_back(std::move(r));
      }
      next += count;
    }
    std::size_t best = 0;
    for (std::size_t i = 1; i < results.size(); ++i)
      if (results[i].cost_best < results[best].cost_best) best = i;
    out.starts = results;
    out.u_best = results[best].u_best;
    out.cost_final = results[best].cost_best;
    out.termination = results[best].termination;
    if (out.cost_final > out.cost_initial) {  // never report a point worse than the start
      out.u_best = u_init;
      out.cost_final = out.cost_initial;
    }
  } else {
    nlopt::algorithm g;
    if (opt.global == "crs2") g = nlopt::GN_CRS2_LM;
    else if (opt.global == "mlsl") g = nlopt::G_MLSL_LDS;
    else if (opt.global == "isres") g = nlopt::GN_ISRES;
    else throw std::invalid_argument("search.global: expected " + names_text(global_search_names()) + ", found '" + opt.global + "'");
    LocalProblem problem;
    problem.dimension = d;
    problem.evaluate = [&](const std::vector<double>& u) {
      Evaluation e = objective.evaluate_unit(u);
      sh.note(e.cost);
      return e;
    };
    problem.stop = [&] { return sh.stop(); };
    detail::NloptCallback ctx;
    ctx.problem = &problem;
    nlopt::opt o(g, static_cast<unsigned>(d));
    ctx.opt = &o;
    o.set_lower_bounds(std::vector<double>(static_cast<std::size_t>(d), 0.0));
    o.set_upper_bounds(std::vector<double>(static_cast<std::size_t>(d), 1.0));
    o.set_min_objective(detail::NloptCallback::call, &ctx);
    o.set_maxeval(std::max(10, opt.max_evals / 2));
    o.set_population(0);
    if (g == nlopt::G_MLSL_LDS) {
      if (opt.local == "lm") throw std::invalid_argument("search.local: lm cannot be MLSL's local optimizer (use bobyqa, sbplx or neldermead with global: mlsl)");
      nlopt::opt lo(detail::nlopt_local_algorithm(opt.local), static_cast<unsigned>(d));
      lo.set_xtol_rel(opt.xtol_rel);
      lo.set_maxeval(opt.local_max_evals);
      o.set_local_optimizer(lo);
    }
    nlopt::srand(opt.seed);
    std::vector<double> u = u_init;
    double f = 0.0;
    nlopt::result res;
    try { res = o.optimize(u, f); } catch (const nlopt::forced_stop&) { res = nlopt::FORCED_STOP; } catch (...) { res = nlopt::FAILURE; }
    StartResult gr;
    gr.u_start = u_init;
    gr.u_best = ctx.best_u.empty() ? u_init : ctx.best_u;
    gr.cost_best = ctx.best;
    gr.evaluations = static_cast<int>(ctx.evaluations);
    gr.termination = detail::nlopt_result_text(res);
    const int all_threads = detail::thread_count(opt.threads);
    StartResult pr = polish(sh, gr.u_best, opt.local_max_evals, [all_threads] { return all_threads; });
    out.starts = {gr, pr};
    const StartResult& b = pr.cost_best <= gr.cost_best ? pr : gr;
    out.u_best = b.u_best;
    out.cost_final = b.cost_best;
    out.termination = pr.termination;
  }
  out.interrupted = cancel && cancel->load();
  if (out.interrupted) out.termination = "USER_STOP (interrupted; best point so far kept)";
  out.values_best = objective.transform().to_values(out.u_best);
  out.evaluations = objective.evaluations() - evals0;
  out.failures = objective.failures() - fails0;
  for (const StartResult& r : out.starts) out.sensitivity_jacobians += r.sensitivity_jacobians;
  out.wall_s = std::chrono::duration<double>(Clock::now() - sh.start).count();
  return out;
}

ChannelFit fit_channels(const std::vector<std::shared_ptr<const StanceModel>>& models, const ParameterTransform& transform,
                        const ObjectiveOptions& objective, const SearchOptions& options, const std::atomic<bool>* cancel,
                        const std::function<void(const Progress&)>& progress, int max_rounds) {
  ChannelFit out;
  out.options = objective;
  const int nc = static_cast<int>(Channel::kCount);
  auto sigmas = [&](const ObjectiveOptions& o) {
    std::vector<double> v(static_cast<std::size_t>(nc), std::numeric_limits<double>::quiet_NaN());
    for (int c = 0; c < nc; ++c)
      if (o.channel(static_cast<Channel>(c)).use) v[static_cast<std::size_t>(c)] = o.channel(static_cast<Channel>(c)).sigma;
    return v;
  };
  out.sigma_rounds.push_back(sigmas(out.options));
  {
    const Objective obj(models, transform, out.options);
    out.search = run_search(obj, options, cancel, progress);
  }
  if (objective.weighting != "likelihood" || transform.n_free() == 0) {
    out.settled = true;  // nothing to reweight (a --fixed-from evaluation keeps the sigmas it was given)
    return out;
  }
  const long evals_first = out.search.evaluations, fails_first = out.search.failures;
  long evals = evals_first, fails = fails_first;
  double wall = out.search.wall_s;
  const double cost_initial_unit = out.search.cost_initial;
  for (int round = 0; round < max_rounds && !out.search.interrupted; ++round) {
    // New sigmas: each channel's RMSE at the best point, in the channel's sigma unit (deg, body weights).
    const Objective cur(models, transform, out.options);
    const Evaluation e = cur.evaluate_values(out.search.values_best);
    const std::vector<double> rmse = channel_rmse(e);
    ObjectiveOptions next = out.options;
    double change = 0.0;
    for (int c = 0; c < nc; ++c) {
      ChannelOptions& co = next.channel(static_cast<Channel>(c));
      if (!co.use || !std::isfinite(rmse[static_cast<std::size_t>(c)])) continue;
      double s = rmse[static_cast<std::size_t>(c)];
      if (c != static_cast<int>(Channel::Ankle)) {
        // Forces: RMSE in N over all trials; sigma in body weights of the first trial's subject (the
        // trials of one fit share the subject).
        s /= models.front()->trial().subject.mass * 9.81;
      }
      s = std::max(s, 1e-6 * co.sigma);
      change = std::max(change, std::abs(s / co.sigma - 1.0));
      co.sigma = s;
    }
    out.sigma_rounds.push_back(sigmas(next));
    if (change < 0.02) {
      out.settled = true;
      break;
    }
    out.options = next;
    // Polish from the best point with the new weights.
    std::vector<ParameterSpec> specs = transform.specs();
    for (std::size_t i = 0; i < specs.size(); ++i)
      if (!specs[i].fixed) specs[i].initial = out.search.values_best[i];
    const ParameterTransform t2(specs);
    const Objective obj(models, t2, out.options);
    SearchOptions so = options;
    so.global = "none";
    so.local = "lm";
    so.starts = 1;
    so.max_evals = std::max(options.local_max_evals, 2 * t2.n_free() + 4);
    SearchResult r = run_search(obj, so, cancel, progress);
    evals += r.evaluations;
    fails += r.failures;
    wall += r.wall_s;
    r.starts.insert(r.starts.begin(), out.search.starts.begin(), out.search.starts.end());
    out.search = std::move(r);
  }
  // Cost and the initial cost in the final sigmas' units, so that they compare.
  {
    const Objective fin(models, transform, out.options);
    const Evaluation e = fin.evaluate_unit(transform.initial_unit());
    out.search.cost_initial = e.cost;
    out.search.ankle_rmse_initial_deg = e.failed ? -1.0 : ankle_rmse_deg(e);
    out.search.cost_final = fin.evaluate_values(out.search.values_best).cost;
    (void)cost_initial_unit;
  }
  out.search.evaluations = evals;
  out.search.failures = fails;
  out.search.wall_s = wall;
  out.search.options_used = options;
  out.search.termination += out.settled ? "; channel weights settled" : "; channel weights still changing after the last round";
  return out;
}

}  // namespace gaitid::identify
