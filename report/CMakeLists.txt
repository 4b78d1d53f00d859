add_library(stonewalk_report INTERFACE)  # placeholder until the module's sources land
