// The pass verdict: the README's four conditions, each on its own, with the step and
// time a failing run broke it at.
#include "suite/run_verdict.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>

#include "core/json_file.h"
#include "run_files/run_paths.h"
#include "run_files/trace_csv.h"
#include "support/scratch.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;
using run_files::RunFilePath;
using run_files::RunJson;
using run_files::StepRow;

run_files::RunJsonFields PassingFields() {
  run_files::RunJsonFields fields;
  fields.status = "completed";
  fields.counts = {2, 2, 2, 2, 1500};
  fields.barrier_min = {0.01, -0.0009, NAN, 0.0};
  fields.simulated_time_s = 2.0;
  return fields;
}

nlohmann::json PassingRun() {
  nlohmann::json run = {{"faults", {{"events", nlohmann::json::array()}}}};
  run_files::SetRunJsonFields(PassingFields(), run);
  return run;
}

RunVerdict Judge(const nlohmann::json& run, const std::vector<StepRow>& touchdowns,
                 const std::function<double()>& first_barrier_breach = {}) {
  return JudgeRun(RunJson(run, "run.json"), touchdowns, first_barrier_breach);
}

StepRow Touchdown(int step, double t) {
  StepRow row;
  row.step = step;
  row.foot = step % 2 == 0 ? Foot::kLeft : Foot::kRight;
  row.t = t;
  row.on_stone = true;
  row.within_tolerance = true;
  return row;
}

std::vector<StepRow> TwoGoodTouchdowns() { return {Touchdown(0, 0.9), Touchdown(1, 1.5)}; }

TEST(RunVerdict, PassesACompleteRunWithinEveryLimit) {
  const RunVerdict v = Judge(PassingRun(), TwoGoodTouchdowns());
  EXPECT_TRUE(v.passed);
  EXPECT_TRUE(v.reason.empty());
}

TEST(RunVerdict, AFallGivesItsReasonStepAndTime) {
  nlohmann::json run = PassingRun();
  run["status"] = "fell";
  run["failure"] = {{"reason", "pelvis below fall height"}, {"step", 1}, {"t", 1.234}};
  const RunVerdict v = Judge(run, {Touchdown(0, 0.9)});
  EXPECT_FALSE(v.passed);
  EXPECT_EQ(v.reason, "fell: pelvis below fall height");
  EXPECT_EQ(v.step, 1);
  EXPECT_DOUBLE_EQ(*v.t, 1.234);
}

TEST(RunVerdict, ATouchdownOutsideTheToleranceFails) {
  std::vector<StepRow> touchdowns = TwoGoodTouchdowns();
  touchdowns[1].within_tolerance = false;
  const RunVerdict v = Judge(PassingRun(), touchdowns);
  EXPECT_FALSE(v.passed);
  EXPECT_EQ(v.step, 1);
  EXPECT_DOUBLE_EQ(*v.t, 1.5);
}

TEST(RunVerdict, AQpFailureFailsAtItsFault) {
  nlohmann::json run = PassingRun();
  run["qp"]["failures"] = 3;
  run["faults"]["events"] = {{{"kind", "qp_failure"}, {"t", 0.7}, {"step", 0}, {"detail", "x"}}};
  const RunVerdict v = Judge(run, TwoGoodTouchdowns());
  EXPECT_FALSE(v.passed);
  EXPECT_EQ(v.step, 0);
  EXPECT_DOUBLE_EQ(*v.t, 0.7);
}

TEST(RunVerdict, ABarrierBelowMinusOneMillimetreFailsAtItsFirstBreach) {
  nlohmann::json run = PassingRun();
  run["barrier_min"]["h3"] = -0.0011;
  // The breach at 1.2 s comes after the first touchdown (0.9 s): step 1.
  const RunVerdict v = Judge(run, TwoGoodTouchdowns(), [] { return 1.2; });
  EXPECT_FALSE(v.passed);
  EXPECT_NE(v.reason.find("h3"), std::string::npos) << v.reason;
  EXPECT_EQ(v.step, 1);
  EXPECT_DOUBLE_EQ(*v.t, 1.2);
}

TEST(RunVerdict, ATimeoutFails) {
  nlohmann::json run = PassingRun();
  run["status"] = "timeout";
  run["simulated_time_s"] = 4.0;
  const RunVerdict v = Judge(run, {Touchdown(0, 0.9)});
  EXPECT_FALSE(v.passed);
  EXPECT_EQ(v.step, 1);
}

TEST(RunVerdict, ARunDirectorysBarrierBreachIsFoundInItsTrace) {
  const fs::path dir = test::FreshScratchDir("verdict");
  nlohmann::json run = PassingRun();
  run["barrier_min"]["h2"] = -0.0015;
  WriteJson(RunFilePath(dir.string(), run_files::kRunJson), run);
  run_files::WriteStepsCsv(RunFilePath(dir.string(), run_files::kStepsCsv), TwoGoodTouchdowns());
  // h2 goes below -1 mm first at t = 1.2 s, in step 1.
  run_files::TraceCsvWriter trace(RunFilePath(dir.string(), run_files::kTraceCsv), {1, 1, 1});
  const double zero = 0.0;
  const double h2[] = {0.0, -0.0009, -0.0015, -0.0012};
  for (int r = 0; r < 4; ++r) {
    run_files::TraceRow row;
    row.t = 1.0 + 0.1 * r;
    row.qpos = row.qvel = row.ctrl = &zero;
    row.h = {0.01, h2[r], NAN, 0.0};
    trace.Write(row);
  }
  trace.Close();
  const RunVerdict v = JudgeRunDirectory(dir.string());
  EXPECT_FALSE(v.passed);
  EXPECT_NE(v.reason.find("h2 minimum -1.50 mm"), std::string::npos) << v.reason;
  EXPECT_EQ(v.step, 1);
  EXPECT_DOUBLE_EQ(*v.t, 1.2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stonewalk
