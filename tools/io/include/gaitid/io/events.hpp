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

/// Stance from foot-marker kinematics, for trials without force (the marker-only case).
struct MarkerStanceOptions {
  /// Horizontal velocity of the floor under the foot (m/s, along the same axis as the markers'
  /// horizontal coordinate): the treadmill belt's, 0 overground. NaN: estimated as the median
  /// heel-marker velocity over the samples in which the heel is low (a foot on the floor moves with it).
  double belt_speed = 0.0;
  /// A marker is low while its height is within this of the lowest height it reaches in the
  /// recording (m): heel strike is the heel marker's downward crossing, toe off the toe marker's
  /// upward crossing (linear interpolation between samples; of whichever of the height and speed
  /// conditions holds last at touch-down and first fails at lift-off).
  /// (A heel marker's stance height drifts by 1-2 cm over stance: subject01's rises 12 mm.)
  double heel_height = 0.025;
  double toe_height = 0.015;
  /// ... and while it moves with the floor: |horizontal velocity - belt_speed| below this (m/s;
  /// central differences). Keeps a low swing foot (toe clearance is 1-2 cm, passed at 3-5 m/s)
  /// out of stance; it must exceed the belt speed, since a treadmill heel lands at rest in the lab.
  double speed_tolerance = 1.5;
  double min_duration = 0.2;   ///< s: shorter contacts are dropped
  double min_gap = 0.05;       ///< s: contacts separated by a shorter lift are merged
};

/// Stance windows of one foot from its heel and toe (or metatarsal) markers: the foot is down from
/// the heel's touch-down (heel low and moving with the floor) to the toe's lift-off (toe low and
/// moving with the floor), i.e. while the heel or the toe is down. x is horizontal, y the height
/// (m, any constant offset); NaN samples count as not down. A window that touches the start or end
/// of the recording is flagged (StanceWindow::complete() false). Throws std::invalid_argument on
/// inconsistent sizes, non-increasing time or fewer than 3 samples.
std::vector<StanceWindow> detect_stance_markers(const std::vector<double>& time, const std::vector<double>& heel_x,
                                                const std::vector<double>& heel_y, const std::vector<double>& toe_x,
                                                const std::vector<double>& toe_y, const MarkerStanceOptions& options = {},
                                                double* belt_speed_used = nullptr);

/// Heel-strike / toe-off times of complete windows (convenience).
std::vector<double> heel_strikes(const std::vector<StanceWindow>& w);
std::vector<double> toe_offs(const std::vector<StanceWindow>& w);

}  // namespace gaitid::io
