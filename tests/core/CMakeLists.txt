add_executable(test_core test_pendulum.cpp test_dynamics.cpp test_contact.cpp test_driven.cpp)
target_link_libraries(test_core PRIVATE gaitid_core GTest::gtest_main)
gtest_discover_tests(test_core DISCOVERY_TIMEOUT 60)
