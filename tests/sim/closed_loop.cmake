# The CLF-ECBF-QP controller in closed loop on the DURUS model (closed_loop_tests) and
# the timing of one control tick (control_tick_benchmark, reports only); included by
# tests/sim/CMakeLists.txt.
stonewalk_test(closed_loop_tests
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/closed_loop_test.cc
  LIBS stonewalk_sim stonewalk_control stonewalk_model)

find_package(benchmark REQUIRED CONFIG)
add_executable(control_tick_benchmark ${CMAKE_CURRENT_LIST_DIR}/control_tick_benchmark.cc)
target_link_libraries(control_tick_benchmark
  PRIVATE stonewalk_sim stonewalk_control stonewalk_model stonewalk_allocation_counter
          benchmark::benchmark stonewalk_flags)

# The walking controller in the run loop (closed_loop_walk_tests): its start sequence,
# steps, and ticks free of heap allocations (counted by stonewalk_allocation_counter).
stonewalk_test(closed_loop_walk_tests
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/closed_loop_walk_test.cc
  LIBS stonewalk_sim stonewalk_control stonewalk_model stonewalk_core
       stonewalk_allocation_counter)

# The walking controller on the paper's stepping-stone courses (stepping_stones_tests), and
# their full 30 steps on seeds 21-30 (stepping_stones_long_tests, label `long`).
stonewalk_test(stepping_stones_tests
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/stepping_stones_test.cc
  LIBS stonewalk_sim stonewalk_control stonewalk_model stonewalk_core)
stonewalk_test(stepping_stones_long_tests
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/stepping_stones_long_test.cc
  LIBS stonewalk_sim stonewalk_control stonewalk_model stonewalk_core
  LABELS long)

# The walking controller's hand-over to the optimised HZD gait on flat ground
# (gait_walk_tests).
stonewalk_test(gait_walk_tests
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/gait_walk_test.cc
  LIBS stonewalk_sim stonewalk_control stonewalk_model stonewalk_core)

# The shipped gait library and its per-step interpolation (gait_library_tests), and the
# walking controller on it in closed loop (library_walk_tests).
stonewalk_test(gait_library_tests
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/gait_library_test.cc
  LIBS stonewalk_sim stonewalk_control stonewalk_model stonewalk_core)
stonewalk_test(library_walk_tests
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/library_walk_test.cc
  LIBS stonewalk_sim stonewalk_control stonewalk_model stonewalk_core)

# The planned references: spread over ticks, their remaining part, the hold
# (planned_steps_tests).
stonewalk_test(planned_steps_tests
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/planned_steps_test.cc
  LIBS stonewalk_sim stonewalk_control stonewalk_model stonewalk_core)

# The walking controller's settings table and docs/controller_settings.md
# (walking_settings_tests).
stonewalk_test(walking_settings_tests
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/walking_settings_test.cc
  LIBS stonewalk_sim stonewalk_core)
