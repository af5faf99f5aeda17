#pragma once
// Gait events (stance windows) from a vertical force series.
#include <string>
#include <vector>

namespace gaitid::io {

struct StanceOptions {
  double on_threshold = 20.0;   ///< N: contact starts when the force rises through this
  double off_threshold = 10.0;  ///< N: contact ends when the force falls through this
  double min_duration = 0.1;    ///< s: shorter contacts are dropped (noise)
  double min_gap = 0.05;        ///< s: contacts separated by a shorter dip are merged
  /// false: start = time of the first sample at/above on_threshold, end = time of the first
  /// sample below off_threshold. true: linearly interpolated threshold crossing times.
  bool interpolate = false;
};

struct StanceWindow {
  double start = 0;            ///< s, crossing time (linear interpolation between samples)
  double end = 0;              ///< s
  std::size_t first = 0;       ///< first sample at or above on_threshold
  std::size_t last = 0;        ///< last sample above off_threshold
  bool starts_in_contact = false;  ///< the series begins loaded: start is the first sample
  bool ends_in_contact = false;    ///< the series ends loaded: end is the last sample
  bool complete() const { return !starts_in_contact && !ends_in_contact; }
  double duration() const { return end - start; }
};

/// Threshold with hysteresis. time must be increasing and of the size of force; NaN force counts
/// as unloaded. Throws std::invalid_argument on inconsistent input.
std::vector<StanceWindow> detect_stance(const std::vector<double>& time,
                                        const std::vector<double>& vertical_force,
                                        const StanceOptions& options = {});

/// Heel-strike / toe-off times of complete windows (convenience).
std::vector<double> heel_strikes(const std::vector<StanceWindow>& w);
std::vector<double> toe_offs(const std::vector<StanceWindow>& w);

}  // namespace gaitid::io
