#pragma once
/// \file gatk2d_data.hpp
/// GaitAnalysisToolKit's rawdata.txt (io::read_gatk2d's table) -> what gaitid computes with: the
/// markers and a force plate's forces and centre of pressure. One reading for the gatk2d trial loader
/// (format_gatk2d.cpp) and the inverse-dynamics comparison (lab_compare.cpp).
#include <string>
#include <vector>

#include "gaitid/io/table.hpp"
#include "gaitid/lab/markers.hpp"

namespace gaitid::lab {

/// Adds marker `label` (<label>.PosX / .PosY, m) to `m`, heights from the floor at lab y = floor_y.
/// False (and nothing added) when the table lacks either column.
bool add_gatk2d_marker(const io::Table& raw, const std::string& label, double floor_y, SagittalMarkers& m);
/// The markers the table holds, "RSHO, RGTRO, ..." (for messages).
std::string gatk2d_marker_names(const io::Table& raw);

/// One force plate: horizontal and vertical force (N) and the centre of pressure on the floor (m),
/// from MomZ, the moment about the lab origin M = x F_y - y F_x with the COP at lab y = floor_y;
/// NaN while |F_y| <= 1e-6 N.
struct Gatk2dPlate {
  std::vector<double> fx, fy, cop_x;
};
/// `plate` is the columns' prefix (FP2: FP2.ForX, FP2.ForY, FP2.MomZ). Throws io::ReadError for a missing column.
Gatk2dPlate gatk2d_plate(const io::Table& raw, const std::string& plate, double floor_y);

/// The stature that Winter's ratios (thigh 0.245 H, shank 0.246 H) give the mean hip-knee and
/// knee-ankle marker distances.
double height_from_leg(const SagittalMarkers& m, const std::string& hip, const std::string& knee, const std::string& ankle);

}  // namespace gaitid::lab
