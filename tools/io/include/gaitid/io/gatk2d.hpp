#pragma once
// GaitAnalysisToolKit's 2-D inverse-dynamics input (gaitanalysis/octave/2d_inverse_dynamics/test/
// rawdata.txt): tab-separated, one '%' header line naming the columns (TimeStamp, <Marker>.PosX/.PosY,
// FP<n>.ForX/.ForY/.MomZ), then one row per sample; "NaN" marks a missing marker sample.
#include <string>

#include "gaitid/io/table.hpp"

namespace gaitid::io {

/// Reads the file: time from TimeStamp (s), units by column name (PosX/PosY m, ForX/ForY N,
/// MomZ N.m). Checks the field count of every row, increasing time and the units' plausibility.
Table read_gatk2d(const std::string& path);
Table parse_gatk2d(const std::string& text, const std::string& source_name);

}  // namespace gaitid::io
