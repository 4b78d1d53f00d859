# The simulated world apart from the controller's model ([model], [sensing]); included by
# tests/sim/CMakeLists.txt.
stonewalk_test(world_mismatch_tests
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/world_mismatch_test.cc
  LIBS stonewalk_sim stonewalk_model)
