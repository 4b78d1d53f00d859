// The walking controller with reference = kGait (sim/walking_controller.h) in the run loop
// on the built-in `flat` course, from the run's own files: the planned step 0 from
// standing lands on its stone, and from its touchdown on the phase in trace.csv is the
// gait's state-based τ(q) = (δp_hip(q) − δp_hip(q⁺)) / (δp_hip(q⁻) − δp_hip(q⁺)) of the
// gait file (paper §II-C), saturated to [0, 1], computed here from the traced qpos; every
// QP solves and every |u| is inside the torque limit while it does.
//
// It does not assert a walk: tracking the shipped gait does not yet land even its first
// gait step on its stone (README Status).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "core/csv.h"
#include "core/scenario.h"
#include "model/joint_map.h"
#include "model/model.h"
#include "sim/gait_file.h"
#include "sim/run_loop.h"
#include "sim/walking_controller.h"

namespace stonewalk {
namespace {

TEST(GaitWalk, HandsOverToTheGaitsStateBasedPhaseAtTheFirstTouchdown) {
  Scenario scenario = LoadScenario("flat");
  scenario.walk.steps = 3;
  RunSettings run_settings;
  run_settings.robot_xml = DefaultModelPath();
  WalkingControllerSettings settings = DefaultWalkingControllerSettings();
  settings.reference = ReferenceSource::kGait;
  const auto dir = std::filesystem::temp_directory_path() / "stonewalk_gait_walk";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const RunOutcome outcome =
      SimulateRun(scenario, run_settings, WalkingControllerFactory(scenario, settings), dir.string());

  const CsvTable steps = ReadCsv((dir / "steps.csv").string());
  ASSERT_GE(steps.rows.size(), 1u) << outcome.summary.dump();
  EXPECT_EQ(steps.number(0, steps.column("on_stone")), 1.0);
  const double handover = steps.number(0, steps.column("t"));
  const double next = steps.rows.size() > 1 ? steps.number(1, steps.column("t")) : 1e9;

  const ModelPtr model = LoadModel(DefaultModelPath());
  const JointMap map = MakeJointMap(model.get());
  const GaitFile gait = ReadGaitFile(DefaultGaitPath(), SoleSize{0.1, 0.05}, model->nq, model->nv);
  const LegLengths& legs = gait.legs;
  const CsvTable trace = ReadCsv((dir / "trace.csv").string());
  const int t_column = trace.column("t"), tau_column = trace.column("tau");
  const int domain = trace.column("domain"), stance = trace.column("stance");
  const int status = trace.column("qp_status");
  const double limit = settings.controller.qp.torque_limit;
  int checked = 0;
  for (size_t i = 0; i < trace.rows.size(); ++i) {
    const double t = trace.number(i, t_column);
    if (t <= handover || t >= next) continue;  // the first gait step
    const Side side = trace.rows[i][stance] == "left" ? Side::kLeft : Side::kRight;
    const DomainReference& ref = gait.reference.domains[trace.rows[i][domain] == "ds" ? 0 : 1];
    const auto angle = [&](LegJoint j) {
      return trace.number(i, trace.column("qpos" + std::to_string(map.qpos[LegJointOf(side, j)])));
    };
    const double hip = legs.ankle * angle(kAnklePitch) + (legs.ankle + legs.calf) * angle(kKneePitch) +
                       (legs.ankle + legs.calf + legs.thigh) * angle(kHipPitch);
    const double tau = std::clamp((hip - ref.hip_start) / (ref.hip_end - ref.hip_start), 0.0, 1.0);
    // trace.csv holds τ of the tick's state with 9 significant digits.
    ASSERT_NEAR(trace.number(i, tau_column), tau, 1e-6) << "t = " << t;
    ASSERT_EQ(trace.rows[i][status], "ok") << "t = " << t;
    for (int k = 0; k < 15; ++k) {
      ASSERT_LE(std::abs(trace.number(i, trace.column("ctrl" + std::to_string(k)))), limit);
    }
    ++checked;
  }
  EXPECT_GT(checked, 100);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace stonewalk
