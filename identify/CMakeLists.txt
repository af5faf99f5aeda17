add_library(gaitid_identify
  src/trial.cpp src/parameter_registry.cpp src/parameters.cpp src/forward_model.cpp src/objective.cpp src/search.cpp src/fit.cpp
  src/synthetic.cpp src/report.cpp src/report_text.cpp src/profile_likelihood.cpp src/diagnose.cpp src/diagnose_refit.cpp src/diagnose_strides.cpp src/diagnose_bootstrap.cpp src/diagnose_chain.cpp src/diagnose_loop.cpp src/diagnose_metatarsal.cpp src/diagnose_text.cpp src/residual_stats.cpp src/residual_covariance.cpp src/optimizer.cpp src/least_squares.cpp src/stride_jackknife.cpp)
target_include_directories(gaitid_identify PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gaitid_identify PUBLIC gaitid_core PRIVATE NLopt::nlopt Threads::Threads)
target_compile_options(gaitid_identify PRIVATE -O2)
