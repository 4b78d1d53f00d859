# The gait files: one optimised HZD gait (stonewalk-gait-1) and the gait library
# (stonewalk-gait-library-1), both read and written here, and the per-step interpolation
# of the library. No MuJoCo and no optimiser: the controller and the optimiser both use it.
add_library(stonewalk_gait_files STATIC
  gait_file.cc
  gait_library.cc)
target_include_directories(stonewalk_gait_files PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stonewalk_gait_files
  PUBLIC stonewalk_control stonewalk_model stonewalk_core nlohmann_json::nlohmann_json
  PRIVATE stonewalk_flags)
