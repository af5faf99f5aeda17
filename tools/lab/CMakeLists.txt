# gaitid_lab: lab trials -> identify::Trial, between the file readers (gaitid_io) and identify.
# Trial specs (plain data, no YAML), one loader per format registered in src/trial_formats.cpp, the
# column mapping, stance windows, the stance-geometry calibrations, foot geometry from markers, and
# what turns lab data into model quantities: marker angles, smoothing, inverse dynamics, the
# kinematic replay, and the inverse-dynamics comparison against the labs' own results.
# Sources by glob: a new format is a src/format_<name>.cpp and a row in src/trial_formats.cpp.
file(GLOB GAITID_LAB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gaitid_lab ${GAITID_LAB_SOURCES})
target_include_directories(gaitid_lab PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gaitid_lab PUBLIC gaitid_identify gaitid_io)
target_compile_options(gaitid_lab PRIVATE -O2)

# gaitid_compare_id: gaitid's inverse dynamics on the public lab trials against the labs' own results.
add_executable(gaitid_compare_id compare_id.cpp)
target_link_libraries(gaitid_compare_id PRIVATE gaitid_lab)
