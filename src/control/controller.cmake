# The CLF-ECBF-QP controller's maths (virtual constraints, QP assembly); included by
# this folder's CMakeLists.txt after it defines stonewalk_control.
target_sources(stonewalk_control PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/virtual_constraints.cc
  ${CMAKE_CURRENT_LIST_DIR}/clf_ecbf_qp.cc)
