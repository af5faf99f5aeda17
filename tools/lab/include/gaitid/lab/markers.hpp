#pragma once
/// \file markers.hpp
/// From sagittal marker (or virtual joint-centre) trajectories to model quantities: joint angles
/// with the source study's definitions, segment lengths, foot geometry, contact-sphere radii and an
/// Anthropometry that core::build_gait_model accepts. No file I/O: the readers fill SagittalMarkers.
///
/// Angles (thesis 4.1.2, eqs. 4.1-4.6 and its readc3d script, Appendix V.A), as absolute segment
/// angles in the world, counter-clockwise +, x forward, y up:
///   theta_thigh = angle of hip -> knee from the downward vertical,   atan2(dx, -dy)
///   theta_shank = angle of knee -> ankle from the downward vertical, atan2(dx, -dy)
///   theta_foot  = gamma, angle of heel -> metatarsal from the horizontal, atan2(dy, dx), minus
///                 AngleOptions::{right,left}.foot_line_angle
///   theta_toes  = epsilon, angle of metatarsal -> toe tip from the horizontal, minus toe_line_angle
///   theta_hat   = angle of (lumbar pin) -> mid-shoulders from the upward vertical, atan2(-dx, dy)
/// and the model coordinates (core/gait_model.hpp conventions):
///   pelvis_tx, pelvis_ty = hip centre (mean of both sides' hip centres when both are given: PELO)
///   pelvis_rot = 0 (the source drives the pelvis rotation as "always null")
///   hip  = theta_thigh                   (eq. 4.1; the script's  A11 = -atan(dx/dy), flexion +)
///   knee = theta_shank - theta_thigh     (eq. 4.2 phi = alpha + beta with the figure's unsigned angles;
///                                         the script's A14, flexion -)
///   ankle = theta_foot - theta_shank     (eq. 4.3 delta = gamma - beta; 0 with the sole perpendicular
///                                         to the shank, dorsiflexion +)
///   mtp  = theta_toes - theta_foot       (eq. 4.4 psi = epsilon - gamma; toe extension +)
///   lumbar = theta_hat                   (eqs. 4.5-4.6; the script's A35 = pi - atan(dx/dy) = lumbar + pi)
/// The script's atan of a slope equals these atan2 forms while the segments stay within 90 degrees of
/// their reference direction; atan2 is used so that no branch flips in between. Joint differences are
/// wrapped to (-pi, pi].
#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "gaitid/core/gait_model.hpp"

namespace gaitid::lab {

/// Sagittal marker trajectories: x forward, y up (m). NaN = missing sample.
struct SagittalMarkers {
  std::vector<double> time;  ///< s, strictly increasing
  std::map<std::string, std::vector<Eigen::Vector2d>> points;

  /// Throws std::invalid_argument naming the marker whose length differs from time's, or a bad time.
  void validate() const;
  /// Trajectory of a role: one marker name, or several joined by '+' (their mean, e.g.
  /// "R.Toe.Lat+R.Toe.Med"); a sample is NaN when any of them is. Throws std::invalid_argument
  /// naming the missing marker and listing the markers present.
  std::vector<Eigen::Vector2d> trajectory(const std::string& role) const;
  bool has(const std::string& role) const;
};

/// Which marker (or virtual joint centre) plays which role on one leg; empty = not available.
/// Each entry may join several marker names with '+' (their mean is used).
struct LegMarkerRoles {
  std::string hip;         ///< hip joint centre (or the greater trochanter)
  std::string knee;        ///< knee joint centre (or the lateral femoral epicondyle)
  std::string ankle;       ///< ankle joint centre (or the lateral malleolus)
  std::string heel;        ///< heel marker
  std::string metatarsal;  ///< metatarsal head marker
  std::string toe_tip;     ///< toe-tip marker (the source's added R/LTOETIP)
};

struct MarkerRoles {
  LegMarkerRoles right, left;
  std::string shoulders;  ///< gleno-humeral point: one marker or "RHUP+LHUP" (eq. 4.6)

