add_library(stonewalk_render INTERFACE)  # placeholder until the module's sources land
