#pragma once
/// \file trial_formats.hpp
/// The trial formats gaitid reads, one loader per format, registered in one table
/// (src/trial_formats.cpp): gaitid_csv, opensim, moore2015, gatk2d. A format gives its file roles,
/// its default column mapping (the TrialSpec a config starts from) and its loader: files -> one
/// identify::Trial per selected stance window. To add a format: a src/format_<name>.cpp with a
/// `TrialFormat <name>_format()` and one row in the table (ARCHITECTURE.md).
#include <string>
#include <vector>

#include "gaitid/identify/trial.hpp"
#include "gaitid/lab/trial_spec.hpp"

namespace gaitid::lab {

struct TrialFormat {
  std::string name;
  std::string description;               ///< one line, for messages and the README
  std::vector<std::string> roles;        ///< keys of trial.files (empty: the format takes trial.file / trial.files: [..])
  /// Puts the format's default mapping into a spec whose `format` is this one (columns, moments, GRF,
  /// markers, pelvis reference, belt mode); the config's own keys are read on top of it.
  void (*defaults)(TrialSpec& spec) = nullptr;
  /// Consistency of a parsed spec with this format (throws through SpecContext::fail naming the key);
  /// may be null.
  void (*check)(const SpecContext& cx, const TrialSpec& spec) = nullptr;
  /// Reads the files: one validated Trial per selected stance window; `summary` (may be null) gets what
  /// was read and derived.
  std::vector<identify::Trial> (*load)(const SpecContext& cx, const TrialSpec& spec, TrialSummary* summary) = nullptr;
};

/// Every format, in the order messages list them.
const std::vector<TrialFormat>& trial_formats();
/// The names, in table order.
std::vector<std::string> trial_format_names();
/// The format of that name, or nullptr.
const TrialFormat* find_trial_format(const std::string& name);

/// One Trial per selected stride, validated. Throws std::runtime_error naming the file and what is wrong.
std::vector<identify::Trial> load_trials(const TrialSpec& spec, TrialSummary* summary = nullptr);

}  // namespace gaitid::lab
