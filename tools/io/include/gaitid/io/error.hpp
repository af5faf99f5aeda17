#pragma once
// Error type thrown by every reader/writer in gaitid::io.
#include <stdexcept>
#include <string>

namespace gaitid::io {

/// Every failure of a gaitid::io reader or writer is reported as a ReadError.
/// The message always names the file, the location (line, byte offset or C3D
/// parameter), what was expected and what was found.
class ReadError : public std::runtime_error {
 public:
  ReadError(std::string file, std::string location, std::string expected, std::string found);
  /// Free-form message (still prefixed with the file name).
  ReadError(std::string file, std::string message);

  const std::string& file() const noexcept { return file_; }
  const std::string& location() const noexcept { return location_; }

 private:
  std::string file_;
  std::string location_;
};

/// "line N" helper for messages.
std::string at_line(std::size_t line);
/// "byte offset N" helper for messages.
std::string at_byte(std::size_t offset);

}  // namespace gaitid::io
