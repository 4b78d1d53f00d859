stonewalk_test(app_tests
  SOURCES cli_test.cc media_cli_test.cc settings_cli_test.cc
  LIBS stonewalk_core stonewalk_model stonewalk_run_files mujoco::mujoco opencv_core
       opencv_imgproc opencv_imgcodecs)
add_dependencies(app_tests stonewalk)
