#pragma once
// EXPECT_ERROR_WITH(stmt, E, "part", ...): `stmt` throws E (or a subclass) whose message contains
// every part: the tests of bad input check that an error names the file, the key, what was expected
// and what was found.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#define EXPECT_ERROR_WITH(stmt, E, ...)                                                          \
  do {                                                                                           \
    try {                                                                                        \
      stmt;                                                                                      \
      ADD_FAILURE() << "expected " #E " from " #stmt;                                            \
    } catch (const E& e_) {                                                                      \
      const std::string msg_ = e_.what();                                                        \
      for (const std::string& part_ : std::vector<std::string>{__VA_ARGS__})                     \
        EXPECT_NE(msg_.find(part_), std::string::npos) << "message lacks '" << part_ << "': " << msg_; \
    }                                                                                            \
  } while (0)
