# Stepping-stone courses: geometry facts, MJCF (alone and composed with the robot, which
# stands on the platform under the joint-hold controller) and glTF export.
stonewalk_test(terrain_tests
  SOURCES course_test.cc stones_mjcf_test.cc course_mesh_export_test.cc
  LIBS stonewalk_terrain stonewalk_model stonewalk_sim mujoco::mujoco assimp::assimp)
