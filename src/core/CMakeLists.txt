add_library(stonewalk_core INTERFACE)  # placeholder until the module's sources land
