#pragma once
/// \file stance_windows.hpp
/// Stance windows of a lab trial and the trials cut from them: the complete windows of an event
/// detection, the ones a spec selects (stance / strides / window), and one identify::Trial per window
/// with spec.pad_s of the recording kept on either side.
#include <string>
#include <vector>

#include "gaitid/core/gait_model.hpp"
#include "gaitid/identify/trial.hpp"
#include "gaitid/io/events.hpp"
#include "gaitid/io/opensim.hpp"
#include "gaitid/lab/trial_spec.hpp"

namespace gaitid::lab {

/// The complete windows (both heel strike and toe off inside the recording).
Windows complete_windows(const std::vector<io::StanceWindow>& w);

/// The stance windows the spec selects among the stance side's complete windows `all` (found in
/// `source`, for messages): spec.window (the first heel strike inside it) or spec.strides.
Windows select_windows(const SpecContext& cx, const TrialSpec& s, const Windows& all, const std::string& source);

/// The samples of `full` in [a, b] (1e-9 s slack), every series cut alike.
identify::Trial crop(const identify::Trial& full, double a, double b);

/// One validated Trial per window: the window snapped to the trial's samples inside it, pad_s kept
/// around it (all of the recording with pad_s < 0); several windows are named <name>_stride<k>.
std::vector<identify::Trial> cut_windows(const SpecContext& cx, const TrialSpec& s, const identify::Trial& full,
                                         const Windows& windows);

/// trial.events: markers. Complete stance windows of one foot from its heel and toe (or metatarsal)
/// marker trajectories (x forward, y up); the belt speed used (estimated from the low heel unless
/// trial.belt_speed gives a number) goes to *belt.
Windows stance_from_markers(const SpecContext& cx, const TrialSpec& s, const std::vector<double>& time,
                            const std::vector<core::Vec2>& heel, const std::vector<core::Vec2>& toe, const std::string& side,
                            double* belt);

/// How trial.events: markers detected the windows, for the summary.
std::string marker_events_text(const TrialSpec& s);

/// The belt speed from a heel marker: its median x velocity over the middle half of the windows (NaN: none).
double belt_from_heel(const io::TrcData& trc, const std::string& label, const Windows& windows);

}  // namespace gaitid::lab
