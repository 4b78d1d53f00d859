add_library(stonewalk_control INTERFACE)  # placeholder until the module's sources land
