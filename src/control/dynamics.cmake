# Constrained dynamics (§II-B), owned by the dynamics engineer; included by this
# folder's CMakeLists.txt after it defines stonewalk_control.
target_sources(stonewalk_control PRIVATE ${CMAKE_CURRENT_LIST_DIR}/constrained_dynamics.cc)
