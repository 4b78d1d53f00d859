# The DURUS-like model: dimensions, names, masses and inertias, symmetry, contact
# settings, the stand keyframe, the foot springs under the joint-hold controller, and
# the procedural visual shells.
stonewalk_test(model_tests
  SOURCES durus_model_test.cc mesh_generator_test.cc spring_test.cc stand_pose_test.cc
  LIBS stonewalk_model stonewalk_mesh_generator stonewalk_sim)
