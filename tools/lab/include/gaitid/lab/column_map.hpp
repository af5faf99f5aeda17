#pragma once
/// \file column_map.hpp
/// The column mapping of a lab trial: a measured column (or a constant) -> a model quantity in SI with
/// the model's sign convention, model = sign * (value in SI) + offset. Units come from the file where
/// it declares them (OpenSim's inDegrees, Moore's column names) and are checked against the config's
/// `unit:`; implausible magnitudes (degrees read as radians, millimetres as metres) are errors.
#include <string>
#include <vector>

#include "gaitid/io/table.hpp"
#include "gaitid/lab/trial_spec.hpp"

namespace gaitid::lab {

/// What a mapped series measures (decides the units it may have).
enum class SeriesKind { Angle, Length, Force, Moment, Speed };

/// pelvis_tx and pelvis_ty are lengths, every other model coordinate an angle.
SeriesKind coordinate_kind(const std::string& coordinate);

/// A plain column mapping (defaults of the formats): `c` times sign, plus offset (SI).
ColumnMap col(const std::string& c, double sign = 1.0, double offset = 0.0);
/// A constant series (SI).
ColumnMap constant(double v);

/// The table a series is read from and what it says about its units.
struct SeriesSource {
  const io::Table* table = nullptr;
  bool angles_in_degrees = false;   ///< OpenSim's inDegrees
  bool unit_known = false;          ///< the file declares units per column
};

/// The mapped series in SI on the table's own time base, short NaN gaps (up to max_gap_s) filled
/// linearly and listed in `gaps` (may be null). Throws (SpecContext) naming `key` and the column, with
/// the columns the file has, when the column is missing, its unit disagrees or its values are implausible.
std::vector<double> read_series(const SpecContext& cx, const SeriesSource& src, const ColumnMap& m, const std::string& key,
                                SeriesKind kind, double max_gap_s, std::vector<std::string>* gaps);

/// `v` sampled at `from_t`, linearly interpolated at `to_t` (io::interpolate).
std::vector<double> on_time(const std::vector<double>& from_t, const std::vector<double>& v, const std::vector<double>& to_t);

}  // namespace gaitid::lab
