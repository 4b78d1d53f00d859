// The walking controller with reference = kLibrary (sim/walking_controller.h) in the run
// loop on paper case 3 (step length and width both random), barriers on: every step after
// the planned entry tracks the gait interpolated for it, and the run meets the pass
// criteria of the README: completed, every touchdown on its stone and within ±2.5 cm of
// its target, no QP failure, every barrier minimum ≥ −1 mm; the ECBF rows were active in
// some single-support ticks (they act, not only watch).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/csv.h"
#include "core/scenario.h"
#include "model/model.h"
#include "sim/run_loop.h"
#include "sim/walking_controller.h"

namespace stonewalk {
namespace {

TEST(LibraryWalk, CaseThreeMeetsThePassCriteriaOnOneSeed) {
  Scenario scenario = LoadScenario("case3");
  scenario.controller.reference = ReferenceKind::kLibrary;
  scenario.controller.barriers = true;
  scenario.terrain.seed = 7;  // a tuning seed (1-100)
  scenario.walk.steps = 20;
  WalkingControllerSettings settings = DefaultWalkingControllerSettings();
  settings.reference = ReferenceSource::kLibrary;
  settings.gait_step_barriers = true;
  RunSettings run_settings;
  run_settings.robot_xml = DefaultModelPath();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "stonewalk_library_walk";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const RunOutcome outcome =
      SimulateRun(scenario, run_settings, WalkingControllerFactory(scenario, settings), dir.string());
  const nlohmann::json& run = outcome.summary;

  EXPECT_EQ(run["status"], "completed") << run.dump();
  EXPECT_EQ(run["reference"], "library");
  EXPECT_EQ(run["barriers"], true);
  EXPECT_EQ(run["counts"]["touchdowns"].get<int>(), scenario.walk.steps);
  EXPECT_EQ(run["qp"]["failures"].get<int>(), 0);
  for (const char* h : {"h1", "h2", "h3", "h4"}) {
    ASSERT_TRUE(run["barrier_min"][h].is_number()) << h;
    EXPECT_GE(run["barrier_min"][h].get<double>(), -1e-3) << h;
  }
  EXPECT_GT(run["barrier_activity"]["active_ticks"].get<int>(), 0);

  // Every touchdown on its stone, its sole centre within the tolerance of the target.
  const CsvTable steps = ReadCsv((dir / "steps.csv").string());
  ASSERT_EQ(steps.rows.size(), static_cast<size_t>(scenario.walk.steps));
  for (size_t i = 0; i < steps.rows.size(); ++i) {
    EXPECT_EQ(steps.number(i, steps.column("on_stone")), 1.0) << "step " << i;
    EXPECT_LE(std::abs(steps.number(i, steps.column("length_error"))), scenario.terrain.tolerance + 1e-9) << "step " << i;
    EXPECT_LE(std::abs(steps.number(i, steps.column("width_error"))), scenario.terrain.tolerance + 1e-9) << "step " << i;
  }
}

}  // namespace
}  // namespace stonewalk
