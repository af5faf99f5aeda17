#pragma once
/// \file gait_model.hpp
/// The source study's 9-body, 12-coordinate sagittal gait model.
///
/// Coordinates (index: name): 0 pelvis_tx, 1 pelvis_ty (m), 2 pelvis_rot, 3 lumbar (HAT against the
/// pelvis), then per leg r/l: hip, knee, ankle, mtp (rad). All angles are counter-clockwise rotations
/// about +z of the child against its parent with x forward and y up, so hip flexion +, knee flexion -,
/// ankle dorsiflexion + (0 when the shank is perpendicular to the sole), toe extension +.
/// Body frames: pelvis origin at the hip joint centre; thigh/shank frames point down their segment
/// (distal end at (0, -L)); foot frame origin at the ankle with x along the sole; toes frame at the
/// metatarsal joint.
#include <array>
#include <string>

#include "gaitid/core/model.hpp"

namespace gaitid::core {

namespace gait {
enum Coord : int {
  kPelvisTx = 0, kPelvisTy, kPelvisRot, kLumbar,
  kHipR, kKneeR, kAnkleR, kMtpR,
  kHipL, kKneeL, kAnkleL, kMtpL,
  kNumCoords
};
/// Names in coordinate order.
extern const std::array<const char*, kNumCoords> kCoordinateNames;
/// Contact spheres in model order: heel_r, metatarsal_r, toe_r, heel_l, metatarsal_l, toe_l.
enum Sphere : int { kHeelR = 0, kMetR, kToeR, kHeelL, kMetL, kToeL, kNumSpheres };
}  // namespace gait

/// Segment inertial values (mass fraction of total, centre of mass from the proximal end / length,
/// radius of gyration about the centre of mass / length): Winter (2009) as used by the source.
struct SegmentFractions {
  double mass, com, gyration;
};

/// Foot geometry in the foot frame (origin at the ankle, x forward along the sole, y up).
struct FootGeometry {
  Vec2 heel{-0.0487, -0.043};        ///< lowest heel point (the heel marker projected to the sole)
  Vec2 metatarsal{0.1343, -0.043};   ///< metatarsal head point on the sole
  double toe_length = 0.05;          ///< metatarsal head to toe tip (m)
  double heel_radius = 0.02;         ///< m
  double metatarsal_radius = 0.015;  ///< m
  double toe_radius = 0.01;          ///< m
};

struct Anthropometry {
  double mass = 72.6;    ///< kg
  double height = 1.80;  ///< m (used only for default lengths)
  double hat_length = -1.0;    ///< hip joint centre to mid-shoulders (m); < 0 = 0.288 H
  double thigh_length = -1.0;  ///< hip to knee (m); < 0 = 0.245 H
  double shank_length = -1.0;  ///< knee to ankle (m); < 0 = 0.246 H
  double lumbar_height = 0.10; ///< lumbar pin above the hip joint centre (m), keeps M regular
  double pelvis_mass = 0.0;    ///< kg (the source: massless pelvis; HAT mass rides on the lumbar pin)
  FootGeometry foot_r, foot_l;
  SegmentFractions hat{0.678, 0.626, 0.496};
  SegmentFractions thigh{0.100, 0.433, 0.323};
  SegmentFractions shank{0.0465, 0.433, 0.302};
  SegmentFractions foot{0.0130, 0.5, 0.475};
  SegmentFractions toes{0.0015, 0.5, 0.0};
};

/// Build the gait model from anthropometry. Contact spheres get `contact` (both feet, all spheres);
/// each sphere touches the sole line: its centre sits one radius above the sole point.
/// Metatarsal springs (names "mtp_r", "mtp_l") get stiffness `mtp_k`.
Model build_gait_model(const Anthropometry& a, const ContactParams& heel, const ContactParams& forefoot,
                       double mtp_k = 22.5);

}  // namespace gaitid::core
