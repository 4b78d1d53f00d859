# One static library per folder; dependencies point one way:
# core <- model, terrain, control <- gait_files <- sim, gait <- app (render and report read
# what sim writes); run_files (the run directory's files, over core and terrain) <- sim,
# render, report, suite.
add_subdirectory(core)
add_subdirectory(model)
add_subdirectory(terrain)
add_subdirectory(run_files)
add_subdirectory(control)
add_subdirectory(gait_files)
add_subdirectory(sim)
add_subdirectory(suite)
add_subdirectory(gait)
