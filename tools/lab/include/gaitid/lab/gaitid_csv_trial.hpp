#pragma once
// identify::Trial <-> gaitid's own CSV layout (tools/io/README.md).
#include <string>

#include "gaitid/identify/trial.hpp"

namespace gaitid::lab {
identify::Trial read_trial_csv(const std::string& path);
void write_trial_csv(const std::string& path, const identify::Trial& trial, const std::string& command);
}  // namespace gaitid::lab
