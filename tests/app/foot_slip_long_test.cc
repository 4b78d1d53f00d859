// foot_slip on the built-in walks, as a user runs them (`stonewalk run`, label long): on
// flat (the gait library) and case1 (the planned steps) over 20 steps no loaded sole slides
// 1 cm (FaultSettings::slip_distance), so no foot_slip is reported, while the largest
// slide is recorded and positive. tests/sim/fault_monitor_test.cc makes soles slide on
// purpose (by hand, and pushed on frictionless soles) and sees foot_slip reported.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/json_file.h"
#include "support/shell_command.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

TEST(FootSlip, FlatAndCase1WalkWithoutASlipOfOneCentimetre) {
  for (const std::string scenario : {"flat", "case1"}) {
    for (const int seed : {21, 22}) {
      const fs::path out = test::Scratch("slip-" + scenario + std::to_string(seed));
      fs::remove_all(out);
      const test::Command c =
          test::Stonewalk("run " + scenario + " --seed " + std::to_string(seed) +
                          " --steps 20 --no-video --no-report --out " + out.string());
      ASSERT_EQ(c.status, 0) << scenario << " seed " << seed << ": " << c.err;
      const nlohmann::json faults = ReadJson((out / "run.json").string())["faults"];
      for (const nlohmann::json& event : faults["events"]) {
        EXPECT_NE(event["kind"], "foot_slip") << scenario << " seed " << seed << ": " << event;
      }
      for (const char* foot : {"left", "right"}) {
        const double slide = faults["max_stance_slide_m"][foot].get<double>();
        EXPECT_GT(slide, 0.0) << scenario << " " << foot;  // a real sole creeps a little
        EXPECT_LT(slide, 0.01) << scenario << " seed " << seed << " " << foot;
      }
      fs::remove_all(out);
    }
  }
}

}  // namespace
}  // namespace stonewalk
