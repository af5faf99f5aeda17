# gaitid_lab: gaitid's inverse dynamics on the public lab trials against the labs' own results
# (used by gaitid_compare_id and by tests/identify/test_inverse_dynamics).
add_library(gaitid_lab lab_compare.cpp)
target_include_directories(gaitid_lab PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaitid_lab PUBLIC gaitid_identify gaitid_io)
add_executable(gaitid_compare_id compare_id.cpp)
target_link_libraries(gaitid_compare_id PRIVATE gaitid_lab)
