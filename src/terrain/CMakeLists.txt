add_library(stonewalk_terrain INTERFACE)  # placeholder until the module's sources land
