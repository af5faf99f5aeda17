#pragma once
// OpenSim .trc (markers) and .mot/.sto (storage) readers.
#include <map>
#include <string>
#include <vector>

#include "gaitid/io/table.hpp"

namespace gaitid::io {

struct TrcData {
  Table table;                       ///< columns "<Marker>.x/.y/.z", metres
  std::vector<std::string> markers;  ///< marker names in file order
  std::vector<int> frames;           ///< Frame# column
  double data_rate = 0;              ///< Hz (DataRate)
  double camera_rate = 0;            ///< Hz (CameraRate)
  std::string file_units;            ///< Units as declared in the file ("mm", "m", ...)
};

/// Reads an OpenSim .trc file. Coordinates are converted to metres (Units mm, cm or m).
/// Missing marker samples (empty fields) become NaN.
TrcData read_trc(const std::string& path);
TrcData parse_trc(const std::string& text, const std::string& source_name);

struct StorageData {
  Table table;                                ///< time + columns as in the file
  std::string title;                          ///< first header line
  bool in_degrees = false;                    ///< inDegrees=yes
  std::map<std::string, std::string> header;  ///< key=value lines of the header
};

/// Reads an OpenSim .mot or .sto file (header up to "endheader", then a column-name row).
StorageData read_storage(const std::string& path);
StorageData parse_storage(const std::string& text, const std::string& source_name);
inline StorageData read_mot(const std::string& path) { return read_storage(path); }
inline StorageData read_sto(const std::string& path) { return read_storage(path); }

}  // namespace gaitid::io
