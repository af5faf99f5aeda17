add_library(gaitid_core
  src/model.cpp src/workspace.cpp src/kinematics.cpp src/dynamics.cpp src/time_function.cpp
  src/contact.cpp src/structured_newton.cpp src/fast_nvector.cpp src/simulate.cpp src/gait_model.cpp)
target_include_directories(gaitid_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gaitid_core PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsoldense_shared)
target_compile_options(gaitid_core PRIVATE -O3)
set_target_properties(gaitid_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
