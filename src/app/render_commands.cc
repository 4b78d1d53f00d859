// `stonewalk render` and `stonewalk snapshot`: rendering a run directory again.
#include "app/command_registry.h"

namespace stonewalk {

void AddRenderCommands(CLI::App&, CommandAction*) {}

}  // namespace stonewalk
