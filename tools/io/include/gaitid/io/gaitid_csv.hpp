#pragma once
// The project's own trial layout ("gaitid trial v1"); see tools/io/README.md.
#include <string>
#include <utility>
#include <vector>

#include "gaitid/io/table.hpp"

namespace gaitid::io {

struct Trial {
  Table table;
  std::vector<std::pair<std::string, std::string>> metadata;  ///< "# key: value" lines, in order
  /// Value of a metadata key or `fallback` when absent.
  std::string meta(const std::string& key, const std::string& fallback = "") const;
};

/// Reads a gaitid trial CSV. Checks the magic line, the header, the field count of every row,
/// strictly increasing time and the plausibility of the declared units (check_units).
Trial read_gaitid_csv(const std::string& path);
Trial parse_gaitid_csv(const std::string& text, const std::string& source_name);

/// Serialises a trial (17 significant digits, so reading back gives identical doubles).
std::string format_gaitid_csv(const Trial& trial);

/// Writes atomically: the text goes to a temporary file in the same folder, which is then
/// renamed over `path`. Throws ReadError (naming the file) on failure; the temp file is removed.
void write_gaitid_csv(const std::string& path, const Trial& trial);

}  // namespace gaitid::io
