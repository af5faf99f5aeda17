#pragma once
// Internal to the lab-trial library: what every format loader does alike (not installed).
#include <string>

#include "gaitid/core/gait_model.hpp"
#include "gaitid/lab/trial_formats.hpp"

namespace gaitid::lab::detail {

/// The path of trial.files.<role>, which must exist.
std::string must_file(const SpecContext& cx, const TrialSpec& s, const std::string& role);
/// The spec's subject (mass, height, and the segment lengths it gives) into `a`.
void apply_subject(const TrialSpec& s, core::Anthropometry& a);
/// Subject, segment and sphere facts for the summary (sum may be null).
void describe_subject(const core::Anthropometry& a, TrialSummary* sum);

}  // namespace gaitid::lab::detail
