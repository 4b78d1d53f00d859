# The MuJoCo adapter and the constrained dynamics checked against MuJoCo (Jacobians,
# J̇q̇, M and bias, contact wrenches, a foot welded to the world); included by
# tests/sim/CMakeLists.txt.
stonewalk_test(adapter_tests
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/mujoco_adapter_test.cc
  LIBS stonewalk_sim stonewalk_control stonewalk_allocation_counter)
