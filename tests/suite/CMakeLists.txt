find_package(tinyxml2 REQUIRED CONFIG)
stonewalk_test(suite_tests
  SOURCES suite_file_test.cc run_verdict_test.cc suite_cli_test.cc envelope_search_test.cc
  LIBS stonewalk_suite stonewalk_core tinyxml2::tinyxml2 opencv_core opencv_imgcodecs)
# The command-line tests run the real binary.
add_dependencies(suite_tests stonewalk)
