# The run directory's files: each writer and reader of run_files on its own (round trips,
# errors naming file, line and key), and real run directories read back by every reader
# (run_files, report, render, suite), so the writer and the readers cannot drift apart.
stonewalk_test(run_files_tests
  SOURCES csv_files_test.cc run_json_test.cc stones_json_test.cc real_run_test.cc
  LIBS stonewalk_run_files stonewalk_sim stonewalk_report stonewalk_render stonewalk_suite)
