# One static library per folder; dependencies point one way:
# core <- model, terrain, control <- sim <- app (render and report read what sim writes);
# run_files (the run directory's files, over core and terrain) <- sim, render, report, suite.
add_subdirectory(core)
add_subdirectory(model)
add_subdirectory(terrain)
add_subdirectory(run_files)
add_subdirectory(control)
add_subdirectory(sim)
add_subdirectory(suite)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gait/CMakeLists.txt)
  add_subdirectory(gait)
endif()
