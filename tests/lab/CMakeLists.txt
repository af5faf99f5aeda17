# The lab-trial library (tools/lab): one test file per source where it makes sense. Hand-written small
# files with known values for the loaders, the column mapping, the windows and the calibrations; marker
# angles, smoothing and inverse dynamics against analytic, forward-simulation and lab references; the
# kinematic replay.
add_executable(test_lab test_trial_formats.cpp test_column_map.cpp test_stance_windows.cpp test_stance_geometry.cpp
  test_markers.cpp test_inverse_dynamics.cpp test_replay.cpp test_format_c3d.cpp)
target_link_libraries(test_lab PRIVATE gaitid_lab gaitid_test_support GTest::gtest_main)
gtest_discover_tests(test_lab DISCOVERY_TIMEOUT 60)

# libFuzzer target for the C3D trial loader: only with -DGAITID_BUILD_FUZZ=ON and clang.
if(GAITID_BUILD_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_executable(fuzz_c3d_trial fuzz_c3d_trial.cpp)
  target_link_libraries(fuzz_c3d_trial PRIVATE gaitid_lab)
  target_include_directories(fuzz_c3d_trial PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_options(fuzz_c3d_trial PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_c3d_trial PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
