#pragma once
/// \file least_squares.hpp
/// identify/'s Levenberg-Marquardt on the residual vector in the unit box (internal): the local
/// polish of the search (`search.local: lm`), of the diagnosis' baseline and of its profiles.
#include <atomic>
#include <functional>
#include <vector>

#include "gaitid/identify/objective.hpp"

namespace gaitid::identify::detail {

struct LmOptions {
  int max_iterations = 10;
  long max_evaluations = 0;     ///< 0 = no limit besides the iterations
  /// Forward-difference step on the unit box. `adaptive`: the first Jacobian uses `step`, later
  /// ones the size of the last accepted step, clamped to [min_step, step]. A contact event that
  /// appears or vanishes puts small jumps into the cost; a Jacobian over 1 % of the box steps
  /// across them where one over 0.1 % reads a jump as a slope.
  double step = 1e-3, min_step = 1e-3;
  bool adaptive = false;
  /// When no step along the Jacobian lowers the cost, build it once more with this step (if larger)
  /// before giving up: a jump within `step` of the point makes the small-step Jacobian point nowhere.
  double retry_step = 0.0;
  double ftol_abs = 1e-5;        ///< stop when an accepted step lowers the RMSE by less (deg)
};

struct LmResult {
  std::vector<double> u;
  double cost = 0;
  long evaluations = 0;
  int iterations = 0;
  bool converged = false;  ///< the last accepted step gained less than ftol_abs, or no step lowered the cost
  bool stopped = false;    ///< cancel / stop() / evaluation budget
};

/// `evaluate` (may be empty: objective.evaluate_unit) lets a caller count and observe evaluations;
/// `stop` (may be empty) is polled before each evaluation.
LmResult levenberg_marquardt(const Objective& objective, std::vector<double> u, const LmOptions& options,
                             const std::function<Evaluation(const std::vector<double>&)>& evaluate = {},
                             const std::function<bool()>& stop = {});

}  // namespace gaitid::identify::detail
