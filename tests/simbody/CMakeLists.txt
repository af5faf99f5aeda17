# Independent Simbody reference of the gait model (Debian's Simbody 3.7 is built without NDEBUG:
# every Simbody-facing translation unit is compiled with -UNDEBUG, see PEERS.md).
add_library(gaitid_simbody_ref STATIC simbody_gait.cpp)
target_include_directories(gaitid_simbody_ref PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaitid_simbody_ref PUBLIC gaitid_core SimTKsimbody SimTKmath SimTKcommon)
set_source_files_properties(simbody_gait.cpp PROPERTIES COMPILE_OPTIONS -UNDEBUG)
target_compile_options(gaitid_simbody_ref PRIVATE -O2)

add_executable(test_simbody test_simbody.cpp)
set_source_files_properties(test_simbody.cpp PROPERTIES COMPILE_OPTIONS -UNDEBUG)
target_link_libraries(test_simbody PRIVATE gaitid_simbody_ref gaitid_core GTest::gtest_main)
gtest_discover_tests(test_simbody DISCOVERY_TIMEOUT 60)
