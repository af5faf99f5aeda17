#pragma once
/// \file replay.hpp
/// Kinematic replay (the source's "Reader" check): every coordinate of the model follows the trial
/// (cubic splines through the samples, as the forward model drives them) and, at each instant, each
/// contact sphere's penetration into the floor and the slip of its contact point against the belt
/// are measured. A consistent trial neither sinks its feet into the floor nor slides the stance foot.
/// No file I/O.
#include <string>
#include <vector>

#include "gaitid/identify/trial.hpp"

namespace gaitid::lab {

struct ReplayWindow {
  std::string side = "r";  ///< "r" or "l"
  double start = 0.0, end = 0.0;  ///< s
};

struct ReplayOptions {
  /// Stance windows to examine; empty = the trial's own stance window.
  std::vector<ReplayWindow> windows;
  double dt = 1e-3;            ///< s between evaluated instants
  double floor_height = 0.0;   ///< m (core::Model::floor_height)
};

struct SphereReplay {
  std::string name;                ///< heel_r, metatarsal_r, toe_r, ...
  double max_penetration_mm = 0;   ///< deepest penetration over the whole trial (< 0: never touched; its closest approach)
  double t_max_penetration = 0;    ///< s
};

struct WindowReplay {
  ReplayWindow window;
  double max_penetration_mm = 0;   ///< deepest penetration of this foot's spheres inside the window
  std::string deepest_sphere;
  /// Largest slip of a contact point relative to the belt within one uninterrupted contact of a
  /// sphere inside the window: |integral of (v_x of the material point at the sphere's lowest
  /// point - belt speed) dt| (mm). A sphere that rolls without slipping does not count.
  double max_slide_mm = 0;
  std::string sliding_sphere;
  double contact_fraction = 0;     ///< share of the window in which at least one sphere of the foot touches
};

struct ReplayResult {
  std::vector<SphereReplay> spheres;
  std::vector<WindowReplay> windows;
  double max_penetration_mm = 0;   ///< over the windows' feet
  double max_slide_mm = 0;         ///< over the windows
};

/// Throws std::invalid_argument (naming the coordinate or window) when a model coordinate is not
/// in the trial or a window lies outside its time.
ReplayResult replay(const identify::Trial& trial, const ReplayOptions& options = {});

}  // namespace gaitid::lab
