# Simulator-side tests: the MuJoCo adapter (adapter.cmake), the closed-loop controller
# tests (closed_loop.cmake), the fault monitor (faults.cmake) and the physics step
# (physics_tick.cmake), each added by the module that owns it.
foreach(part adapter closed_loop faults physics_tick)
  include(${CMAKE_CURRENT_LIST_DIR}/${part}.cmake OPTIONAL)
endforeach()
