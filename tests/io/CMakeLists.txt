# Tests of the lab file readers (gaitid_io). Data-dependent tests locate the shared datasets
# through GAITID_DATA_DIR (default <source>/../shared/datasets); with CI=true they fail when the
# data is missing, otherwise they are skipped.
if(NOT TARGET GTest::gtest_main)
  find_package(GTest REQUIRED CONFIG)
endif()
include(GoogleTest)

add_executable(test_io
  test_c3d.cpp
  test_c3d_plates.cpp
  test_opensim.cpp
  test_moore.cpp
  test_table_csv.cpp
  test_bad_input.cpp
  test_mat5.cpp
  test_marker_events.cpp
)
# test_mat5 builds compressed MAT-files with zlib's compress().
find_package(ZLIB REQUIRED)
target_link_libraries(test_io PRIVATE gaitid_io gaitid_test_support GTest::gtest_main ZLIB::ZLIB)
gtest_discover_tests(test_io DISCOVERY_TIMEOUT 60)

# libFuzzer target: only with -DGAITID_BUILD_FUZZ=ON and clang.
if(GAITID_BUILD_FUZZ)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_executable(fuzz_readers fuzz_readers.cpp)
    target_link_libraries(fuzz_readers PRIVATE gaitid_io)
    target_compile_options(fuzz_readers PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_readers PRIVATE -fsanitize=fuzzer,address,undefined)
  else()
    message(WARNING "GAITID_BUILD_FUZZ needs clang (libFuzzer); fuzz_readers is not built")
  endif()
endif()
