# stonewalk_gait: HZD gait optimisation by direct collocation with IPOPT (docs/method.md §4).
add_library(stonewalk_gait STATIC
  collocation.cc
  coordinates.cc
  gait_config.cc
  gait_constraints.cc
  gait_library.cc
  gait_optimizer.cc
  gait_outputs.cc
  gait_problem.cc
  impact.cc
  initial_guess.cc
  robot_evaluator.cc)
target_include_directories(stonewalk_gait PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stonewalk_gait
  PUBLIC stonewalk_gait_files stonewalk_model stonewalk_control stonewalk_core PkgConfig::IPOPT
         Threads::Threads
  PRIVATE stonewalk_flags)
target_link_libraries(stonewalk_gait PUBLIC tomlplusplus::tomlplusplus)
