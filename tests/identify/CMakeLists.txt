add_executable(test_identify test_identify.cpp)
target_link_libraries(test_identify PRIVATE gaitid_identify GTest::gtest_main)
gtest_discover_tests(test_identify DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
