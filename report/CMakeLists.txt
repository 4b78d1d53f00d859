# Figures, metrics and HTML pages of a run (and the pages of `stonewalk robustness`), read
# from its files. OpenMP only to keep MathGL's OpenMP drawing loops on one thread.
find_package(OpenMP REQUIRED COMPONENTS CXX)
add_library(stonewalk_report STATIC
  comparison_table.cc
  figures.cc
  html_report.cc
  mathgl_output.cc
  metrics.cc
  robustness_page.cc
  run_data.cc)
target_include_directories(stonewalk_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stonewalk_report
  PUBLIC stonewalk_core stonewalk_run_files nlohmann_json::nlohmann_json
  PRIVATE mgl OpenMP::OpenMP_CXX stonewalk_flags)
