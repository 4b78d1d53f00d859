// stonewalk: DURUS walking over stepping stones with a CLF-ECBF-QP controller.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "app/command_registry.h"
#include "app/commands.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "sim/mujoco_messages.h"

int main(int argc, char** argv) {
  using namespace stonewalk;
  CLI::App app{
      "stonewalk: dynamic walking of a DURUS-like humanoid over stepping stones with a\n"
      "CLF-ECBF-QP controller (Nguyen et al., CDC 2016), simulated in MuJoCo.\n"
      "Exit status: 0 success, 1 the robot fell or missed a stone (outputs written),\n"
      "2 bad input (nothing written), 3 internal error, 130 interrupted."};
  app.require_subcommand(1);

  CommandAction selected;
  AddRunCommands(app, &selected);
  AddRenderCommands(app, &selected);
  AddReportCommands(app, &selected);
  AddGaitCommands(app, &selected);
  AddBenchCommands(app, &selected);
  AddSuiteCommands(app, &selected);
  AddRobustnessCommands(app, &selected);

  InstallInterruptHandlers();
  InstallMujocoMessageHandlers();
  try {
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      if (e.get_exit_code() == 0) return app.exit(e);  // --help
      std::fprintf(stderr, "stonewalk: <command line>: %s (see --help)\n", e.what());
      return 2;
    }
    return selected ? selected() : 3;
  } catch (const Interrupted&) {
    std::fprintf(
        stderr,
        "stonewalk: interrupted; no partial output kept (a suite keeps its finished runs, a "
        "gait library its finished gaits), earlier outputs left as they were\n");
    return 130;
  } catch (const InputError& e) {
    std::fprintf(stderr, "stonewalk: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stonewalk: internal error: %s\n", e.what());
    return 3;
  }
}
