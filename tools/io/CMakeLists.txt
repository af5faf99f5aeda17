# gaitid_io: lab file readers (OpenSim trc/mot/sto, Moore 2015 CSV, gaitid CSV, C3D) and
# stance detection.
add_library(gaitid_io
  src/error.cpp
  src/table.cpp
  src/opensim.cpp
  src/moore2015.cpp
  src/gaitid_csv.cpp
  src/events.cpp
  src/c3d.cpp
  src/data_dir.cpp
  src/mat5.cpp
  src/gatk2d.cpp
  src/osim.cpp
)
add_library(gaitid::io ALIAS gaitid_io)
target_include_directories(gaitid_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(gaitid_io PUBLIC cxx_std_17)
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.3 REQUIRED CONFIG)
endif()
# zlib inflates the miCOMPRESSED elements of MAT-files (mat5.cpp).
find_package(ZLIB REQUIRED)
target_link_libraries(gaitid_io PUBLIC Eigen3::Eigen PRIVATE ZLIB::ZLIB)
# The source tree root, so data_dir() can default to <root>/../shared/datasets.
get_filename_component(GAITID_IO_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
target_compile_definitions(gaitid_io PRIVATE GAITID_SOURCE_DIR="${GAITID_IO_ROOT}")
set_target_properties(gaitid_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
