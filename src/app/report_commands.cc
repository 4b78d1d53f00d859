// `stonewalk report`: the figure report of a run directory, rebuilt from its files.
#include "app/command_registry.h"

namespace stonewalk {

void AddReportCommands(CLI::App&, CommandAction*) {}

}  // namespace stonewalk
