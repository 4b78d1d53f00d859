add_library(stonewalk_sim STATIC
  mujoco_adapter.cc)
target_include_directories(stonewalk_sim PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stonewalk_sim
  PUBLIC stonewalk_core stonewalk_control mujoco::mujoco
  PRIVATE stonewalk_flags)

# The run loop (lead): contacts, domains, disturbances, controllers, the run's statistics;
# its files are written through run_files.
target_sources(stonewalk_sim PRIVATE
  contact_monitor.cc
  disturbances.cc
  fault_monitor.cc
  hybrid_tracker.cc
  joint_hold_controller.cc
  mujoco_messages.cc
  physics_tick.cc
  run_loop.cc
  tick_statistics.cc
  touchdown_log.cc
  world_mismatch.cc)
target_link_libraries(stonewalk_sim PUBLIC stonewalk_model stonewalk_terrain stonewalk_run_files)
include(${CMAKE_CURRENT_LIST_DIR}/controller.cmake OPTIONAL)