  const LegMarkerRoles& side(const std::string& s) const;  ///< "r" or "l"
  /// GaitAnalysisToolKit's 2-D right-leg set (gatk_2d/rawdata.txt): RSHO, RGTRO, RLEK, RLM, RHEE, RMT5.
  static MarkerRoles gatk_2d();
  /// subject01_walk.trc's foot and shoulder markers (R/L.Heel, R/L.Toe.Lat+Med as the metatarsal
  /// heads, R/L.Toe.Tip, R.Acromium+L.Acromium). The .trc has no joint-centre markers: hip, knee
  /// and ankle name virtual points "R.HJC", "R.KJC", "R.AJC" (and L.*) that the caller adds, e.g.
  /// from the lab's inverse-kinematics model.
  static MarkerRoles opensim_subject01();
};

/// Constant offsets between marker lines and the model's segment frames.
struct AngleOptions {
  /// HAT angle measured from the lumbar pin, this far above the hip centre (m), to the shoulders;
  /// 0 = from the hip centre as the source does (PELO to gleno-humeral point).
  double lumbar_height = 0.0;
  struct Foot {
    /// Angle (rad, ccw) of the heel -> metatarsal marker line in the model's foot frame; 0 = the source.
    double foot_line_angle = 0.0;
    /// Angle (rad, ccw) of the metatarsal -> toe-tip marker line in the model's toes frame; 0 = the source.
    double toe_line_angle = 0.0;
  } right, left;
  /// The offsets that make the angles exact for a model built from `a` whose markers sit at the
  /// joint centres, the contact-sphere centres and the mid-shoulder point (with pelvis_rot = 0).
  static AngleOptions for_model(const core::Anthropometry& a);
};

/// Model coordinates from markers, each time.size() long (NaN where a needed marker is missing).
struct MarkerAngles {
  std::vector<double> time;
  std::map<std::string, std::vector<double>> coordinates;  ///< by core::gait coordinate name (rad, m)
  std::vector<std::string> not_computed;  ///< model coordinates whose markers the roles do not name
};

/// Joint angles (see the file comment) for every coordinate whose markers the roles name.
MarkerAngles joint_angles(const SagittalMarkers& markers, const MarkerRoles& roles, const AngleOptions& options = {});

/// Mean marker distance over the frames where both are present (m) (the source's segment length);
/// NaN when the roles are empty or never both present. `count` gets the frames used.
double mean_distance(const SagittalMarkers& markers, const std::string& a, const std::string& b,
                     std::size_t* count = nullptr);

/// Foot geometry from markers, the source's way: the foot frame has its origin at the ankle marker and
/// x along the heel -> metatarsal marker line; the heel and metatarsal markers' mean positions in it are
/// the sphere centres, each sphere's radius is the lowest height its marker reaches above the floor,
/// the contact points lie one radius below the centres; the toe length is the mean metatarsal -> toe-tip
/// distance (less the radius difference) and the toe radius the toe-tip marker's lowest height.
/// Entries without markers keep `fallback`'s values. With unequal heel and metatarsal radii the line
/// through the two contact points tilts by atan((r_heel - r_met) / length) against the foot frame's x.
struct FootFromMarkers {
  core::FootGeometry foot;
  bool heel = false, metatarsal = false, toe = false;  ///< which parts came from markers
  std::size_t frames = 0;                              ///< frames with ankle, heel and metatarsal
};
FootFromMarkers foot_geometry(const SagittalMarkers& markers, const LegMarkerRoles& roles,
                              const core::FootGeometry& fallback, double floor_height = 0.0);

/// Anthropometry from total mass and height alone: segment lengths from Winter (2009, Fig. 4.1, after
/// Drillis & Contini 1966) ratios (HAT hip-shoulder 0.288 H, thigh 0.245 H, shank 0.246 H), ankle height
/// 0.039 H as the sole depth, foot length 0.152 H split as 0.75 heel-metatarsal span (0.266 of it
/// behind the ankle, 0.734 ahead, the source subject's proportions) and 0.25 toes; Winter's segment
/// fractions (core defaults); sphere radii stay at core's defaults.
core::Anthropometry anthropometry_from_height(double mass_kg, double height_m);

/// Where each part of an Anthropometry came from.
struct AnthropometryReport {
  core::Anthropometry anthropometry;
  std::map<std::string, std::string> source;  ///< e.g. "thigh_length" -> "markers (mean of r, l)" or "0.245 H"
};

/// Anthropometry from markers where they exist (mean segment lengths over the trial, averaged over the
/// sides that have them; foot geometry per side), the published ratios of anthropometry_from_height
/// otherwise. A side without foot markers takes the other side's foot when that has markers.
AnthropometryReport anthropometry_from_markers(const SagittalMarkers& markers, const MarkerRoles& roles,
                                               double mass_kg, double height_m, double floor_height = 0.0);

}  // namespace gaitid::lab
