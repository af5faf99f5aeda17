#include "cmd_inspect.hpp"

#include <cstdio>
#include <iostream>
#include <sstream>

#include "config.hpp"
#include "lab_trial.hpp"

namespace gaitid::cli {

int cmd_inspect(const std::string& target, const std::string& out, const std::vector<std::string>& overrides) {
  Config c = load_config(target, overrides);
  TrialSummary sum;
  const auto trials = load_trials(c.trial_spec, &sum);
  std::ostringstream o;
  o << "format: " << sum.format << "\n";
  for (const auto& [k, v] : sum.files) o << "file " << k << ": " << v << "\n";
  for (const auto& [k, v] : sum.facts) o << k << ": " << v << "\n";
  o << "stance windows (" << sum.stance_source << "):\n";
  for (const auto& [side, w] : sum.stance) {
    o << "  " << side << ":";
    for (const auto& x : w) o << " [" << x[0] << ", " << x[1] << "]";
    o << "\n";
  }
  for (const auto& g : sum.gaps) o << "gap: " << g << "\n";
  for (const auto& n : sum.notes) o << "note: " << n << "\n";
  for (const auto& t : trials)
    o << "trial " << t.name << ": " << t.time.size() << " samples " << t.time.front() << "-" << t.time.back()
      << " s, stance " << t.stance_side << " " << t.stance_start << "-" << t.stance_end << " s, belt "
      << (t.belt_speed.empty() ? 0.0 : t.belt_speed[t.belt_speed.size() / 2]) << " m/s\n";
  std::cout << o.str();
  (void)out;
  return 0;
}

}  // namespace gaitid::cli
