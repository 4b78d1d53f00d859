// Bad input to `stonewalk robustness` and scenario values that describe another robot
// (negative mass, no friction, ten seconds of latency): `run` and `robustness` exit 2
// naming the file and key, or the option, and write nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/shell_command.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;
using test::Scratch;
using test::Stonewalk;

fs::path WriteScenario(const std::string& name, const std::string& text) {
  const fs::path path = Scratch(name);
  std::ofstream(path) << "[walk]\nsteps = 6\n" << text;
  return path;
}

TEST(RobustnessCli, ScenarioValuesOfAnotherRobotExitTwoNamingTheKey) {
  const std::pair<const char*, const char*> bad[] = {
      {"[model]\nmass_scale = -0.5\n", "model.mass_scale"},
      {"[model]\nfriction = 0\n", "model.friction"},
      {"[model]\nspring_stiffness_scale = -1\n", "model.spring_stiffness_scale"},
      {"[model]\ntorque_limit_scale = 0\n", "model.torque_limit_scale"},
      {"[sensing]\nlatency_ticks = 10000\n", "sensing.latency_ticks"},
      {"[sensing]\nimu_noise = -0.01\n", "sensing.imu_noise"},
  };
  for (const auto& [text, key] : bad) {
    const fs::path scenario = WriteScenario("bad.toml", text);
    const fs::path out = Scratch("bad-out");
    fs::remove_all(out);
    for (const std::string command : {"run", "robustness"}) {
      const test::Command c = Stonewalk(command + " " + scenario.string() + " --out " +
                                        out.string() + (command == "run" ? " --no-video" : ""));
      EXPECT_EQ(c.status, 2) << command << " " << text << c.err;
      EXPECT_NE(c.err.find(key), std::string::npos) << command << ": " << c.err;
      EXPECT_NE(c.err.find(scenario.filename().string() + ":"), std::string::npos) << c.err;
      EXPECT_FALSE(fs::exists(out)) << command << " wrote " << out;
    }
  }
}

TEST(RobustnessCli, BadOptionsExitTwoNamingTheOptionAndWriteNothing) {
  const fs::path out = Scratch("bad-options");
  fs::remove_all(out);
  const std::pair<const char*, const char*> bad[] = {
      {"--phases 1.5", "--phases"},
      {"--push-step 0", "--push-step"},
      {"--push-step 9 --steps 10", "--push-step"},
      {"--directions 0", "--directions"},
      {"--seeds 5-2", "--seeds"},
      {"--keys model.density", "--keys"},
      {"--only both", "--only"},
      {"--push-duration 2", "--push-duration"},
  };
  for (const auto& [args, key] : bad) {
    const test::Command c = Stonewalk("robustness case1 --out " + out.string() + " " + args);
    EXPECT_EQ(c.status, 2) << args << ": " << c.err;
    EXPECT_NE(c.err.find(key), std::string::npos) << args << ": " << c.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  const test::Command missing = Stonewalk("robustness case1");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("--out"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace stonewalk
