// `stonewalk gait optimize`: the HZD gait optimisation (BRIEF §4).
#include "app/command_registry.h"

namespace stonewalk {

void AddGaitCommands(CLI::App&, CommandAction*) {}

}  // namespace stonewalk
