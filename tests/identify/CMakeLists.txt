# identify/: one test file per source (test_<source>.cpp), in one executable; the long ones apart.
add_executable(test_identify test_parameter_registry.cpp test_parameters.cpp test_forward_model.cpp test_objective.cpp
  test_optimizer.cpp test_search.cpp test_report.cpp test_fit.cpp test_synthetic.cpp)
target_link_libraries(test_identify PRIVATE gaitid_identify gaitid_test_support GTest::gtest_main)
gtest_discover_tests(test_identify DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
# The diagnosis (hidden-effect and null trials: minutes).
add_executable(test_diagnose test_diagnose.cpp)
target_link_libraries(test_diagnose PRIVATE gaitid_identify gaitid_test_support GTest::gtest_main)
gtest_discover_tests(test_diagnose DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
add_executable(test_diagnose_bootstrap test_diagnose_bootstrap.cpp)
target_link_libraries(test_diagnose_bootstrap PRIVATE gaitid_identify gaitid_test_support GTest::gtest_main)
gtest_discover_tests(test_diagnose_bootstrap DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
# The source's split (free pelvis) on the dynamically consistent synthetic pattern.
add_executable(test_free_pelvis test_free_pelvis.cpp)
target_link_libraries(test_free_pelvis PRIVATE gaitid_identify GTest::gtest_main)
gtest_discover_tests(test_free_pelvis DISCOVERY_TIMEOUT 60)
# Interval methods against the spread over seeded synthetic trials with white and AR(1) noise.
add_executable(test_uncertainty test_uncertainty.cpp)
target_link_libraries(test_uncertainty PRIVATE gaitid_identify GTest::gtest_main)
gtest_discover_tests(test_uncertainty DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
# The moment-angle loop (seconds).
add_executable(test_diagnose_loop test_diagnose_loop.cpp)
target_link_libraries(test_diagnose_loop PRIVATE gaitid_identify gaitid_test_support GTest::gtest_main)
gtest_discover_tests(test_diagnose_loop DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
# The metatarsal joint against its measured angle: toes driven in the truth, and nulls.
add_executable(test_diagnose_metatarsal test_diagnose_metatarsal.cpp)
target_link_libraries(test_diagnose_metatarsal PRIVATE gaitid_identify GTest::gtest_main)
gtest_discover_tests(test_diagnose_metatarsal DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
