#pragma once
// Writing a command's result files (fit.yaml, report.txt, plots) as one set: every file is written and
// fsync'd to a temporary beside its target first, so a failure or a full disk leaves the old set
// whole; then they are renamed into place with the set's main file (fit.yaml, diagnosis.yaml) last,
// so that file being new means the whole set is new. Temporaries are removed on every exit path
// (destructor). A target that is a symbolic link or not a regular file is refused, never replaced.
#include <string>
#include <utility>
#include <vector>

namespace gaitid::cli {

/// Throws std::runtime_error when `path` exists as a symbolic link or as something other than a
/// regular file (a folder, a device, a FIFO): writing there would replace the link or the node.
void check_output_target(const std::string& path);

/// Throws when `out` (a file, or a folder whose result files are named in `names`) is one of `inputs`.
void check_not_input(const std::string& out, const std::vector<std::string>& inputs, const std::vector<std::string>& names = {});

class ResultSet {
 public:
  explicit ResultSet(std::string dir) : dir_(std::move(dir)) {}
  ResultSet(const ResultSet&) = delete;
  ResultSet& operator=(const ResultSet&) = delete;
  ~ResultSet();
  /// Stages `text` as `name` in the folder (written to its temporary at once).
  void add(const std::string& name, const std::string& text);
  /// `name` is not part of this set: an earlier run's file of that name in the folder is removed at
  /// commit, before `main` is renamed into place (so that no result of another run stays beside it).
  void retire(const std::string& name);
  /// Renames every staged file into place and removes the retired ones, `main` (one of the names) last.
  void commit(const std::string& main);

 private:
  std::string dir_;
  std::vector<std::pair<std::string, std::string>> staged_;  ///< target, temporary
  std::vector<std::string> retired_;                          ///< targets to remove at commit
};

}  // namespace gaitid::cli
