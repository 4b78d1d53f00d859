# Simulator-side tests: the MuJoCo adapter (adapter.cmake), the closed-loop controller
# tests (closed_loop.cmake) and the fault monitor (faults.cmake), each added by the
# module that owns it.
foreach(part adapter closed_loop faults)
  include(${CMAKE_CURRENT_LIST_DIR}/${part}.cmake OPTIONAL)
endforeach()
