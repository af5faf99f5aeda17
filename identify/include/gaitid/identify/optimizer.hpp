#pragma once
/// \file optimizer.hpp
/// identify/'s one optimizer interface (PINTS' Optimiser): a local minimiser on the unit box
/// [0, 1]^d behind LocalOptimizer, used by the search's polish (search.cpp), the report's profile
/// likelihood (profile_likelihood.cpp) and the diagnosis' refits (diagnose.cpp). Two families:
/// NLopt's derivative-free BOBYQA, SBPLX and Nelder-Mead on a scalar cost, and Levenberg-Marquardt on
/// the residual vector. The optimizer names a config may give are listed here and nowhere else.
///
/// To add a local optimizer: a LocalOptimizer subclass, its name in local_optimizer_names() and a
/// branch in make_local_optimizer() (src/optimizer.cpp).
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "gaitid/identify/objective.hpp"

namespace gaitid::identify {

/// A local minimisation on the unit box.
struct LocalProblem {
  int dimension = 0;
  /// The evaluation at u: `cost` is minimised; least-squares optimizers use `residuals` (cost must then be
  /// their RMSE, or any increasing function of their sum of squares).
  std::function<Evaluation(const std::vector<double>& u)> evaluate;
  /// Polled before each evaluation (may be empty): true ends the minimisation, keeping its best point.
  std::function<bool()> stop;
  /// Several independent points at once (may be empty: `evaluate` one after the other), in the order
  /// given; the result must not depend on how the points are shared among threads. Levenberg-Marquardt
  /// evaluates its Jacobian's columns through it.
  std::function<std::vector<Evaluation>(const std::vector<std::vector<double>>& us)> evaluate_batch;
  /// Levenberg-Marquardt only (may be empty): a Jacobian of the residuals on the unit box, column-major
  /// (residuals x dimension), to take the first step with instead of building one by finite
  /// differences: a neighbouring problem's LocalResult::jacobian (the next point of a profile, whose
  /// free coordinates are the same). Where no step along it lowers the cost, one is built at the start
  /// (that iteration not counted against max_iterations); a step along it never ends the polish as converged.
  std::vector<double> jacobian_hint;
  /// Levenberg-Marquardt only (may be empty): the evaluation at u and the residuals' Jacobian there
  /// (residuals x dimension) from one call (forward sensitivities, Objective::evaluate_unit_jacobian),
  /// used instead of forward differences; where it fails, or no step along it lowers the cost, one
  /// Jacobian by differences (the step, at least LmSettings::retry_step) is built at the same point.
  std::function<Evaluation(const std::vector<double>& u, Eigen::MatrixXd& J)> jacobian;
};

struct LocalResult {
  std::vector<double> u_best;      ///< the lowest cost evaluated (the start when nothing was evaluated)
  double cost_best = std::numeric_limits<double>::infinity();
  std::vector<double> u_returned;  ///< the point the algorithm returned (NLopt's x; LM's current point)
  double cost_returned = std::numeric_limits<double>::quiet_NaN();
  long evaluations = 0;
  int iterations = 0;              ///< Levenberg-Marquardt iterations (0 for NLopt)
  bool converged = false;          ///< a tolerance was met (not a budget or a stop)
  bool stopped = false;            ///< LocalProblem::stop or the evaluation budget ended it
  std::string termination;         ///< e.g. "CONVERGENCE (xtol_rel reached)", "NO_CONVERGENCE (evaluation budget reached)"
  /// Levenberg-Marquardt: the last whole Jacobian it stepped with (column-major, residuals x dimension;
  /// built at u_returned or at the point before the last accepted step, or the hint where it built none),
  /// for LocalProblem::jacobian_hint of a neighbouring problem; empty when none. Not for intervals: those
  /// take one built at the fit.
  std::vector<double> jacobian;
  int jacobians = 0;               ///< Levenberg-Marquardt: Jacobians built (differences or sensitivities)
  int sensitivity_jacobians = 0;   ///< ... of them by LocalProblem::jacobian
  bool failed_returned = false;    ///< Levenberg-Marquardt: the returned point's simulation failed (its cost a penalty)
  bool gave_up = false;            ///< Levenberg-Marquardt: stopped above LmSettings::give_up_above
};

/// NLopt's local algorithms.
struct NloptSettings {
  long max_evaluations = 200;      ///< at least 2 d + 2 is used (BOBYQA's interpolation set)
  double xtol_rel = 1e-4;          ///< on the unit-box coordinates; <= 0: unset
  double ftol_abs = 0.0;           ///< on the cost; <= 0: unset
  double initial_step = 0.1;       ///< unit-box coordinates, every direction
};

/// Levenberg-Marquardt on the residual vector.
struct LmSettings {
  int max_iterations = 10;
  long max_evaluations = 0;        ///< 0 = no limit besides the iterations
  /// Forward-difference step on the unit box. `adaptive`: the first Jacobian uses `step`, later
  /// ones the size of the last accepted step, clamped to [min_step, step]. A contact event that
  /// appears or vanishes puts small jumps into the cost; a Jacobian over 1 % of the box steps
  /// across them where one over 0.1 % reads a jump as a slope.
  double step = 1e-3, min_step = 1e-3;
  bool adaptive = false;
  /// When no step along the Jacobian lowers the cost, build it once more with this step (if larger)
  /// before giving up: a jump within `step` of the point makes the small-step Jacobian point nowhere.
  double retry_step = 0.0;
  double ftol_abs = 1e-5;          ///< stop when an accepted step lowers the RMSE by less (deg)
  /// Stop, as not worth polishing further, when after an accepted step along a Jacobian built at its
  /// point the cost lies above this level by more than the iterations left could take off at that
  /// step's gain (exact where no later step gains more). A profile point far above its interval's line
  /// needs only to be known to lie above it (diagnose_refit.cpp). Infinite: never.
  double give_up_above = std::numeric_limits<double>::infinity();
};

/// A local minimiser on the unit box.
class LocalOptimizer {
 public:
  virtual ~LocalOptimizer() = default;
  virtual std::string name() const = 0;
  /// Minimises from u0 (inside the box). Never throws for a failed evaluation (a penalised cost is an
  /// answer); an algorithm failure is a termination "FAILURE (...)".
  virtual LocalResult minimize(const LocalProblem& problem, const std::vector<double>& u0) const = 0;
};

/// NLopt's BOBYQA, SBPLX or Nelder-Mead.
class NloptLocal : public LocalOptimizer {
 public:
  /// Throws std::invalid_argument for another name.
  NloptLocal(const std::string& algorithm, const NloptSettings& settings);
  std::string name() const override { return algorithm_; }
  LocalResult minimize(const LocalProblem& problem, const std::vector<double>& u0) const override;
 private:
  std::string algorithm_;
  NloptSettings settings_;
};

/// Levenberg-Marquardt with a forward-difference Jacobian; a side whose simulation fails is replaced
/// by the other, and a step that runs into a failing simulation caps the next ones (src/least_squares.cpp).
class LevenbergMarquardt : public LocalOptimizer {
 public:
  explicit LevenbergMarquardt(const LmSettings& settings) : settings_(settings) {}
  std::string name() const override { return "lm"; }
  LocalResult minimize(const LocalProblem& problem, const std::vector<double>& u0) const override;
 private:
  LmSettings settings_;
};

/// Settings of both families; make_local_optimizer takes the one its name needs.
struct LocalSettings {
  NloptSettings nlopt;
  LmSettings lm;
};

/// bobyqa | sbplx | neldermead | lm. Throws std::invalid_argument naming the known ones.
std::unique_ptr<LocalOptimizer> make_local_optimizer(const std::string& name, const LocalSettings& settings);

/// The local optimizers (`search.local`): bobyqa, sbplx, neldermead, lm.
const std::vector<std::string>& local_optimizer_names();
/// The global searches (`search.global`): lhs (seeded Latin-hypercube multi-start), crs2, mlsl, isres
/// (NLopt), none (one polish from the initial point).
const std::vector<std::string>& global_search_names();
/// Levenberg-Marquardt's Jacobians (`search.jacobian`): differences, sensitivities.
const std::vector<std::string>& jacobian_names();
/// Throws std::invalid_argument "<where>search.jacobian: expected ..., found '<name>'" for a name
/// jacobian_names() does not hold.
void check_jacobian_name(const std::string& name, const std::string& where = "");
/// "a, b, c or d"
std::string names_text(const std::vector<std::string>& names);

}  // namespace gaitid::identify
