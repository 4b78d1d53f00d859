# The simulation: the run loop (contacts, domains, disturbances, faults, the run's
# statistics; its files written through run_files) and the walking controller of
# `stonewalk run` with the references it tracks.
add_library(stonewalk_sim STATIC
  centre_of_mass.cc
  clf_qp_controller.cc
  contact_monitor.cc
  disturbances.cc
  fault_monitor.cc
  gait_steps.cc
  hybrid_tracker.cc
  joint_hold_controller.cc
  mujoco_messages.cc
  physics_tick.cc
  planned_steps.cc
  pose_solver.cc
  run_loop.cc
  tick_statistics.cc
  touchdown_log.cc
  walking_controller.cc
  walking_settings.cc
  world_mismatch.cc)
target_include_directories(stonewalk_sim PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stonewalk_sim
  PUBLIC stonewalk_core stonewalk_control stonewalk_gait_files stonewalk_model
         stonewalk_terrain stonewalk_run_files mujoco::mujoco
  PRIVATE stonewalk_flags)
