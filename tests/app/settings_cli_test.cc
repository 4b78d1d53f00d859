// The [controller.<table>] settings from the command line: a value changes the run and
// run.json records it; a misspelt key is exit 2 naming the file, line and key, with
// nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/shell_command.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;
using test::Scratch;
using test::Shell;

std::string Bin() { return std::getenv("STONEWALK_BIN"); }

// The built-in flat scenario's text with `extra` appended.
fs::path WriteScenario(const std::string& name, const std::string& extra) {
  const fs::path path = Scratch(name + ".toml");
  std::ifstream in(std::string(STONEWALK_SOURCE_DIR) + "/assets/scenarios/flat.toml");
  std::ofstream out(path);
  out << in.rdbuf() << "\n" << extra;
  return path;
}

TEST(SettingsCli, ATableValueChangesTheSettingAndRunJsonShowsIt) {
  const fs::path scenario =
      WriteScenario("clearance", "[controller.planned]\nswing_clearance = 0.07\n");
  const fs::path plain = WriteScenario("plain", "");
  const fs::path out = Scratch("clearance_run"), base = Scratch("plain_run");
  fs::remove_all(out);
  fs::remove_all(base);
  const std::string common = " --steps 2 --no-video --no-report";
  ASSERT_EQ(Shell(Bin() + " run " + scenario.string() + " --out " + out.string() + common).status,
            0);
  ASSERT_EQ(Shell(Bin() + " run " + plain.string() + " --out " + base.string() + common).status, 0);
  const nlohmann::json changed = nlohmann::json::parse(test::ReadText(out / "run.json"));
  const nlohmann::json nominal = nlohmann::json::parse(test::ReadText(base / "run.json"));
  EXPECT_DOUBLE_EQ(changed["controller_settings"]["planned"]["swing_clearance"].get<double>(),
                   0.07);
  EXPECT_DOUBLE_EQ(nominal["controller_settings"]["planned"]["swing_clearance"].get<double>(),
                   0.09);
  // The lower swing changes the motion itself, not only the record.
  EXPECT_NE(test::ReadText(out / "trace.csv"), test::ReadText(base / "trace.csv"));
  fs::remove_all(out);
  fs::remove_all(base);
}

TEST(SettingsCli, AMisspeltKeyIsExitTwoNamingFileLineAndKey) {
  const fs::path scenario =
      WriteScenario("misspelt", "[controller.planned]\nswing_clearence = 0.07\n");
  const fs::path out = Scratch("misspelt_run");
  fs::remove_all(out);
  const test::Command c =
      Shell(Bin() + " run " + scenario.string() + " --out " + out.string() + " --no-video");
  EXPECT_EQ(c.status, 2);
  // The flat scenario's lines, a blank line, the table header, then the key.
  std::ifstream in(std::string(STONEWALK_SOURCE_DIR) + "/assets/scenarios/flat.toml");
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  const std::string where =
      scenario.string() + ":" + std::to_string(lines + 3) + ": controller.planned.swing_clearence";
  EXPECT_NE(c.err.find(where), std::string::npos) << c.err;
  EXPECT_NE(c.err.find("did you mean swing_clearance?"), std::string::npos) << c.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace stonewalk
