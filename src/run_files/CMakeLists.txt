# The run directory's files, written by the run loop and read back by render, report and
# suite: their names, columns and keys, typed writers and readers (core <- terrain <-
# run_files <- sim, render, report, suite).
add_library(stonewalk_run_files STATIC
  csv_fields.cc
  run_json.cc
  run_paths.cc
  steps_csv.cc
  stones_json.cc
  timing_csv.cc
  trace_csv.cc)
target_include_directories(stonewalk_run_files PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stonewalk_run_files
  PUBLIC stonewalk_core stonewalk_terrain nlohmann_json::nlohmann_json
  PRIVATE stonewalk_flags)
