add_library(stonewalk_model INTERFACE)  # placeholder until the module's sources land
