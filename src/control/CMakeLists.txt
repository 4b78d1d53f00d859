# Control maths (Bézier virtual constraints, CARE, RES-CLF, ECBF rows, step barriers)
# and, through qp.cmake, the dense QP solver. Eigen only: never includes mujoco.h.
add_library(stonewalk_control STATIC
  bezier.cc
  care.cc
  cbf.cc
  clf.cc
  step_barriers.cc
  lip_step_planner.cc)
target_include_directories(stonewalk_control PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stonewalk_control PUBLIC Eigen3::Eigen stonewalk_flags)

include(${CMAKE_CURRENT_LIST_DIR}/qp.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/dynamics.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/controller.cmake OPTIONAL)
