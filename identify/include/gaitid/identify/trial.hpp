#pragma once
/// \file trial.hpp
/// A gait trial in memory: what the kernel is driven with and compared against. SI units and the
/// model's sign conventions (see core/gait_model.hpp) throughout; readers convert at the boundary.
#include <map>
#include <string>
#include <vector>

#include "gaitid/core/gait_model.hpp"

namespace gaitid::identify {

struct Trial {
  std::string name;
  bool synthetic = false;
  std::string provenance;                 ///< how it was made or where it came from
  core::Anthropometry subject;
  std::vector<double> time;               ///< s, strictly increasing
  /// Measured coordinates by model coordinate name (rad or m), each time.size() long.
  std::map<std::string, std::vector<double>> coordinates;
  /// Coordinates in `coordinates` that no instrument measured, by name: how they were made (a constant,
  /// or a lab's {from: floor} toe extension computed from the model). Empty: every one measured (or
  /// simulated, on a synthetic trial). The diagnosis' metatarsal check uses only measured angles.
  std::map<std::string, std::string> derived;
  /// Measured net ankle moments acting on the foot (N m, + dorsiflexing), by side "r"/"l".
  std::map<std::string, std::vector<double>> ankle_moment;
  /// Measured vertical ground reaction force by side (N), optional.
  std::map<std::string, std::vector<double>> grf_y;
  /// Measured horizontal (forward, +x) ground reaction force on the foot by side (N), optional;
  /// inverse dynamics (tools/lab: gaitid/lab/inverse_dynamics.hpp) needs it with grf_y and cop_x.
  std::map<std::string, std::vector<double>> grf_x;
  /// Centre of pressure by side, in the model's world frame (m), optional. cop_x may be NaN while the
  /// foot is unloaded. cop_y absent: the COP lies on the floor (core::Model::floor_height).
  /// A lab that gives the plate moment about its origin instead gives cop_x = M_z / F_y on the floor.
  std::map<std::string, std::vector<double>> cop_x, cop_y;
  std::vector<double> belt_speed;         ///< m/s along x (negative: belt runs backwards), optional
  std::string stance_side = "r";
  double stance_start = 0.0, stance_end = 0.0;  ///< stance window: heel strike to toe off (s)
  bool orthosis = false;                  ///< walked with the AFO on the stance ankle

  /// Throws std::invalid_argument naming the field when sizes, times or the window are wrong.
  void validate() const;
  const std::vector<double>& coordinate(const std::string& name) const;
};

}  // namespace gaitid::identify
