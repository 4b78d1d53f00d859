// The walking controller (sim/walking_controller.h) in the run loop on the built-in
// `flat` course, from the run's own files: the start sequence stands on the platform under
// the CLF-ECBF-QP, shifts the weight onto the right foot and lifts the left foot, and the
// provisional swing lands the left sole inside the window of stone 0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/csv.h"
#include "core/scenario.h"
#include "model/model.h"
#include "sim/run_loop.h"
#include "sim/walking_controller.h"

namespace stonewalk {
namespace {

std::string FreshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("stonewalk_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

TEST(WalkingController, StartsFromStandingAndLandsStepZeroInsideItsWindow) {
  Scenario scenario = LoadScenario("flat");
  scenario.walk.steps = 1;
  RunSettings settings;
  settings.robot_xml = DefaultModelPath();
  const std::string dir = FreshDir("walk_start");
  const RunOutcome outcome =
      SimulateRun(scenario, settings, WalkingControllerFactory(scenario), dir);
  const CsvTable trace = ReadCsv(dir + "/trace.csv");
  const int domain = trace.column("domain"), stance = trace.column("stance");
  const int status = trace.column("qp_status"), v = trace.column("V");
  const int delta = trace.column("delta"), pelvis_z = trace.column("qpos2");
  const double shift_time = DefaultWalkingControllerSettings().start.shift_time;

  const CsvTable steps = ReadCsv(dir + "/steps.csv");
  ASSERT_EQ(steps.rows.size(), 1u) << outcome.summary.dump();
  const double t_touchdown = steps.number(0, steps.column("t"));

  // Up to the touchdown of step 0: stance right, every QP solved, the robot up.
  size_t liftoff = trace.rows.size();
  int failures = 0;
  double min_pelvis = 1e9, v_max = 0.0;
  for (size_t i = 0; i < trace.rows.size(); ++i) {
    if (trace.number(i, trace.column("t")) >= t_touchdown) break;
    if (trace.rows[i][domain] == "ss" && liftoff == trace.rows.size()) liftoff = i;
    EXPECT_EQ(trace.rows[i][stance], "right") << "row " << i;
    failures += trace.rows[i][status] != "ok";
    EXPECT_TRUE(std::isfinite(trace.number(i, v)) && std::isfinite(trace.number(i, delta)));
    v_max = std::max(v_max, trace.number(i, v));
    min_pelvis = std::min(min_pelvis, trace.number(i, pelvis_z));
  }
  ASSERT_LT(liftoff, trace.rows.size()) << "the left foot never unloaded; run "
                                        << outcome.summary.dump();
  const double t_liftoff = trace.number(liftoff, trace.column("t"));
  const double length_error = steps.number(0, steps.column("length_error"));
  const double width_error = steps.number(0, steps.column("width_error"));
  std::printf("start sequence: lift-off of the left foot at %.3f s, touchdown at %.3f s with"
              " length error %+.1f mm, width error %+.1f mm; before it V max %.3g, QP failures"
              " %d, min pelvis height %.3f m\n",
              t_liftoff, t_touchdown, 1e3 * length_error, 1e3 * width_error, v_max, failures,
              min_pelvis);
  EXPECT_EQ(failures, 0);
  // The guard fires during the shift, not at once (the robot stood first).
  EXPECT_GT(t_liftoff, 0.3 * shift_time);
  EXPECT_LT(t_liftoff, shift_time + 0.2);
  EXPECT_GT(min_pelvis, settings.fall_height + 0.2);
  // Step 0: the left sole, on stone 0, inside its ±tolerance window (the run loop's score).
  EXPECT_EQ(steps.rows[0][steps.column("foot")], "left");
  EXPECT_EQ(steps.number(0, steps.column("on_stone")), 1.0);
  EXPECT_EQ(steps.number(0, steps.column("within_tolerance")), 1.0);
  EXPECT_LE(std::abs(length_error), scenario.terrain.tolerance);
  EXPECT_LE(std::abs(width_error), scenario.terrain.tolerance);
}

}  // namespace
}  // namespace stonewalk
