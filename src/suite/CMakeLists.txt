# Suites of runs: the suite file, the pass verdict, summary.json and the pages made
# from it (summary.csv, junit.xml, index.html); the edge search of `stonewalk robustness`.
add_library(stonewalk_suite STATIC
  envelope_search.cc
  run_verdict.cc
  suite_file.cc
  suite_pages.cc
  suite_summary.cc)
target_include_directories(stonewalk_suite PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stonewalk_suite
  PUBLIC stonewalk_core stonewalk_run_files nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus stonewalk_flags)
