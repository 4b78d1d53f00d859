stonewalk_test(control_tests
  SOURCES bezier_test.cc care_test.cc clf_test.cc
  LIBS stonewalk_control)

include(${CMAKE_CURRENT_LIST_DIR}/qp.cmake OPTIONAL)
