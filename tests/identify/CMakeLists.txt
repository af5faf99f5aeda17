add_executable(test_identify test_identify.cpp)
target_link_libraries(test_identify PRIVATE gaitid_identify GTest::gtest_main)
gtest_discover_tests(test_identify DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
add_executable(test_replay test_replay.cpp)
target_link_libraries(test_replay PRIVATE gaitid_identify GTest::gtest_main)
gtest_discover_tests(test_replay DISCOVERY_TIMEOUT 60)
# Lab data -> model quantities; inverse dynamics against analytic, forward-simulation and lab references.
add_executable(test_lab test_markers.cpp test_inverse_dynamics.cpp)
target_link_libraries(test_lab PRIVATE gaitid_identify gaitid_io gaitid_lab GTest::gtest_main)
gtest_discover_tests(test_lab DISCOVERY_TIMEOUT 60)
# The source's split (free pelvis) on the dynamically consistent synthetic pattern.
add_executable(test_free_pelvis test_free_pelvis.cpp)
target_link_libraries(test_free_pelvis PRIVATE gaitid_identify GTest::gtest_main)
gtest_discover_tests(test_free_pelvis DISCOVERY_TIMEOUT 60)
