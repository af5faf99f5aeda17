#pragma once
/// \file nlopt_adapter.hpp
/// identify/'s bridge to NLopt (internal): algorithm names, result names, and the callback that runs a
/// LocalProblem's evaluation (polling its stop first, counting, keeping the best point). Used by the
/// local optimizers (optimizer.cpp) and the search's global algorithms (search.cpp).
#include <nlopt.hpp>

#include <limits>
#include <string>
#include <vector>

#include "gaitid/identify/optimizer.hpp"

namespace gaitid::identify::detail {

/// bobyqa, sbplx, neldermead -> NLopt's algorithm; throws std::invalid_argument for another name.
nlopt::algorithm nlopt_local_algorithm(const std::string& name);
/// "CONVERGENCE (xtol_rel reached)", "NO_CONVERGENCE (evaluation budget reached)", ...
std::string nlopt_result_text(nlopt::result r);
bool nlopt_converged(nlopt::result r);

/// The objective NLopt calls: polls problem.stop (then forces NLopt to stop after this evaluation),
/// evaluates, counts and keeps the lowest cost.
struct NloptCallback {
  const LocalProblem* problem = nullptr;
  nlopt::opt* opt = nullptr;
  long evaluations = 0;
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_u;
  static double call(const std::vector<double>& u, std::vector<double>& grad, void* data);
};

}  // namespace gaitid::identify::detail
