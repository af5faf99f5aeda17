#pragma once
/// \file foot_geometry.hpp
/// The stance foot's contact geometry of a lab trial: from the heel, metatarsal-head and toe-tip
/// markers carried by the driven model (opensim), or from published ratios of body height (no foot
/// markers: moore2015).
#include <map>
#include <string>
#include <vector>

#include "gaitid/core/gait_model.hpp"
#include "gaitid/io/opensim.hpp"
#include "gaitid/io/osim.hpp"
#include "gaitid/lab/stance_geometry.hpp"
#include "gaitid/lab/trial_spec.hpp"

namespace gaitid::lab {

/// Foot geometry from published ratios of body height (no foot markers): foot length 0.152 H,
/// ankle height 0.039 H (Winter 2009, Fig. 4.1), heel 0.19 and metatarsal heads 0.54 foot lengths
/// behind/ahead of the ankle, toes 0.27 foot lengths.
core::FootGeometry anthropometric_foot(double height);

/// What the foot markers give one foot: its geometry and, where the metatarsal and toe-tip markers
/// exist, the metatarsal angle (toe extension +) at the trial's samples.
struct MarkerFoot {
  core::FootGeometry geometry;
  std::vector<double> mtp;  ///< rad; empty without a metatarsal marker
};

/// Heel, metatarsal-head and toe-tip markers (labels["heel_" + side], ...; a label may join markers
/// with '+') expressed in the foot frame of the model driven by the coordinates, each marker's place the
/// median over the samples inside `stance`; sphere radii from the lowest height of each marker as the
/// model carries it. Without a metatarsal marker the joint comes from the model file (`leg`, may be
/// null: then an error). `floor_y` is the floor height in the marker file's frame.
MarkerFoot foot_from_markers(const SpecContext& cx, const core::Anthropometry& a, const std::string& side, const Coordinates& C,
                             const std::vector<double>& time, const io::TrcData& trc, const std::map<std::string, std::string>& labels,
                             const Windows& stance, double floor_y, const io::OsimLeg* leg, TrialSummary* sum);

}  // namespace gaitid::lab
