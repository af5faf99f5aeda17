# Benchmarks (bench_gaitid, not a ctest test) and the allocation test (test_no_alloc, a ctest test).
find_package(benchmark CONFIG)

if(benchmark_FOUND)
  add_executable(bench_gaitid bench_gaitid.cpp)
  target_link_libraries(bench_gaitid PRIVATE gaitid_core benchmark::benchmark)
  target_compile_options(bench_gaitid PRIVATE -O3)
  if(TARGET gaitid_simbody_ref)
    # Simbody-facing file: Debian's Simbody is built without NDEBUG (PEERS.md).
    target_sources(bench_gaitid PRIVATE bench_simbody.cpp)
    set_source_files_properties(bench_simbody.cpp PROPERTIES COMPILE_OPTIONS -UNDEBUG)
    target_link_libraries(bench_gaitid PRIVATE gaitid_simbody_ref)
  endif()
  # MuJoCo (Debian's libmujoco-dev, whose CMake config needs libqhull-dev): the peer benchmarks
  # BM_MuJoCo*, built when it is installed (tools/setup.sh installs it).
  find_package(mujoco CONFIG QUIET)
  if(mujoco_FOUND)
    target_sources(bench_gaitid PRIVATE bench_mujoco.cpp)
    target_link_libraries(bench_gaitid PRIVATE mujoco::mujoco)
  else()
    message(STATUS "MuJoCo not found: bench_gaitid is built without the BM_MuJoCo* peers")
  endif()
  # Whole fits (orthosis k/alpha, 8-parameter barefoot) with 1 and 2 threads; not part of ctest.
  add_executable(bench_fit bench_fit.cpp)
  target_link_libraries(bench_fit PRIVATE gaitid_identify benchmark::benchmark)
else()
  message(WARNING "Google Benchmark not found: bench_gaitid is not built")
endif()

# A second static copy of the core, compiled with EIGEN_RUNTIME_NO_MALLOC and a recording
# eigen_assert (force-included), so heap allocations inside the core are detected.
file(GLOB GAITID_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/core/src/*.cpp)
add_library(gaitid_core_noalloc STATIC ${GAITID_CORE_SOURCES})
target_include_directories(gaitid_core_noalloc PUBLIC ${PROJECT_SOURCE_DIR}/core/include)
target_compile_definitions(gaitid_core_noalloc PUBLIC EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(gaitid_core_noalloc PUBLIC -include ${CMAKE_CURRENT_SOURCE_DIR}/no_alloc_assert.hpp
  PRIVATE -O2)
target_link_libraries(gaitid_core_noalloc PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsoldense_shared)

add_executable(test_no_alloc test_no_alloc.cpp)
target_link_libraries(test_no_alloc PRIVATE gaitid_core_noalloc GTest::gtest_main)
gtest_discover_tests(test_no_alloc DISCOVERY_TIMEOUT 60)
