#pragma once
// fit.yaml: the fitted-parameter report as YAML, written atomically, and read back by `gaitid report`.
#include <string>

#include "gaitid/identify/report.hpp"

namespace gaitid::cli {
std::string fit_to_yaml(const identify::FitReport& r, const std::string& config_path);
/// `config_path` (may be null) receives the fit file's `config:` (the config it was fitted from).
identify::FitReport fit_from_yaml(const std::string& path, std::string* config_path = nullptr);
/// Write text to path atomically (result_set.hpp: temporary file in the same folder, fsync'd, then
/// renamed; a symbolic link or a non-regular file at `path` is refused).
void write_atomic(const std::string& path, const std::string& text);
}  // namespace gaitid::cli
