# Studies (minutes, not ctest): gaitid_coverage, interval coverage of orthosis fits over seeded repeats.
add_executable(gaitid_coverage coverage.cpp)
target_link_libraries(gaitid_coverage PRIVATE gaitid_config gaitid_lab)
# gaitid_detection_limits: smallest magnitude of each catalogue extension that diagnose names.
add_executable(gaitid_detection_limits detection_limits.cpp)
target_link_libraries(gaitid_detection_limits PRIVATE gaitid_identify)
# gaitid_lr_calibration: likelihood-ratio statistic at the truth over seeds (is the chi2 threshold calibrated?).
add_executable(gaitid_lr_calibration lr_calibration.cpp)
target_link_libraries(gaitid_lr_calibration PRIVATE gaitid_identify)
# gaitid_stride_spread: a real config fitted one stride at a time; parameter spread against the reported standard errors.
add_executable(gaitid_stride_spread stride_spread.cpp)
target_link_libraries(gaitid_stride_spread PRIVATE gaitid_config gaitid_lab)
# gaitid_moment_timing: gaitid's inverse-dynamics ankle moment against the lab's, cross-correlation lag per stance.
add_executable(gaitid_moment_timing moment_timing.cpp)
target_link_libraries(gaitid_moment_timing PRIVATE gaitid_config gaitid_lab)
# gaitid_metatarsal_moments: a config's metatarsal spring and damper moments and the damper's work over stance.
add_executable(gaitid_metatarsal_moments metatarsal_moments.cpp)
target_link_libraries(gaitid_metatarsal_moments PRIVATE gaitid_config gaitid_lab)
# gaitid_jacobian_cost: Levenberg-Marquardt's Jacobian by differences and by sensitivities, timed and against a tight reference.
add_executable(gaitid_jacobian_cost jacobian_cost.cpp)
target_link_libraries(gaitid_jacobian_cost PRIVATE gaitid_config gaitid_lab)
# gaitid_toe_check: the diagnosis' metatarsal check over seeds (the truth's toes driven by a scaled pattern; nulls).
add_executable(gaitid_toe_check toe_check.cpp)
target_link_libraries(gaitid_toe_check PRIVATE gaitid_identify)
