stonewalk_test(app_tests
  SOURCES cli_test.cc
  LIBS stonewalk_core stonewalk_model mujoco::mujoco)
add_dependencies(app_tests stonewalk)
