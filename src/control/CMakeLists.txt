# Control maths: Bézier virtual constraints, CARE, RES-CLF, ECBF rows, step barriers, the
# pendulum step planner and its push bound, the constrained dynamics, the contact rows, the
# dense QP solver and the CLF-ECBF-QP. Eigen only: never includes mujoco.h.
add_library(stonewalk_control STATIC
  bezier.cc
  care.cc
  cbf.cc
  clf.cc
  clf_ecbf_qp.cc
  constrained_dynamics.cc
  contact_constraints.cc
  lip_step_planner.cc
  push_bound.cc
  qp.cc
  step_barriers.cc
  virtual_constraints.cc)
target_include_directories(stonewalk_control PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stonewalk_control PUBLIC Eigen3::Eigen stonewalk_flags)
