# `stonewalk gait optimize` (src/app/gait_commands.cc) needs the gait optimiser.
target_link_libraries(stonewalk PRIVATE stonewalk_gait)
