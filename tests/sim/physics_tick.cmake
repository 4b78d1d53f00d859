# PhysicsTick steps bit-identically to mj_forward + mj_step; included by
# tests/sim/CMakeLists.txt.
stonewalk_test(physics_tick_tests
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/physics_tick_test.cc
  LIBS stonewalk_sim)
