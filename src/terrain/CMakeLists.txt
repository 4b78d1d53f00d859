# Seeded stepping-stone courses: geometry, MJCF fragments, glTF export.
add_library(stonewalk_terrain STATIC
  course.cc
  course_mesh_export.cc
  polygon.cc
  stones_mjcf.cc)
target_include_directories(stonewalk_terrain PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stonewalk_terrain
  PUBLIC stonewalk_core Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp stonewalk_flags)
