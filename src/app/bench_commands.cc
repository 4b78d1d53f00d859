// `stonewalk bench`: the performance figures of BRIEF §7.
#include "app/command_registry.h"

namespace stonewalk {

void AddBenchCommands(CLI::App&, CommandAction*) {}

}  // namespace stonewalk
