stonewalk_test(control_tests
  SOURCES bezier_test.cc care_test.cc clf_test.cc cbf_test.cc step_barriers_test.cc
          contact_constraints_test.cc lip_step_planner_test.cc output_tracker_test.cc
  LIBS stonewalk_control stonewalk_allocation_counter)

include(${CMAKE_CURRENT_LIST_DIR}/qp.cmake OPTIONAL)
