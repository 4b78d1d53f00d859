// The walking controller on the paper's stepping-stone courses, from the run's
// own files: the built-in case1 (length 22–50 cm), case2 (width 12–33 cm) and case3
// (both), and explicit courses alternating the extremes of the width (12 ↔ 33 cm), the
// length (22 ↔ 50 cm) and both together every step. Each must land every touchdown on its stone and
// inside its ±2.5 cm window, with no QP failure, no QP torque past its limit and every barrier h ≥
// −1e-3 m over the run (run_checks.h). The random cases here take 12 steps on seed 1 (and 4); the
// full 30 steps on seeds 21–30 are stepping_stones_long_test.cc (ctest label `long`). The
// length alternations take all 30, since with the output convergence of earlier sessions
// (ε 0.07) the 22 ↔ 50 cm one first missed at step 15.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/csv.h"
#include "core/json_file.h"
#include "core/scenario.h"
#include "model/model.h"
#include "run_checks.h"
#include "sim/run_loop.h"
#include "sim/walking_controller.h"

namespace stonewalk {
namespace {

constexpr int kSteps = 12;
constexpr int kIssueSteps = 30;
constexpr const char* kBarrierCourse = "case2";
constexpr int kBarrierSeed = 1;

void ExpectEveryStepOnItsStone(const Scenario& scenario, const std::string& name,
                               int count = kSteps, nlohmann::json* run_json = nullptr) {
  test::ExpectEveryStepOnItsStone(scenario, name, count, run_json);
}

// run.json of `scenario` under the walking controller with `settings`.
nlohmann::json RunCourse(const Scenario& scenario, const WalkingControllerSettings& settings,
                         const std::string& name) {
  RunSettings run_settings;
  run_settings.robot_xml = DefaultModelPath();
  const std::filesystem::path dir = test::FreshScratchDir("stones-" + name);
  const RunOutcome outcome = SimulateRun(
      scenario, run_settings, WalkingControllerFactory(scenario, settings), dir.string());
  std::filesystem::remove_all(dir);
  return outcome.summary;
}

// The least of h1..h4 over a run (run.json's barrier_min), or +inf when none was recorded.
double LeastBarrier(const nlohmann::json& run) {
  double least = std::numeric_limits<double>::infinity();
  for (const char* h : {"h1", "h2", "h3", "h4"}) {
    if (run["barrier_min"][h].is_number())
      least = std::min(least, run["barrier_min"][h].get<double>());
  }
  return least;
}

// The barriers at work in closed loop on case2 (seed 1, 12 steps): with them some tick has
// an active ECBF row and every h stays ≥ −1 mm; without them, their values still recorded
// but no row in the QP (barrier_values_without_rows), the same course takes the swing sole
// past wmin (h4 −15 mm when measured).
TEST(SteppingStones, BarriersKeepTheSwingSoleInsideWhereItLeavesWithoutThem) {
  Scenario scenario = LoadScenario(kBarrierCourse);
  scenario.terrain.seed = kBarrierSeed;
  scenario.walk.steps = kSteps;
  WalkingControllerSettings settings = DefaultWalkingControllerSettings();
  const nlohmann::json on = RunCourse(scenario, settings, "barriers-on");
  EXPECT_GT(on["barrier_activity"]["active_ticks"].get<int>(), 0);
  EXPECT_GE(LeastBarrier(on), -1e-3);
  EXPECT_LT(LeastBarrier(on), 1e9) << "no barrier value recorded";

  settings.controller.step_barriers = false;
  settings.controller.barrier_values_without_rows = true;
  const nlohmann::json off = RunCourse(scenario, settings, "barriers-off");
  EXPECT_EQ(off["barrier_activity"]["active_ticks"].get<int>(), 0);
  EXPECT_LT(LeastBarrier(off), -1e-3) << off["barrier_min"].dump();
  std::printf("least h: %.1f mm with the barriers (%d active ticks), %.1f mm without\n",
              1e3 * LeastBarrier(on), on["barrier_activity"]["active_ticks"].get<int>(),
              1e3 * LeastBarrier(off));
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

// A lighter torso than the controller's model (mass_scale 0.85) on case3's seed 15: with the
// stance sole's yaw moment held to 0.02·f_z the yaw rows bound in most ticks and this walk
// missed its stone at step 10; at the default 0.04·f_z (inside the sole's friction) it
// passes.
TEST(SteppingStones, Case3WithALighterTorsoThanTheModel) {
  Scenario scenario = LoadScenario("case3");
  scenario.terrain.seed = 15;
  scenario.model.mass_scale = 0.85;
  ExpectEveryStepOnItsStone(scenario, "case3-mass085");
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
