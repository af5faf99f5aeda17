add_executable(test_core test_pendulum.cpp test_dynamics.cpp test_contact.cpp test_driven.cpp
  test_structured_newton.cpp test_ode_system.cpp test_time_function.cpp test_sensitivity.cpp)
target_link_libraries(test_core PRIVATE gaitid_core GTest::gtest_main)
# test_ode_system uses the benchmarks' gait scenarios (double support, the 0.7 s stance).
target_include_directories(test_core PRIVATE ${PROJECT_SOURCE_DIR}/tests/bench)
gtest_discover_tests(test_core DISCOVERY_TIMEOUT 60)
