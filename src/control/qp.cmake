# The dense QP solver (included by src/control/CMakeLists.txt into stonewalk_control).
target_sources(stonewalk_control PRIVATE ${CMAKE_CURRENT_LIST_DIR}/qp.cc)
