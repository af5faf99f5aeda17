#pragma once
// A time table: one time column and named, unit-tagged data columns.
#include <cstddef>
#include <string>
#include <vector>

#include "gaitid/io/error.hpp"

namespace gaitid::io {

struct Table {
  std::string source;               ///< file the table was read from (for messages)
  std::vector<std::string> names;   ///< column names (without time)
  std::vector<std::string> units;   ///< one unit per column ("" when unknown)
  std::vector<double> time;         ///< seconds
  std::vector<std::vector<double>> columns;  ///< column-major, columns[i].size()==time.size()

  std::size_t rows() const { return time.size(); }
  std::size_t cols() const { return names.size(); }
  /// Index of a column; throws ReadError naming the file, the missing column and
  /// listing the columns the file has.
  int column(const std::string& name) const;
  /// Index or -1 when absent.
  int find(const std::string& name) const;
  bool has(const std::string& name) const { return find(name) >= 0; }
  /// Column values by name (throws like column()).
  const std::vector<double>& operator[](const std::string& name) const;
  std::vector<double>& operator[](const std::string& name);
  /// Adds a column (size must equal rows()); returns its index.
  int add_column(std::string name, std::string unit, std::vector<double> values);
  /// Mean sample interval (0 when fewer than two rows).
  double mean_dt() const;
};

/// Linear resampling on a uniform grid t0, t0+1/rate, ... <= t_end (t0/t_end default to the
/// table's first/last stamps). Time must be strictly increasing. NaN in either neighbour gives NaN.
Table resample_uniform(const Table& in, double rate_hz);
Table resample_uniform(const Table& in, double rate_hz, double t0, double t_end);

/// Linear interpolation of one column at time t (clamped at the ends).
double interpolate(const std::vector<double>& time, const std::vector<double>& values, double t);

/// Throws ReadError if time is not strictly increasing (names the row/time and, when given,
/// the line of the first row so messages can point at the file line).
void check_time_increasing(const Table& t, std::size_t first_data_line = 0);

/// A run of NaN samples in one column.
struct Gap {
  std::string column;
  std::size_t first = 0;   ///< first NaN row
  std::size_t count = 0;   ///< number of NaN rows
  double t_start = 0;      ///< time of first NaN sample
  double t_end = 0;        ///< time of last NaN sample
  double span = 0;         ///< time between the valid samples on either side (what is bridged)
};

/// Linearly fills interior NaN runs whose bridged span (valid sample before to valid sample
/// after) is <= max_gap_s and returns all gaps found (filled ones). Throws ReadError naming the
/// column and time range for a longer gap or for a gap touching the start/end of the recording.
std::vector<Gap> fill_gaps(Table& t, double max_gap_s);

/// Plausibility of the declared units against the values. Throws ReadError for e.g. a column
/// declared in metres whose values are in the hundreds ("looks like millimetres"), a "mm" column
/// whose values all lie within +-3 ("looks like metres"), a "rad" column beyond +-2*pi+0.5
/// ("looks like degrees").
void check_units(const Table& t);

}  // namespace gaitid::io
