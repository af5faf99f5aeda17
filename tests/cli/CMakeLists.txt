add_test(NAME cli.end_to_end COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_checks.sh $<TARGET_FILE:gaitid> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.end_to_end PROPERTIES TIMEOUT 300)
add_test(NAME cli.inspect COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/inspect_checks.sh $<TARGET_FILE:gaitid> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.inspect PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
