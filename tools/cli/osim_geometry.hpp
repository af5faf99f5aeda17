#pragma once
// The few sagittal-plane dimensions gaitid needs from an OpenSim 4 model file (.osim): where the
// hip, knee, ankle and metatarsal joints sit in their parent bodies. Not a general .osim reader:
// it looks up the named joints' parent offset frames and, for a CustomJoint knee, the
// translation splines of the knee coordinate.
#include <string>
#include <vector>

namespace gaitid::cli {

struct OsimLeg {
  double hip_x = 0, hip_y = 0;          ///< hip joint centre in the pelvis frame (m)
  std::vector<double> knee_q, knee_tx, knee_ty;  ///< knee angle knots (rad) and tibia origin in the femur (m, scaled)
  double ankle_y = 0;                   ///< ankle joint below the tibia origin (m, negative)
  double mtp_x = 0, mtp_y = 0;          ///< metatarsal joint in the talus (ankle) frame (m)
  /// Femur length at knee angle q (rad): |tibia origin| from the knee splines (linear between knots).
  double thigh_length(double q) const;
};

struct OsimGeometry {
  std::string source;
  OsimLeg r, l;
  double total_mass = 0;  ///< sum of <mass> of the bodies (kg)
};

/// Throws std::runtime_error naming the file and the joint or element that is missing.
OsimGeometry read_osim_geometry(const std::string& path);

}  // namespace gaitid::cli
