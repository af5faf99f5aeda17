#pragma once
// `gaitid inspect CONFIG|FILE [--out FILE.yaml] [--strict] [--export DIR]`: what a trial holds and whether its kinematics
// are consistent (replay), or what a bare lab file holds.
#include <string>
#include <vector>

namespace gaitid::cli {
struct InspectOptions {
  bool strict = false;     ///< refuse a truncated C3D file (a config: trial.strict)
  std::string export_dir;  ///< a .c3d file: write DIR/markers.csv and DIR/plates.csv
};
/// Prints the summary on stdout; writes YAML atomically when out is not empty. Returns the exit code;
/// throws std::runtime_error naming the file on bad input.
int cmd_inspect(const std::string& target, const std::string& out, const std::vector<std::string>& overrides,
                const InspectOptions& options = {});
}  // namespace gaitid::cli
