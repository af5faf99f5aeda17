#include "gaitid/lab/trial_formats.hpp"

#include <iostream>

namespace gaitid::lab {

// The formats, one file each (format_<name>.cpp).
TrialFormat gaitid_csv_format();
TrialFormat opensim_format();
TrialFormat moore2015_format();
TrialFormat gatk2d_format();
TrialFormat c3d_format();

const std::vector<TrialFormat>& trial_formats() {
  // The one table of formats: a new format is a format_<name>.cpp and a row here.
  static const std::vector<TrialFormat> formats = {gaitid_csv_format(), opensim_format(), moore2015_format(), gatk2d_format(),
                                                     c3d_format()};
  return formats;
}

std::vector<std::string> trial_format_names() {
  std::vector<std::string> names;
  for (const auto& f : trial_formats()) names.push_back(f.name);
  return names;
}

const TrialFormat* find_trial_format(const std::string& name) {
  for (const auto& f : trial_formats())
    if (f.name == name) return &f;
  return nullptr;
}

std::vector<identify::Trial> load_trials(const TrialSpec& s, TrialSummary* sum) {
  SpecContext cx{s.config_path};
  if (sum) sum->format = s.format;
  const TrialFormat* f = find_trial_format(s.format);
  if (!f) cx.fail("trial.format", "no loader for format '" + s.format + "'");
  if (sum) return f->load(cx, s, sum);
  TrialSummary own;  // without a summary, the warnings go to stderr
  auto trials = f->load(cx, s, &own);
  for (const auto& w : own.warnings) std::cerr << "gaitid: warning: " << w << "\n";
  return trials;
}

}  // namespace gaitid::lab
