#pragma once
/// \file diagnose_detail.hpp
/// What diagnose.cpp, diagnose_refit.cpp and diagnose_text.cpp share (internal).
#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "gaitid/identify/diagnose.hpp"
#include "gaitid/identify/optimizer.hpp"

namespace gaitid::identify::detail {

constexpr double kDeg = M_PI / 180.0;

inline double sumsq(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return s;
}
inline double rms(const std::vector<double>& v) { return v.empty() ? 0.0 : std::sqrt(sumsq(v) / static_cast<double>(v.size())); }

inline std::string fmt(double v, int prec = 4) {
  char b[64];
  if (!std::isfinite(v)) return v > 0 ? "inf" : (v < 0 ? "-inf" : "nan");
  if (v != 0.0 && (std::abs(v) >= 1e5 || std::abs(v) < 1e-3)) std::snprintf(b, sizeof b, "%.*g", prec, v);
  else std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

/// The inner polish of the profile and of the baseline (Levenberg-Marquardt, optimizer.hpp).
LocalResult polish_lm(const Objective& obj, std::vector<double> u, int max_iter, const std::atomic<bool>* cancel);

/// One candidate refitted along its profile (diagnose_refit.cpp).
struct Refit {
  std::shared_ptr<Objective> objective;  ///< baseline parameters + the extension, all free
  std::vector<double> values_best;       ///< at the best profile point
  double cost_best = 0;
  std::vector<double> grid, profile;     ///< extension value (model units), best RMSE there, sorted
  double value = 0, ci_lo = 0, ci_hi = 0;  ///< model units, from the profile
  long evaluations = 0;
  double wall_s = 0;
};

Refit refit_candidate(const std::vector<std::shared_ptr<const StanceModel>>& fit, const std::vector<ParameterSpec>& base_specs,
                      const std::vector<double>& base_values, const Extension& e, double off_user,
                      const ObjectiveOptions& oo, const SearchOptions& so_in, int grid_points, int n_params_total,
                      std::size_t n_residuals, const std::atomic<bool>* cancel);

}  // namespace gaitid::identify::detail
