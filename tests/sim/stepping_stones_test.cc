// The walking controller on the paper's stepping-stone courses (issue 5), from the run's
// own files: the built-in case1 (length 22–50 cm), case2 (width 12–33 cm) and case3
// (both), and explicit courses alternating the extremes of the width (12 ↔ 33 cm), the
// length (22 ↔ 50 cm) and both together every step. Each must land every touchdown on its stone and inside its ±2.5 cm window, with
// no QP failure, no torque past its limit and every barrier h ≥ −1e-3 m over the run.
// The random cases take fewer steps than the issue's 30 to keep CI short (docs/status.md
// has the 30-step figures); the length alternations take all 30, since with the output
// convergence of earlier sessions (ε 0.07) the 22 ↔ 50 cm one first missed at step 15.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/csv.h"
#include "core/json_file.h"
#include "core/scenario.h"
#include "model/model.h"
#include "sim/run_loop.h"
#include "sim/walking_controller.h"

namespace stonewalk {
namespace {

constexpr int kSteps = 12;
constexpr int kIssueSteps = 30;

// Simulates `scenario` for `count` steps into a fresh directory and checks the issue's
// criteria from what the run wrote; with `run_json`, also gives back run.json.
void ExpectEveryStepOnItsStone(Scenario scenario, const std::string& name, int count = kSteps,
                               nlohmann::json* run_json = nullptr) {
  scenario.walk.steps = count;
  RunSettings settings;
  settings.robot_xml = DefaultModelPath();
  const auto dir = std::filesystem::temp_directory_path() / ("stonewalk_stones_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const RunOutcome outcome =
      SimulateRun(scenario, settings, WalkingControllerFactory(scenario), dir.string());
  EXPECT_EQ(outcome.status, RunStatus::kCompleted) << outcome.summary["failure"].dump();

  const CsvTable steps = ReadCsv((dir / "steps.csv").string());
  ASSERT_EQ(steps.rows.size(), static_cast<size_t>(count));
  for (size_t i = 0; i < steps.rows.size(); ++i) {
    EXPECT_LE(std::abs(steps.number(i, steps.column("length_error"))), 0.025) << "step " << i;
    EXPECT_LE(std::abs(steps.number(i, steps.column("width_error"))), 0.025) << "step " << i;
    EXPECT_EQ(steps.number(i, steps.column("on_stone")), 1.0) << "step " << i;
  }
  const nlohmann::json run = ReadJson((dir / "run.json").string());
  EXPECT_EQ(run["qp"]["failures"].get<int>(), 0);
  for (const char* h : {"h1", "h2", "h3", "h4"}) {
    ASSERT_TRUE(run["barrier_min"][h].is_number()) << h;
    EXPECT_GE(run["barrier_min"][h].get<double>(), -1e-3) << h;
  }
  const CsvTable trace = ReadCsv((dir / "trace.csv").string());
  for (int k = 0; k < 15; ++k) {
    const int column = trace.column("ctrl" + std::to_string(k));
    for (size_t i = 0; i < trace.rows.size(); ++i) {
      ASSERT_LE(std::abs(trace.number(i, column)), 250.0) << "ctrl" << k << " row " << i;
    }
  }
  std::filesystem::remove_all(dir);
  if (run_json != nullptr) *run_json = run;
}

TEST(SteppingStones, Case1LengthVariesFrom22To50Centimetres) {
  ExpectEveryStepOnItsStone(LoadScenario("case1"), "case1");
}

TEST(SteppingStones, Case2WidthVariesFrom12To33Centimetres) {
  ExpectEveryStepOnItsStone(LoadScenario("case2"), "case2");
}

TEST(SteppingStones, Case3LengthAndWidthVary) {
  ExpectEveryStepOnItsStone(LoadScenario("case3"), "case3");
}

// Early in the swing, knee bent and hip still back, a world-flat swing sole needs the
// ankle at its −0.8 rad pitch stop; the toe-down swing sole keeps it off. On this
// course (seed 4) a flat swing sole reached the stop at steps 5, 10 and 11.
TEST(SteppingStones, SwingAnkleStaysOffItsPitchStopOnLongAndShortSteps) {
  Scenario scenario = LoadScenario("case1");
  scenario.terrain.seed = 4;
  nlohmann::json run;
  ExpectEveryStepOnItsStone(scenario, "case1_seed4", kSteps, &run);
  ASSERT_TRUE(run["faults"]["events"].is_array());
  for (const nlohmann::json& event : run["faults"]["events"]) {
    const std::string detail = event["detail"].get<std::string>();
    EXPECT_FALSE(event["kind"] == "joint_limit" && detail.find("ankle_pitch") != std::string::npos)
        << detail << " at its stop in step " << event["step"] << ", t = " << event["t"];
  }
}

TEST(SteppingStones, WidthAlternatingBetweenItsExtremesEveryStep) {
  Scenario scenario = LoadScenario("flat");
  scenario.terrain.targets.clear();
  for (int i = 0; i < kSteps; ++i) {
    scenario.terrain.targets.push_back({0.366, i % 2 == 0 ? 0.12 : 0.33});
  }
  ExpectEveryStepOnItsStone(scenario, "alternating_width");
}

TEST(SteppingStones, LengthAlternatingBetweenItsExtremesEveryStep) {
  Scenario scenario = LoadScenario("flat");
  scenario.terrain.targets.clear();
  for (int i = 0; i < kIssueSteps; ++i) {
    scenario.terrain.targets.push_back({i % 2 == 0 ? 0.22 : 0.50, 0.233});
  }
  ExpectEveryStepOnItsStone(scenario, "alternating_length", kIssueSteps);
}

TEST(SteppingStones, LengthAndWidthAlternatingBetweenTheirExtremesTogether) {
  Scenario scenario = LoadScenario("flat");
  scenario.terrain.targets.clear();
  for (int i = 0; i < kIssueSteps; ++i) {
    scenario.terrain.targets.push_back(i % 2 == 0 ? std::array<double, 2>{0.22, 0.12}
                                                  : std::array<double, 2>{0.50, 0.33});
  }
  ExpectEveryStepOnItsStone(scenario, "alternating_both", kIssueSteps);
}

}  // namespace
}  // namespace stonewalk
