// The pass verdict: the README's four conditions, each on its own, with the step and
// time a failing run broke it at.
#include "suite/run_verdict.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "support/scratch.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

nlohmann::json PassingRun() {
  return {{"status", "completed"},
          {"counts", {{"steps_planned", 2}, {"touchdowns", 2}}},
          {"qp", {{"failures", 0}}},
          {"barrier_min", {{"h1", 0.01}, {"h2", -0.0009}, {"h3", nullptr}, {"h4", 0.0}}},
          {"failure", nullptr},
          {"faults", {{"events", nlohmann::json::array()}}}};
}

std::vector<TouchdownCheck> TwoGoodTouchdowns() {
  return {{0, 0.9, true, true}, {1, 1.5, true, true}};
}

TEST(RunVerdict, PassesACompleteRunWithinEveryLimit) {
  const RunVerdict v = JudgeRun(PassingRun(), TwoGoodTouchdowns());
  EXPECT_TRUE(v.passed);
  EXPECT_TRUE(v.reason.empty());
}

TEST(RunVerdict, AFallGivesItsReasonStepAndTime) {
  nlohmann::json run = PassingRun();
  run["status"] = "fell";
  run["failure"] = {{"reason", "pelvis below fall height"}, {"step", 1}, {"t", 1.234}};
  const RunVerdict v = JudgeRun(run, {{0, 0.9, true, true}});
  EXPECT_FALSE(v.passed);
  EXPECT_EQ(v.reason, "fell: pelvis below fall height");
  EXPECT_EQ(v.step, 1);
  EXPECT_DOUBLE_EQ(*v.t, 1.234);
}

TEST(RunVerdict, ATouchdownOutsideTheToleranceFails) {
  std::vector<TouchdownCheck> touchdowns = TwoGoodTouchdowns();
  touchdowns[1].within_tolerance = false;
  const RunVerdict v = JudgeRun(PassingRun(), touchdowns);
  EXPECT_FALSE(v.passed);
  EXPECT_EQ(v.step, 1);
  EXPECT_DOUBLE_EQ(*v.t, 1.5);
}

TEST(RunVerdict, AQpFailureFailsAtItsFault) {
  nlohmann::json run = PassingRun();
  run["qp"]["failures"] = 3;
  run["faults"]["events"] = {{{"kind", "qp_failure"}, {"t", 0.7}, {"step", 0}, {"detail", "x"}}};
  const RunVerdict v = JudgeRun(run, TwoGoodTouchdowns());
  EXPECT_FALSE(v.passed);
  EXPECT_EQ(v.step, 0);
  EXPECT_DOUBLE_EQ(*v.t, 0.7);
}

TEST(RunVerdict, ABarrierBelowMinusOneMillimetreFailsAtItsFirstBreach) {
  nlohmann::json run = PassingRun();
  run["barrier_min"]["h3"] = -0.0011;
  // The breach at 1.2 s comes after the first touchdown (0.9 s): step 1.
  const RunVerdict v = JudgeRun(run, TwoGoodTouchdowns(), [] { return 1.2; });
  EXPECT_FALSE(v.passed);
  EXPECT_NE(v.reason.find("h3"), std::string::npos) << v.reason;
  EXPECT_EQ(v.step, 1);
  EXPECT_DOUBLE_EQ(*v.t, 1.2);
}

TEST(RunVerdict, ATimeoutFails) {
  nlohmann::json run = PassingRun();
  run["status"] = "timeout";
  run["simulated_time_s"] = 4.0;
  const RunVerdict v = JudgeRun(run, {{0, 0.9, true, true}});
  EXPECT_FALSE(v.passed);
  EXPECT_EQ(v.step, 1);
}

TEST(RunVerdict, ARunDirectorysBarrierBreachIsFoundInItsTrace) {
  const fs::path dir = test::FreshScratchDir("verdict");
  nlohmann::json run = PassingRun();
  run["barrier_min"]["h2"] = -0.0015;
  std::ofstream(dir / "run.json") << run.dump();
  std::ofstream(dir / "steps.csv")
      << "step,foot,t,target_length,target_width,length,width,length_error,width_error,"
         "within_tolerance,on_stone\n0,left,0.9,0.3,0.2,0.3,0.2,0,0,1,1\n"
         "1,right,1.5,0.3,0.2,0.3,0.2,0,0,1,1\n";
  // h2 goes below -1 mm first at t = 1.2 s, in step 1.
  std::ofstream(dir / "trace.csv") << "t,h1,h2,h3,h4\n1.0,0.01,0,nan,0.01\n1.1,0.01,-0.0009,nan,0\n"
                                      "1.2,0.01,-0.0015,nan,0\n1.3,0.01,-0.0012,nan,0\n";
  const RunVerdict v = JudgeRunDirectory(dir.string());
  EXPECT_FALSE(v.passed);
  EXPECT_NE(v.reason.find("h2 minimum -1.50 mm"), std::string::npos) << v.reason;
  EXPECT_EQ(v.step, 1);
  EXPECT_DOUBLE_EQ(*v.t, 1.2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stonewalk
