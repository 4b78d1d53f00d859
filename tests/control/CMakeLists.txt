stonewalk_test(control_tests
  SOURCES bezier_test.cc care_test.cc clf_test.cc cbf_test.cc step_barriers_test.cc
          contact_constraints_test.cc lip_step_planner_test.cc output_tracker_test.cc
          push_bound_test.cc
  LIBS stonewalk_control stonewalk_allocation_counter)

# QP solver tests (ALGLIB as the oracle) and benchmark.
find_package(ALGLIB REQUIRED CONFIG)
find_package(benchmark REQUIRED CONFIG)

stonewalk_test(qp_tests SOURCES qp_test.cc
               LIBS stonewalk_control stonewalk_allocation_counter ${ALGLIB_LIB})
target_include_directories(qp_tests SYSTEM PRIVATE ${ALGLIB_INCLUDE_DIRS})

add_executable(qp_benchmark qp_benchmark.cc)
target_link_libraries(qp_benchmark PRIVATE stonewalk_control benchmark::benchmark stonewalk_flags)
