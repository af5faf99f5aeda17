#pragma once
/// \file stance_geometry.hpp
/// Calibrations that make a lab trial's driven kinematics consistent with the model's anthropometric
/// geometry, each a free function on the coordinates (model coordinate name -> samples, rad or m),
/// using the kinematic gait model (core::build_gait_model) only: where the pelvis columns point (the
/// hip), how high the pelvis must be for the loaded foot to touch the floor, the constant pelvis tilt
/// that lets both feet touch in double support, the ankle zero that lays the sole flat at mid-stance,
/// and the toe extension that keeps the toe sphere out of the floor. `sum` (may be null) gets a fact
/// line saying what each changed; errors name the config key (trial.pelvis_height, trial.pelvis_tilt).
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gaitid/core/gait_model.hpp"
#include "gaitid/core/model.hpp"
#include "gaitid/lab/trial_spec.hpp"

namespace gaitid::lab {

using Coordinates = std::map<std::string, std::vector<double>>;

/// The gait model of subject `a` for kinematics (default contact, metatarsal spring 22.5 N m/rad).
core::Model kinematic_model(const core::Anthropometry& a);
/// The model's coordinate vector at sample i.
Eigen::VectorXd q_at(const Coordinates& C, std::size_t i);

/// pelvis_tx/ty measured at the OpenSim pelvis origin (spec.pelvis_reference origin, offset
/// spec.pelvis_origin_to_hip in the pelvis frame) or at the whole-body centre of mass (com) -> the hip
/// joint centre, the model's pelvis origin. hip: unchanged.
void pelvis_to_hip(const TrialSpec& s, const core::Anthropometry& a, Coordinates& C);

/// The foot's lowest contact-sphere bottom (m above the floor) at each of the first n samples.
std::vector<double> lowest_sphere(const core::Anthropometry& a, const Coordinates& C, std::size_t n, const std::string& side);

/// foot_flat: mid_stance. Adds to each side's ankle angle the constant that puts that foot's heel and
/// metatarsal spheres at one height in the middle (30-70 %) of its stance windows (median).
void foot_flat_mid_stance(const core::Anthropometry& a, Coordinates& C, const std::vector<double>& time,
                          const std::map<std::string, Windows>& stance, TrialSummary* sum);

/// pelvis_tilt: double_support. The constant pelvis_rot (lumbar its negative) that makes both feet's
/// lowest spheres equally high where both carry at least 100 N (golden section over -30..30 deg).
void pelvis_tilt_double_support(const SpecContext& cx, const core::Anthropometry& a, Coordinates& C,
                                const std::vector<double>& time, const std::map<std::string, std::vector<double>>& grf_y,
                                TrialSummary* sum);

/// mtp_*: {from: floor}. The metatarsal angle that keeps the toe sphere out of the floor (0 while it
/// clears it) at each of the first n samples.
void mtp_from_floor(const core::Anthropometry& a, Coordinates& C, std::size_t n, const std::string& side, TrialSummary* sum);

/// pelvis_height: stance_foot (side_only empty) or stance_side (side_only = the stance side, with its
/// complete stance windows): the pelvis height at which each loaded foot's lowest sphere just touches
/// the floor, the feet weighted by their share of the vertical force; stance_side lets that side's foot
/// alone decide inside its windows (0.1 s smoothstep ramps). The horizontal path stays measured.
void pelvis_on_stance_foot(const SpecContext& cx, const core::Anthropometry& a, Coordinates& C,
                           const std::vector<double>& time, const std::map<std::string, std::vector<double>>& grf_y,
                           TrialSummary* sum, const std::string& side_only, const Windows& side_windows);

}  // namespace gaitid::lab
