# The run directory's files: each writer and reader of run_files on its own (round trips,
# errors naming file, line and key).
stonewalk_test(run_files_tests
  SOURCES csv_files_test.cc run_json_test.cc stones_json_test.cc
  LIBS stonewalk_run_files)
