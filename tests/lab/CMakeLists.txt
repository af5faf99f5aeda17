# The lab-trial library (tools/lab): marker angles, smoothing, inverse dynamics against analytic,
# forward-simulation and lab references, the kinematic replay.
add_executable(test_lab test_markers.cpp test_inverse_dynamics.cpp test_replay.cpp)
target_link_libraries(test_lab PRIVATE gaitid_lab gaitid_test_support GTest::gtest_main)
gtest_discover_tests(test_lab DISCOVERY_TIMEOUT 60)
