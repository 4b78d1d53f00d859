add_library(stonewalk_sim INTERFACE)  # placeholder until the module's sources land
