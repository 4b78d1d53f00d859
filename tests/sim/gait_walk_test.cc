// The walking controller with reference = kGait (sim/walking_controller.h) in the run loop
// on the built-in `flat` course, from the run's own files: the planned entry steps from
// standing land on their stones, and from the last one's touchdown on the phase in
// trace.csv is the gait's state-based τ(q) = (δp_hip(q) − δp_hip(q⁺)) / (δp_hip(q⁻) −
// δp_hip(q⁺)) of the gait file (paper §II-C), saturated to [0, 1], computed here from the
// traced qpos; every QP solves while it does, and no QP's torques lie outside their
// limits before the clamp over the whole run (run.json).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "core/json_file.h"
#include "core/scenario.h"
#include "gait_files/gait_file.h"
#include "model/joint_map.h"
#include "model/model.h"
#include "run_checks.h"
#include "run_files/steps_csv.h"
#include "run_files/trace_csv.h"
#include "sim/run_loop.h"
#include "sim/walking_controller.h"
#include "support/scratch.h"

namespace stonewalk {
namespace {

// The walking controller's defaults with the gait mode chosen.
// The gait after planned entry steps made at once, in the tick of each domain switch: the
// handover to the gait is sensitive to where the entry plans' slices fall (with the
// default 80 iterations per tick the first gait step lands 23 mm off and the walk misses
// its next stone; at 90-110 it passes; docs/controller_settings.md). These tests are of
// the gait's walk, not of the slicing (tests/sim/planned_steps_test.cc).
WalkingControllerSettings GaitModeSettings() {
  WalkingControllerSettings settings = DefaultWalkingControllerSettings();
  settings.reference = ReferenceKind::kGait;
  settings.planning_iterations_per_tick = 0;
  return settings;
}

// `steps` steps of the built-in `flat` course with `settings`, into a fresh directory
// `name` under the temporary directory.
RunOutcome RunFlat(int steps, const char* name, const WalkingControllerSettings& settings,
                   std::filesystem::path* dir) {
  Scenario scenario = LoadScenario("flat");
  scenario.walk.steps = steps;
  RunSettings run_settings;
  run_settings.robot_xml = DefaultModelPath();
  *dir = test::FreshScratchDir(name);
  return SimulateRun(scenario, run_settings, WalkingControllerFactory(scenario, settings),
                     dir->string());
}

TEST(GaitWalk, HandsOverToTheGaitsStateBasedPhaseAfterTheEntrySteps) {
  const WalkingControllerSettings settings = GaitModeSettings();
  std::filesystem::path dir;
  const RunOutcome outcome = RunFlat(4, "stonewalk_gait_walk", settings, &dir);

  const std::vector<run_files::StepRow> steps =
      run_files::ReadStepsCsv((dir / "steps.csv").string());
  const size_t entry = static_cast<size_t>(settings.gait_entry_steps);
  ASSERT_GE(steps.size(), entry + 1) << outcome.summary.dump();
  EXPECT_TRUE(steps[entry - 1].on_stone);
  const double handover = steps[entry - 1].t;
  const double next = steps[entry].t;

  const ModelPtr model = LoadModel(DefaultModelPath());
  const JointMap map = MakeJointMap(model.get());
  const GaitFile gait = ReadGaitFile(DefaultGaitPath(), SoleSize{0.1, 0.05}, model->nq, model->nv);
  const LegLengths& legs = gait.legs;
  const run_files::TraceData trace = run_files::ReadTraceCsv((dir / "trace.csv").string());
  int checked = 0;
  for (size_t i = 0; i < trace.rows(); ++i) {
    const double t = trace.t[i];
    if (t <= handover || t >= next) continue;  // the first gait step
    const Foot side = trace.stance[i] == "left" ? Foot::kLeft : Foot::kRight;
    const DomainReference& ref = gait.reference.domains[trace.domain[i] == "ds" ? 0 : 1];
    const auto angle = [&](LegJoint j) { return trace.qpos_row(i)[map.qpos[LegJointOf(side, j)]]; };
    const double hip = legs.ankle * angle(kAnklePitch) +
                       (legs.ankle + legs.calf) * angle(kKneePitch) +
                       (legs.ankle + legs.calf + legs.thigh) * angle(kHipPitch);
    const double tau = std::clamp((hip - ref.hip_start) / (ref.hip_end - ref.hip_start), 0.0, 1.0);
    // trace.csv holds τ of the tick's state with 9 significant digits.
    ASSERT_NEAR(trace.tau[i], tau, 1e-6) << "t = " << t;
    ASSERT_EQ(trace.qp_status[i], "ok") << "t = " << t;
    ++checked;
  }
  EXPECT_GT(checked, 100);
  const nlohmann::json run = ReadJson((dir / "run.json").string());
  test::ExpectNoClampedTorque(run);
  test::ExpectNoNonFiniteTorque(run);
  std::filesystem::remove_all(dir);
}

// Issue 4's walk, short: 20 steps of `flat` on the gait (after the planned entry steps)
// complete with every touchdown inside its ±2.5 cm window and no QP failure, at the gait's
// own step (36.6 × 23.3 cm ± 1.5 cm, means over the gait's steps; measured 36.58 × 22.5)
// and speed (0.6 ± 0.03 m/s, from the touchdowns; measured 0.60), and the touchdown pose
// repeats from step to step (run.json limit_cycle; measured 0.004 m/rad over the last 10).
// The same settings complete 50 steps on seeds 1–50 (docs/status.md).
TEST(GaitWalk, WalksFlatStepsAtTheGaitsLengthWidthAndSpeed) {
  const WalkingControllerSettings settings = GaitModeSettings();
  std::filesystem::path dir;
  const RunOutcome outcome = RunFlat(20, "stonewalk_gait_walk_twenty", settings, &dir);
  ASSERT_EQ(outcome.status, RunStatus::kCompleted) << outcome.summary.dump();

  const nlohmann::json run = ReadJson((dir / "run.json").string());
  EXPECT_EQ(run["qp"]["failures"], 0);
  EXPECT_LT(run["limit_cycle"]["max_pose_change_last_10"].get<double>(), 0.02);
  const std::vector<run_files::StepRow> steps =
      run_files::ReadStepsCsv((dir / "steps.csv").string());
  ASSERT_EQ(steps.size(), 20u);
  const size_t entry = static_cast<size_t>(settings.gait_entry_steps);
  double length = 0.0, width = 0.0;
  for (size_t i = 0; i < steps.size(); ++i) {
    EXPECT_TRUE(steps[i].on_stone) << "step " << i;
    EXPECT_TRUE(steps[i].within_tolerance) << "step " << i;
    if (i < entry) continue;
    length += steps[i].length;
    width += steps[i].width;
  }
  const double gait_steps = static_cast<double>(steps.size() - entry);
  EXPECT_NEAR(length / gait_steps, 0.366, 0.015);
  EXPECT_NEAR(width / gait_steps, 0.233, 0.015);
  // Speed: forward travel of the touchdowns over their time, from the handover on.
  const size_t last = steps.size() - 1;
  double travel = 0.0;
  for (size_t i = entry; i <= last; ++i) travel += steps[i].length;
  const double time = steps[last].t - steps[entry - 1].t;
  EXPECT_NEAR(travel / time, 0.6, 0.03);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace stonewalk
