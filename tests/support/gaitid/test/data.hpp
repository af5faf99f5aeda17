#pragma once
// Shared data location for the tests: the public trials live in $GAITID_DATA_DIR (default
// <source>/../shared/datasets). Missing data fails the test when CI=true, and skips it otherwise.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "gaitid/io/data_dir.hpp"

/// Declares `var` as the path of a shared data file or folder (relative to the data folder).
#define GAITID_REQUIRE_DATA(var, rel)                                                         \
  const std::string var = ::gaitid::io::data_path(rel);                                      \
  if (!std::filesystem::exists(var)) {                                                       \
    if (::gaitid::io::running_in_ci()) {                                                     \
      FAIL() << "CI=true but the shared data is missing: " << var << " (set GAITID_DATA_DIR)"; \
    } else {                                                                                 \
      GTEST_SKIP() << "shared data not found: " << var << " (set GAITID_DATA_DIR)";          \
    }                                                                                        \
  }
/// The same for a folder (kept as its own name where the tests read a whole folder).
#define GAITID_REQUIRE_DATA_DIR(var, rel) GAITID_REQUIRE_DATA(var, rel)
