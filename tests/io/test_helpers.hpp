#pragma once
// Helpers for the gaitid_io tests: a tiny C3D writer and EXPECT_READ_ERROR (the data location and
// temporary folders: tests/support/gaitid/test).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "gaitid/io/c3d.hpp"
#include "gaitid/io/data_dir.hpp"
#include "gaitid/test/c3d_writer.hpp"
#include "gaitid/test/data.hpp"
#include "gaitid/test/temp_dir.hpp"

namespace gaitid::io::test {

using ::gaitid::test::TempDir;

/// Expects `stmt` to throw gaitid::io::ReadError whose message contains every string in `parts`.
#define EXPECT_READ_ERROR(stmt, ...)                                                         \
  do {                                                                                       \
    try {                                                                                    \
      stmt;                                                                                  \
      ADD_FAILURE() << "expected ReadError from " #stmt;                                     \
    } catch (const ::gaitid::io::ReadError& e) {                                             \
      const std::string msg = e.what();                                                      \
      for (const std::string& part : std::vector<std::string>{__VA_ARGS__})                  \
        EXPECT_NE(msg.find(part), std::string::npos) << "message lacks '" << part << "': " << msg; \
    }                                                                                        \
  } while (0)

using ::gaitid::test::C3DParam;
using ::gaitid::test::C3DWriter;

}  // namespace gaitid::io::test
