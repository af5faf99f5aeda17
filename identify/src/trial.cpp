#include "gaitid/identify/trial.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace gaitid::identify {

void Trial::validate() const {
  const std::string who = "trial '" + name + "'";
  if (time.size() < 4) throw std::invalid_argument(who + ": time: expected at least 4 samples, found " + std::to_string(time.size()));
  for (std::size_t i = 1; i < time.size(); ++i)
    if (!(time[i] > time[i - 1]))
      throw std::invalid_argument(who + ": time: expected strictly increasing, found t[" + std::to_string(i) +
                                  "] = " + std::to_string(time[i]) + " after " + std::to_string(time[i - 1]));
  auto check = [&](const std::string& field, const std::vector<double>& v) {
    if (v.size() != time.size())
      throw std::invalid_argument(who + ": " + field + ": expected " + std::to_string(time.size()) +
                                  " samples (one per time), found " + std::to_string(v.size()));
  };
  // The model interpolates every series with one spline over the whole trial: a NaN or inf anywhere
  // spreads into every compared and driven sample. Named by the column a trial CSV gives it.
  auto finite = [&](const std::string& column, const std::vector<double>& v) {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i])) {
        char b[160];
        std::snprintf(b, sizeof b, ": expected finite numbers, found %s at sample %zu (t = %.6g s)", std::isnan(v[i]) ? "nan" : v[i] > 0 ? "inf" : "-inf",
                      i, time[i]);
        throw std::invalid_argument(who + ": column " + column + b);
      }
  };
  for (std::size_t i = 0; i < time.size(); ++i)
    if (!std::isfinite(time[i])) throw std::invalid_argument(who + ": column time: expected finite numbers, found a non-finite time at sample " + std::to_string(i));
  for (const auto& [k, v] : coordinates) check("coordinates." + k, v);
  for (const auto& [k, v] : ankle_moment) check("ankle_moment." + k, v);
  for (const auto& [k, v] : grf_y) check("grf_y." + k, v);
  for (const auto& [k, v] : grf_x) check("grf_x." + k, v);
  for (const auto& [k, v] : cop_x) check("cop_x." + k, v);
  for (const auto& [k, v] : cop_y) check("cop_y." + k, v);
  if (!belt_speed.empty()) check("belt_speed", belt_speed);
  for (const auto& [k, v] : coordinates) finite(k, v);
  for (const auto& [k, v] : ankle_moment) finite("ankle_moment_" + k, v);
  for (const auto& [k, v] : grf_y) finite("grf_y_" + k, v);
  for (const auto& [k, v] : grf_x) finite("grf_x_" + k, v);
  finite("belt_speed", belt_speed);
  auto positive = [&](const char* field, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      char b[200];
      std::snprintf(b, sizeof b, ": expected a finite number > 0, found %g", v);
      throw std::invalid_argument(who + ": " + field + b);
    }
  };
  positive("subject_mass", subject.mass);
  positive("subject_height", subject.height);
  if (stance_side != "r" && stance_side != "l")
    throw std::invalid_argument(who + ": stance_side: expected r or l, found '" + stance_side + "'");
  if (!(stance_start >= time.front() && stance_end <= time.back() && stance_end > stance_start))
    throw std::invalid_argument(who + ": stance window [" + std::to_string(stance_start) + ", " +
                                std::to_string(stance_end) + "] s must lie inside the trial's time [" +
                                std::to_string(time.front()) + ", " + std::to_string(time.back()) + "] s");
  if (!ankle_moment.count(stance_side))
    throw std::invalid_argument(who + ": ankle_moment." + stance_side + ": the stance leg's ankle moment is missing");
}

const std::vector<double>& Trial::coordinate(const std::string& n) const {
  auto it = coordinates.find(n);
  if (it == coordinates.end()) {
    std::string have;
    for (const auto& [k, v] : coordinates) have += (have.empty() ? "" : ", ") + k;
    throw std::invalid_argument("trial '" + name + "': coordinate '" + n + "' is missing (the trial has: " + have + ")");
  }
  return it->second;
}

}  // namespace gaitid::identify
