#include "gaitid/identify/trial.hpp"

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
  for (const auto& [k, v] : coordinates) check("coordinates." + k, v);
  for (const auto& [k, v] : ankle_moment) check("ankle_moment." + k, v);
  for (const auto& [k, v] : grf_y) check("grf_y." + k, v);
  for (const auto& [k, v] : grf_x) check("grf_x." + k, v);
  for (const auto& [k, v] : cop_x) check("cop_x." + k, v);
  for (const auto& [k, v] : cop_y) check("cop_y." + k, v);
  if (!belt_speed.empty()) check("belt_speed", belt_speed);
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
