stonewalk_test(app_tests
  SOURCES cli_test.cc media_cli_test.cc settings_cli_test.cc
  LIBS stonewalk_core stonewalk_model stonewalk_run_files mujoco::mujoco opencv_core
       opencv_imgproc opencv_imgcodecs)
add_dependencies(app_tests stonewalk)

# `stonewalk robustness`: bad input (fast), tiny grids of real runs and foot_slip on the
# built-in walks (long).
stonewalk_test(robustness_cli_tests SOURCES robustness_cli_test.cc LIBS stonewalk_core)
stonewalk_test(robustness_long_tests SOURCES robustness_long_test.cc foot_slip_long_test.cc
               LIBS stonewalk_core
               LABELS long)
add_dependencies(robustness_cli_tests stonewalk)
add_dependencies(robustness_long_tests stonewalk)
