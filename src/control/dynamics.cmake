# Constrained dynamics (§II-B) and the contact admissibility rows of the stance
# wrench; included by this folder's CMakeLists.txt after it defines stonewalk_control.
target_sources(stonewalk_control PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/constrained_dynamics.cc
  ${CMAKE_CURRENT_LIST_DIR}/contact_constraints.cc)
