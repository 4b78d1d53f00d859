// stonewalk: DURUS walking over stepping stones with a CLF-ECBF-QP controller.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "app/commands.h"
#include "core/error.h"

int main(int argc, char** argv) {
  using namespace stonewalk;
  CLI::App app{
      "stonewalk: dynamic walking of a DURUS-like humanoid over stepping stones with a\n"
      "CLF-ECBF-QP controller (Nguyen et al., CDC 2016), simulated in MuJoCo."};
  app.require_subcommand(1);

  RunCommandOptions run;
  std::uint64_t seed = 0;
  int steps = 0;
  CLI::App* run_cmd = app.add_subcommand("run", "Simulate one scenario into a run directory");
  run_cmd->add_option("SCENARIO", run.scenario, "flat, case1, case2, case3 or a .toml file")
      ->required();
  auto* seed_opt = run_cmd->add_option("--seed", seed, "terrain seed (overrides the scenario)");
  auto* steps_opt = run_cmd->add_option("--steps", steps, "number of steps (overrides the scenario)");
  run_cmd->add_option("--out", run.out, "run directory (default output/<scenario>)");
  bool no_video = false, no_report = false;
  run_cmd->add_flag("--no-video", no_video, "do not render video.mp4");
  run_cmd->add_flag("--no-report", no_report, "do not write figures/ and report.html");

  std::string demo_out = "output";
  CLI::App* demo_cmd =
      app.add_subcommand("demo", "Run flat, case1, case2 and case3 with an index page");
  demo_cmd->add_option("--out", demo_out, "output directory (default output)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  InstallSignalHandlers();
  try {
    if (*run_cmd) {
      if (*seed_opt) run.seed = seed;
      if (*steps_opt) run.steps = steps;
      run.video = !no_video;
      run.report = !no_report;
      return RunCommand(run);
    }
    if (*demo_cmd) return DemoCommand(demo_out);
  } catch (const InputError& e) {
    std::fprintf(stderr, "stonewalk: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stonewalk: internal error: %s\n", e.what());
    return 3;
  }
  return 3;
}
