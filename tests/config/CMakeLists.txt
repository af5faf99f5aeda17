# The config reader (tools/config) on hand-written YAML.
add_executable(test_config test_config.cpp test_trial_config.cpp)
target_link_libraries(test_config PRIVATE gaitid_config gaitid_test_support GTest::gtest_main)
gtest_discover_tests(test_config DISCOVERY_TIMEOUT 60)

# libFuzzer target for the config reader and the fit.yaml reader (issue 18): only with
# -DGAITID_BUILD_FUZZ=ON and clang.
if(GAITID_BUILD_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_executable(fuzz_config fuzz_config.cpp)
  target_link_libraries(fuzz_config PRIVATE gaitid_config gaitid_cli_lib)
  target_compile_options(fuzz_config PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
