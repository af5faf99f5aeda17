#pragma once
// The few sagittal-plane dimensions gaitid needs from an OpenSim 4 model file (.osim): where the
// hip, knee, ankle and metatarsal joints sit in their parent bodies, and the bodies' total mass.
// Not a general .osim reader: it looks up the named joints' parent offset frames and, for the
// CustomJoint knee, the translation splines of the knee coordinate (a text scan, not an XML parser).
// gaitid's only .osim reader: the lab-trial loader (tools/lab, format opensim) and the inverse-
// dynamics comparison (tools/lab/lab_compare) both use it.
#include <string>
#include <vector>

namespace gaitid::io {

/// A function of one joint coordinate given at knots, linear between them and held beyond the
/// first and last knot (how gaitid reads an OpenSim SimmSpline's knots).
struct KnotFunction {
  std::vector<double> x;  ///< knots (rad), increasing
  std::vector<double> y;  ///< values at the knots (m, the spline's <scale> applied)
  double operator()(double q) const;
};

/// One leg's joint placements (m, in the parent body's frame).
struct OsimLeg {
  double hip_x = 0, hip_y = 0;     ///< hip joint centre in the pelvis frame
  KnotFunction knee_tx, knee_ty;   ///< tibia origin in the femur frame against the knee angle (translation1, translation2)
  double ankle_y = 0;              ///< ankle joint in the tibia frame (negative: below the tibia origin)
  double mtp_x = 0, mtp_y = 0;     ///< metatarsal joint in the talus (ankle) frame: subtalar + mtp offsets
};

struct OsimModel {
  std::string source;
  OsimLeg r, l;
  double total_mass = 0;  ///< sum of the bodies' <mass> (kg)
};

/// Reads hip_*, knee_*, ankle_*, subtalar_* and mtp_* of both legs. Throws ReadError naming the file,
/// the joint or element, what was expected and what was found.
OsimModel read_osim(const std::string& path);

}  // namespace gaitid::io
