# Studies (minutes, not ctest): gaitid_coverage, interval coverage of orthosis fits over seeded repeats.
add_executable(gaitid_coverage coverage.cpp)
target_link_libraries(gaitid_coverage PRIVATE gaitid_cli_lib)
