#include "gaitid/lab/trial_formats.hpp"

#include <algorithm>
#include <cstdio>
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

namespace {
/// Trial::derived: the coordinates the spec computes ({from: floor}) and those constant over the file
/// (a {constant: X} mapping, or a format's default for a joint it does not measure).
void mark_derived(const TrialSpec& s, std::vector<identify::Trial>& trials) {
  for (auto& t : trials)
    for (const auto& [name, v] : t.coordinates) {
      const auto m = s.columns.find(name);
      if (m != s.columns.end() && m->second.from_floor) {
        t.derived[name] = "computed from the model: the toe extension that keeps the toe sphere out of the floor (trial.columns." + name +
                          ": {from: floor})";
      } else if (!v.empty() && std::all_of(v.begin(), v.end(), [&](double x) { return x == v.front(); })) {
        char b[64];
        std::snprintf(b, sizeof b, "%g", v.front());
        t.derived[name] = std::string("a constant (") + b + ")";
      }
    }
}
}  // namespace

std::vector<identify::Trial> load_trials(const TrialSpec& s, TrialSummary* sum) {
  SpecContext cx{s.config_path};
  if (sum) sum->format = s.format;
  const TrialFormat* f = find_trial_format(s.format);
  if (!f) cx.fail("trial.format", "no loader for format '" + s.format + "'");
  std::vector<identify::Trial> trials;
  if (sum) {
    trials = f->load(cx, s, sum);
  } else {
    TrialSummary own;  // without a summary, the warnings go to stderr
    trials = f->load(cx, s, &own);
    for (const auto& w : own.warnings) std::cerr << "gaitid: warning: " << w << "\n";
  }
  mark_derived(s, trials);
  return trials;
}

}  // namespace gaitid::lab
