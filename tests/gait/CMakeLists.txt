stonewalk_test(gait_tests
  SOURCES collocation_test.cc coordinates_test.cc gait_problem_test.cc gait_file_test.cc
          gait_config_test.cc gait_optimizer_test.cc gait_reference_test.cc
  LIBS stonewalk_gait stonewalk_sim)
