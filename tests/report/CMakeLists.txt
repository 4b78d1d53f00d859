find_package(tinyxml2 REQUIRED CONFIG)
stonewalk_test(report_tests
  SOURCES comparison_table_test.cc figures_test.cc metrics_test.cc html_report_test.cc
          browser_test.cc synthetic_run.cc
          test_util.cc
  LIBS stonewalk_report stonewalk_run_files stonewalk_core tinyxml2::tinyxml2 opencv_core
       opencv_imgproc opencv_imgcodecs opencv_videoio)
# The command-line tests run the real binary.
add_dependencies(report_tests stonewalk)
