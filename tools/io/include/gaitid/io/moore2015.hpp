#pragma once
// Moore, Hnat & van den Bogert (2015) treadmill data: <trial>_data.csv and <trial>_event.csv.
#include <string>
#include <vector>

#include "gaitid/io/table.hpp"

namespace gaitid::io {

/// Unit the Moore 2015 data set uses for a column name ("N.m", "rad", "m/s", "m", "N", "").
std::string moore2015_unit(const std::string& column);

/// Reads the comma-separated data file as stored (irregular time stamps), units by column name.
Table read_moore2015_raw(const std::string& path);
Table parse_moore2015_raw(const std::string& text, const std::string& source_name);

/// Reads the data file and resamples it linearly on a uniform grid (default 100 Hz).
Table read_moore2015(const std::string& path, double rate_hz = 100.0);

struct Moore2015Events {
  std::string source;
  std::vector<double> lto, rto, lhs, rhs;  ///< seconds, one entry per stride row
  std::vector<std::string> incomplete;     ///< columns whose last-row value is NaN (left out)
  std::vector<std::string> notes;          ///< what was left out, one line each
};

/// Reads the event file (header "lto,rto,lhs,rhs", one row per stride). Each column must
/// increase. The authors' full trials end with a row whose later events are NaN (the recording
/// stopped mid-stride): NaN in the last row leaves that event out, with a note; elsewhere it is an error.
Moore2015Events read_moore2015_events(const std::string& path);
Moore2015Events parse_moore2015_events(const std::string& text, const std::string& source_name);

}  // namespace gaitid::io
