# Simulator-side tests: the MuJoCo adapter (adapter.cmake) and the closed-loop
# controller tests (closed_loop.cmake), each added by the module that owns it.
foreach(part adapter closed_loop physics_tick)
  include(${CMAKE_CURRENT_LIST_DIR}/${part}.cmake OPTIONAL)
endforeach()
