#include "gaitid/io/error.hpp"

namespace gaitid::io {

ReadError::ReadError(std::string file, std::string location, std::string expected,
                     std::string found)
    : std::runtime_error(file + ": " + location + ": expected " + expected + ", found " + found),
      file_(std::move(file)),
      location_(std::move(location)) {}

ReadError::ReadError(std::string file, std::string message)
    : std::runtime_error(file + ": " + message), file_(std::move(file)) {}

std::string at_line(std::size_t line) { return "line " + std::to_string(line); }
std::string at_byte(std::size_t offset) { return "byte offset " + std::to_string(offset); }

}  // namespace gaitid::io
