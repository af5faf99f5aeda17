#pragma once
// Where the shared public trials live.
#include <string>

namespace gaitid::io {

/// $GAITID_DATA_DIR when set and non-empty, otherwise <source tree>/../shared/datasets
/// (the source tree is fixed at build time through the GAITID_SOURCE_DIR definition).
std::string data_dir();
/// data_dir() + "/" + relative
std::string data_path(const std::string& relative);
/// True when env CI is "true" (case-insensitive) or "1".
bool running_in_ci();

}  // namespace gaitid::io
