stonewalk_test(core_tests
  SOURCES csv_test.cc scenario_test.cc run_directory_test.cc
  LIBS stonewalk_core)
