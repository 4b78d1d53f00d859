// The walking controller with reference = kLibrary (sim/walking_controller.h) in the run
// loop on the built-in `flat` course with the step barriers off: after the planned entry
// steps every step tracks the gait interpolated from the shipped library for it, and the
// run completes with every touchdown on its stone and within ±2.5 cm of its target and
// no QP failure. The entry steps carry the pelvis at the gaits' height, the stop after the
// last stone at the planned steps' own.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/scenario.h"
#include "model/model.h"
#include "run_files/steps_csv.h"
#include "run_files/trace_csv.h"
#include "sim/run_loop.h"
#include "sim/walking_controller.h"
#include "support/scratch.h"

namespace stonewalk {
namespace {

TEST(LibraryWalk, FlatWithoutBarriersLandsEveryStepInItsWindow) {
  Scenario scenario = LoadScenario("flat");
  scenario.controller.reference = ReferenceKind::kLibrary;
  scenario.controller.barriers = false;
  scenario.terrain.seed = 7;  // a tuning seed (1-100)
  scenario.walk.steps = 12;
  WalkingControllerSettings settings = DefaultWalkingControllerSettings();
  settings.reference = ReferenceKind::kLibrary;
  settings.controller.step_barriers = false;
  RunSettings run_settings;
  run_settings.robot_xml = DefaultModelPath();
  const std::filesystem::path dir = test::FreshScratchDir("library-walk");
  const RunOutcome outcome = SimulateRun(
      scenario, run_settings, WalkingControllerFactory(scenario, settings), dir.string());
  const nlohmann::json& run = outcome.summary;

  EXPECT_EQ(run["status"], "completed") << run.dump();
  EXPECT_EQ(run["reference"], "library");
  EXPECT_EQ(run["barriers"], false);
  EXPECT_EQ(run["counts"]["touchdowns"].get<int>(), scenario.walk.steps);
  EXPECT_EQ(run["qp"]["failures"].get<int>(), 0);
  // No barrier row was in the QP, so none can have been active.
  EXPECT_EQ(run["barrier_activity"]["active_ticks"].get<int>(), 0);

  const std::vector<run_files::StepRow> steps =
      run_files::ReadStepsCsv((dir / "steps.csv").string());
  ASSERT_EQ(steps.size(), static_cast<size_t>(scenario.walk.steps));
  const double tolerance = scenario.terrain.tolerance + 1e-9;
  for (size_t i = 0; i < steps.size(); ++i) {
    EXPECT_TRUE(steps[i].on_stone) << "step " << i;
    EXPECT_LE(std::abs(steps[i].length_error), tolerance) << "step " << i;
    EXPECT_LE(std::abs(steps[i].width_error), tolerance) << "step " << i;
  }
  // The gait steps walk near the library's speed: from the entry's last touchdown to the
  // last one, the stance soles advance at 0.6 m/s within 0.1 m/s.
  const size_t entry = static_cast<size_t>(settings.gait_entry_steps);
  const size_t last = steps.size() - 1;
  double distance = 0.0;
  for (size_t i = entry; i <= last; ++i) distance += steps[i].length;
  const double time = steps[last].t - steps[entry - 1].t;
  EXPECT_NEAR(distance / time, 0.6, 0.1);

  // The entry steps' single supports carry the pelvis at gait_entry_pelvis_height above the
  // stance sole (the stones' tops are at z = 0 on flat), and the stop after the last stone
  // ends in the planned steps' own posture.
  const run_files::TraceData trace = run_files::ReadTraceCsv((dir / "trace.csv").string());
  ASSERT_GT(trace.rows(), 100u);
  int entry_ticks = 0;
  for (size_t i = 0; i < trace.rows(); ++i) {
    if (trace.t[i] > steps[entry - 1].t || trace.t[i] < 0.5 || trace.domain[i] != "ss") continue;
    EXPECT_NEAR(trace.qpos_row(i)[2], settings.gait_entry_pelvis_height, 0.01) << trace.t[i];
    ++entry_ticks;
  }
  EXPECT_GT(entry_ticks, 200);
  EXPECT_NEAR(trace.qpos_row(trace.rows() - 1)[2], settings.pelvis_height, 0.01);
}

// On case-1 steps (22-50 cm, barriers off, a tuning seed) with gait_phase_from_entry every
// gait swing starts at its own τ = 0 (the hip where it is when the swing begins), whether it
// begins at the lift-off or earlier, once the hip has passed double support's end
// (gait_early_unload), when the lift-off then continues it. Before both, a short step
// followed by a long one began its swing at τ = 0.56 and the robot missed the next stone.
TEST(LibraryWalk, EverySwingStartsAtItsOwnPhaseZeroOnVaryingSteps) {
  Scenario scenario = LoadScenario("flat");
  scenario.controller.reference = ReferenceKind::kLibrary;
  scenario.controller.barriers = false;
  scenario.terrain.seed = 1;  // a tuning seed (1-100)
  scenario.terrain.length = {0.22, 0.50};
  scenario.walk.steps = 12;
  WalkingControllerSettings settings = DefaultWalkingControllerSettings();
  settings.reference = ReferenceKind::kLibrary;
  settings.controller.step_barriers = false;
  settings.gait_phase_from_entry = true;
  RunSettings run_settings;
  run_settings.robot_xml = DefaultModelPath();
  const std::filesystem::path dir = test::FreshScratchDir("library-phase");
  const RunOutcome outcome = SimulateRun(
      scenario, run_settings, WalkingControllerFactory(scenario, settings), dir.string());
  EXPECT_EQ(outcome.summary["status"], "completed") << outcome.summary.dump();

  const std::vector<run_files::StepRow> steps =
      run_files::ReadStepsCsv((dir / "steps.csv").string());
  const double handover = steps[static_cast<size_t>(settings.gait_entry_steps) - 1].t;
  const run_files::TraceData trace = run_files::ReadTraceCsv((dir / "trace.csv").string());
  int fresh = 0, continued = 0;
  for (size_t i = 1; i < trace.rows(); ++i) {
    const double t = trace.t[i];
    if (t <= handover + 1e-9) continue;
    const double before = trace.tau[i - 1], now = trace.tau[i];
    const bool lift_off = trace.domain[i - 1] == "ds" && trace.domain[i] == "ss";
    if (now < before - 0.2) {  // a domain began on a new curve
      EXPECT_LE(now, 0.05) << "t = " << t;
      ++fresh;
    } else if (lift_off) {
      // A swing the early unload began goes on; otherwise the swing begins at the lift-off.
      if (std::abs(now - before) <= 0.02) {
        ++continued;
      } else {
        EXPECT_LE(now, 0.05) << "t = " << t << ", τ before " << before;
        ++fresh;
      }
    }
  }
  EXPECT_GT(fresh, 10);
  EXPECT_GT(continued, 0);  // the early unload happened
}

}  // namespace
}  // namespace stonewalk
