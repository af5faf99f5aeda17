# gaitid_config: gaitid's YAML configs -> identify/'s options and lab::TrialSpec (the only room besides
# the CLI's output writers that knows yaml-cpp). Used by the gaitid executable and the studies.
add_library(gaitid_config STATIC config.cpp model_config.cpp trial_config.cpp yaml_reader.cpp)
target_include_directories(gaitid_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaitid_config PUBLIC gaitid_identify gaitid_lab yaml-cpp)
