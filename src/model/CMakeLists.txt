# stonewalk_model: the DURUS-like MJCF loader, joint map, left/right symmetry, scene
# composition (inline meshes), the standing-pose solver and the MuJoCo adapter (the
# robot's state and dynamics read from mjData).
find_package(tinyxml2 REQUIRED CONFIG)

add_library(stonewalk_model STATIC
  joint_map.cc
  model.cc
  mujoco_adapter.cc
  scene.cc
  stand_pose.cc
  symmetry.cc)
target_include_directories(stonewalk_model PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stonewalk_model
  PUBLIC mujoco::mujoco Eigen3::Eigen stonewalk_core
  PRIVATE assimp::assimp tinyxml2::tinyxml2 stonewalk_flags)

# Procedural visual meshes: `durus_meshes OUT_DIR` writes the link shells as binary STL.
add_library(stonewalk_mesh_generator STATIC mesh_generator.cc)
target_include_directories(stonewalk_mesh_generator PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stonewalk_mesh_generator
  PUBLIC Eigen3::Eigen PRIVATE assimp::assimp stonewalk_flags)
add_executable(durus_meshes durus_meshes_main.cc)
target_link_libraries(durus_meshes PRIVATE stonewalk_mesh_generator stonewalk_flags)

# `durus_stand_pose`: solves the `stand` keyframe and prints it as an MJCF <key>.
add_executable(durus_stand_pose stand_pose_main.cc)
target_link_libraries(durus_stand_pose PRIVATE stonewalk_model stonewalk_flags)
