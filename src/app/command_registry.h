// How the stonewalk subcommands plug into the command line. Each family of commands
// lives in its own file and registers its subcommands here; when the user selects
// one, its parsed options are bound into an action that main() runs inside one
// error handler (InputError -> exit 2, anything else -> exit 3).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace stonewalk {

// Runs the selected command and returns the process exit status (docs/method.md §7).
using CommandAction = std::function<int()>;

// Each registers its subcommands on `app`; the one the user picks stores its
// action in *selected (from a CLI11 callback, i.e. after its options are parsed).
void AddRunCommands(CLI::App& app, CommandAction* selected);         // run, demo
void AddRenderCommands(CLI::App& app, CommandAction* selected);      // render, snapshot
void AddReportCommands(CLI::App& app, CommandAction* selected);      // report
void AddGaitCommands(CLI::App& app, CommandAction* selected);        // gait optimize
void AddBenchCommands(CLI::App& app, CommandAction* selected);       // bench
void AddSuiteCommands(CLI::App& app, CommandAction* selected);       // suite, suite merge
void AddRobustnessCommands(CLI::App& app, CommandAction* selected);  // robustness

}  // namespace stonewalk
