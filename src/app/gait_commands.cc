// `stonewalk gait optimize [--config FILE] --out FILE.json`: the HZD gait optimisation
// (BRIEF §4, src/gait/). Progress goes to stderr. Exit 0 and the gait file written
// (through a temporary file renamed into place) when IPOPT reports Solve_Succeeded;
// exit 1 with IPOPT's status (or the wall-time limit it hit) on stderr, and nothing
// written, when it does not converge; exit 2 for a bad config or --out.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/command_registry.h"
#include "app/commands.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/json_file.h"
#include "gait/gait_optimizer.h"

namespace stonewalk {
namespace {

struct GaitOptimizeOptions {
  std::string config;
  std::string out;
};

int GaitOptimizeCommand(const GaitOptimizeOptions& options) {
  const gait::GaitConfig config =
      options.config.empty() ? gait::GaitConfig{} : gait::LoadGaitConfig(options.config);
  const std::filesystem::path out(options.out);
  const std::filesystem::path parent = out.has_parent_path() ? out.parent_path() : ".";
  if (!std::filesystem::is_directory(parent)) {
    throw InputError("<command line>", 0, "--out", "directory " + parent.string() + " does not exist");
  }
  const int every = config.solver.print_every;
  const gait::GaitResult result = gait::OptimizeGait(config, [every](const gait::IterationInfo& info) {
    if (info.iteration % every == 0) {
      std::fprintf(stderr, "gait: iter %5d  objective %.6e  infeasibility %.3e  dual %.3e  %.1f s\n",
                   info.iteration, info.objective, info.infeasibility, info.dual_infeasibility,
                   info.elapsed);
    }
    return !InterruptRequested();  // SIGINT/SIGTERM stop IPOPT at this iteration
  });
  ThrowIfInterrupted();
  std::fprintf(stderr,
               "gait: %s after %d iterations, constraint violation %.3e (worst: %s), objective %.6f, %.1f s\n",
               result.status.c_str(), result.iterations, result.constraint_violation,
               result.worst_constraint.c_str(), result.objective, result.wall_time);
  if (result.wall_time_exceeded) {
    std::fprintf(
        stderr,
        "stonewalk: gait optimisation stopped at the wall-time limit solver.max_wall_time = %g s "
        "after %d iterations (%.1f s); %s not written\n",
        config.solver.max_wall_time, result.iterations, result.wall_time, options.out.c_str());
    return 1;
  }
  if (!result.converged) {
    std::fprintf(stderr, "stonewalk: gait optimisation did not converge (IPOPT status %s, code %d); %s not written\n",
                 result.status.c_str(), result.status_code, options.out.c_str());
    return 1;
  }
  const std::string staging = options.out + ".partial-" + std::to_string(getpid());
  WriteJson(staging, result.gait);
  std::filesystem::rename(staging, out);
  const auto& achieved = result.gait["achieved"];
  std::printf("gait: step length %.4f m, width %.4f m, speed %.4f m/s, cost of transport %.4f -> %s\n",
              achieved["step_length"].get<double>(), achieved["step_width"].get<double>(),
              achieved["speed"].get<double>(), achieved["cost_of_transport"].get<double>(), options.out.c_str());
  return 0;
}

}  // namespace

void AddGaitCommands(CLI::App& app, CommandAction* selected) {
  CLI::App* gait_cmd = app.add_subcommand("gait", "Periodic gait design");
  gait_cmd->require_subcommand(1);
  auto options = std::make_shared<GaitOptimizeOptions>();
  CLI::App* optimize = gait_cmd->add_subcommand(
      "optimize", "HZD gait optimisation (direct collocation, IPOPT); exit 1 if it does not converge");
  optimize->add_option("--config", options->config, "gait config TOML (default: built-in settings)");
  optimize->add_option("--out", options->out, "gait file to write (JSON)")->required();
  optimize->callback([=] { *selected = [options] { return GaitOptimizeCommand(*options); }; });
}

}  // namespace stonewalk
