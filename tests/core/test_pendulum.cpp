#include <gtest/gtest.h>
#include "gaitid/core/simulate.hpp"
TEST(Smoke, Builds) { SUCCEED(); }
