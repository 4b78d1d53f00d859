// `stonewalk report RUN_DIR`: the figure report of a run directory, rebuilt from its
// files alone (figures/ and report.html). A missing or malformed input file throws
// InputError, which main() turns into exit 2 before anything is written.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/command_registry.h"
#include "core/error.h"
#include "report/html_report.h"

namespace stonewalk {

void AddReportCommands(CLI::App& app, CommandAction* selected) {
  auto run_dir = std::make_shared<std::string>();
  CLI::App* report = app.add_subcommand(
      "report", "Rebuild figures/ and report.html of a run directory from its files");
  report->add_option("RUN_DIR", *run_dir, "a run directory written by `stonewalk run`")->required();
  report->callback([=] {
    *selected = [run_dir] {
      std::error_code ec;
      if (!std::filesystem::is_directory(*run_dir, ec)) {
        throw InputError(*run_dir, 0, "RUN_DIR", "not a directory");
      }
      WriteRunReport(*run_dir);
      std::printf("report: %s\n",
                  (std::filesystem::path(*run_dir) / "report.html").string().c_str());
      return 0;
    };
  });
}

}  // namespace stonewalk
