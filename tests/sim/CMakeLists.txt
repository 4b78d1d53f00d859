# Simulator-side tests: the MuJoCo adapter (adapter.cmake), the closed-loop controller
# tests (closed_loop.cmake), the fault monitor (faults.cmake), the physics step
# (physics_tick.cmake) and the world apart from the controller's model (world.cmake),
# each added by the module that owns it.
foreach(part adapter closed_loop faults physics_tick world)
  include(${CMAKE_CURRENT_LIST_DIR}/${part}.cmake OPTIONAL)
endforeach()
