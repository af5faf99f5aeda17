# The config reader (tools/config) on hand-written YAML.
add_executable(test_config test_config.cpp test_trial_config.cpp)
target_link_libraries(test_config PRIVATE gaitid_config gaitid_test_support GTest::gtest_main)
gtest_discover_tests(test_config DISCOVERY_TIMEOUT 60)
