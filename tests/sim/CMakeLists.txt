# Simulator-side tests: the MuJoCo adapter, the closed-loop controllers, the fault
# monitor, the physics step and the world apart from the controller's model.

# The MuJoCo adapter and the constrained dynamics checked against MuJoCo (Jacobians,
# J̇q̇, M and bias, contact wrenches, a foot welded to the world).
stonewalk_test(adapter_tests
  SOURCES mujoco_adapter_test.cc
  LIBS stonewalk_sim stonewalk_control stonewalk_allocation_counter)

# The CLF-ECBF-QP controller in closed loop on the DURUS model (closed_loop_tests) and
# the timing of one control tick (control_tick_benchmark, reports only).
stonewalk_test(closed_loop_tests
  SOURCES closed_loop_test.cc barrier_frame_test.cc stance_damping_test.cc
  LIBS stonewalk_sim stonewalk_control stonewalk_model)

find_package(benchmark REQUIRED CONFIG)
add_executable(control_tick_benchmark control_tick_benchmark.cc)
target_link_libraries(control_tick_benchmark
  PRIVATE stonewalk_sim stonewalk_control stonewalk_model stonewalk_allocation_counter
          benchmark::benchmark stonewalk_flags)

# The walking controller in the run loop (closed_loop_walk_tests): its start sequence,
# steps, and ticks free of heap allocations (counted by stonewalk_allocation_counter).
stonewalk_test(closed_loop_walk_tests
  SOURCES closed_loop_walk_test.cc
  LIBS stonewalk_sim stonewalk_control stonewalk_model stonewalk_core
       stonewalk_allocation_counter)

# The walking controller on the paper's stepping-stone courses (stepping_stones_tests), and
# their full 30 steps on seeds 21-30 (stepping_stones_long_tests, label `long`).
stonewalk_test(stepping_stones_tests
  SOURCES stepping_stones_test.cc
  LIBS stonewalk_sim stonewalk_control stonewalk_model stonewalk_core)
stonewalk_test(stepping_stones_long_tests
  SOURCES stepping_stones_long_test.cc
  LIBS stonewalk_sim stonewalk_control stonewalk_model stonewalk_core
  LABELS long)

# The walking controller's hand-over to the optimised HZD gait on flat ground
# (gait_walk_tests).
stonewalk_test(gait_walk_tests
  SOURCES gait_walk_test.cc
  LIBS stonewalk_sim stonewalk_control stonewalk_model stonewalk_core)

# The shipped gait library and its per-step interpolation (gait_library_tests), and the
# walking controller on it in closed loop (library_walk_tests).
stonewalk_test(gait_library_tests
  SOURCES gait_library_test.cc
  LIBS stonewalk_sim stonewalk_control stonewalk_model stonewalk_core)
# The library's one step of preview across (sim/gait_steps.h).
stonewalk_test(step_preview_tests
  SOURCES step_preview_test.cc
  LIBS stonewalk_sim stonewalk_control stonewalk_model stonewalk_core)
stonewalk_test(library_walk_tests
  SOURCES library_walk_test.cc
  LIBS stonewalk_sim stonewalk_control stonewalk_model stonewalk_core)

# The planned references: spread over ticks, their remaining part, the hold
# (planned_steps_tests).
stonewalk_test(planned_steps_tests
  SOURCES planned_steps_test.cc
  LIBS stonewalk_sim stonewalk_control stonewalk_model stonewalk_core)

# The walking controller's settings table and docs/controller_settings.md
# (walking_settings_tests).
stonewalk_test(walking_settings_tests
  SOURCES walking_settings_test.cc
  LIBS stonewalk_sim stonewalk_model stonewalk_core)

# The fault monitor's non-finite checks on the DURUS model.
stonewalk_test(fault_monitor_tests
  SOURCES fault_monitor_test.cc
  LIBS stonewalk_sim stonewalk_model)

# PhysicsTick steps bit-identically to mj_forward + mj_step.
stonewalk_test(physics_tick_tests
  SOURCES physics_tick_test.cc
  LIBS stonewalk_sim)

# The simulated world apart from the controller's model ([model], [sensing]).
stonewalk_test(world_mismatch_tests
  SOURCES world_mismatch_test.cc
  LIBS stonewalk_sim stonewalk_model)
