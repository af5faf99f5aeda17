// Format gaitid_csv: trials gaitid wrote itself (gaitid simulate), one stance window per file
// (tools/io/README.md); trial.file: X or trial.files: [X, Y].
#include <filesystem>

#include "format_common.hpp"
#include "gaitid/lab/gaitid_csv_trial.hpp"

namespace gaitid::lab {

namespace {
namespace fs = std::filesystem;

std::vector<identify::Trial> load(const SpecContext& cx, const TrialSpec& s, TrialSummary* sum) {
  std::vector<identify::Trial> out;
  if (s.csv_files.empty()) cx.fail("trial.file", "no trial file given");
  for (const auto& f : s.csv_files) {
    if (!fs::exists(f)) cx.fail("trial.file", "'" + f + "' does not exist");
    out.push_back(read_trial_csv(f));
    if (sum) sum->files.push_back({"trial", f});
  }
  return out;
}
}  // namespace

TrialFormat gaitid_csv_format() {
  TrialFormat f;
  f.name = "gaitid_csv";
  f.description = "gaitid's own trial CSV (gaitid simulate), one stance window per file";
  f.load = load;
  return f;
}

}  // namespace gaitid::lab
