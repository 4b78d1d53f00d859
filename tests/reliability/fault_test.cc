// Controller faults are detected and reported in run.json with their time and step,
// and the controller never emits a non-finite torque. The faults
// are caused for real: a scripted push on the pelvis ([[push]] in the scenario) knocks
// the robot over under the real CLF-ECBF-QP, which drives its QP infeasible, a joint to
// its limit and the loaded foot into tipping.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "core/json_file.h"
#include "harness.h"
#include "run_files/steps_csv.h"
#include "run_files/trace_csv.h"

namespace stonewalk::reliability {
namespace {
namespace fs = std::filesystem;

constexpr double kPushStart = 0.5, kPushDuration = 0.2, kPushForce = 300.0;

class Faults : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = ScratchDir("faults");
    const fs::path scenario = fs::path(root_) / "push.toml";
    std::ofstream(scenario) << "[walk]\nsteps = 2\n\n[[push]]\nt = " << kPushStart
                            << "\nforce = [0, " << kPushForce
                            << ", 0]\nduration = " << kPushDuration << "\n";
    const Finished pushed = RunStonewalk(
        {"run", scenario.string(), "--out", root_ + "/pushed", "--no-video", "--no-report"});
    pushed_status_ = pushed.status;
    const Finished calm = RunStonewalk(
        {"run", "flat", "--steps", "2", "--out", root_ + "/calm", "--no-video", "--no-report"});
    calm_status_ = calm.status;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static std::string root_;
  static int pushed_status_, calm_status_;
};
std::string Faults::root_;
int Faults::pushed_status_ = -1, Faults::calm_status_ = -1;

// The first event of `kind` in run.json's faults, or null.
nlohmann::json FirstEvent(const nlohmann::json& run, const std::string& kind) {
  for (const auto& e : run["faults"]["events"]) {
    if (e["kind"] == kind) return e;
  }
  return nullptr;
}

TEST_F(Faults, PushIsReportedAtItsTimeAndMovesThePelvis) {
  ASSERT_EQ(pushed_status_, 1) << "a 300 N lateral push for 0.2 s should topple the robot";
  const nlohmann::json run = ReadJson(root_ + "/pushed/run.json");
  const nlohmann::json push = FirstEvent(run, "push");
  ASSERT_FALSE(push.is_null());
  EXPECT_NEAR(push["t"].get<double>(), kPushStart, 1e-3);
  EXPECT_EQ(push["step"].get<int>(), 0);
  // The impulse F·Δt over the robot's 79.5 kg gives the pelvis a lateral speed change
  // of the order of 0.75 m/s; compare with the unpushed run at the push's end.
  const run_files::TraceData pushed = run_files::ReadTraceCsv(root_ + "/pushed/trace.csv");
  const run_files::TraceData calm = run_files::ReadTraceCsv(root_ + "/calm/trace.csv");
  const size_t row = static_cast<size_t>(std::lround((kPushStart + kPushDuration) / 0.001));
  ASSERT_LT(row, pushed.rows());
  ASSERT_LT(row, calm.rows());
  const double change = pushed.qvel_row(row)[1] - calm.qvel_row(row)[1];  // pelvis y velocity
  EXPECT_GT(change, 0.2) << "the push should speed the pelvis up toward +y";
  EXPECT_LT(change, 1.5) << "more than the whole impulse over the whole mass";
  EXPECT_TRUE(FirstEvent(ReadJson(root_ + "/calm/run.json"), "push").is_null());
}

TEST_F(Faults, TheFallAfterThePushIsReportedWithStepAndTime) {
  const nlohmann::json run = ReadJson(root_ + "/pushed/run.json");
  // Pushed sideways, the robot either falls or steps off its stone; both end the run.
  EXPECT_TRUE(run["status"] == "fell" || run["status"] == "missed_stone") << run["status"];
  ASSERT_TRUE(run["failure"].is_object());
  EXPECT_GT(run["failure"]["t"].get<double>(), kPushStart);
  // The step in progress: steps.csv has a row per touchdown before it (plus, for a missed
  // stone, the failing touchdown itself, at the failure's time).
  const std::vector<run_files::StepRow> steps =
      run_files::ReadStepsCsv(root_ + "/pushed/steps.csv");
  const bool missed = run["status"] == "missed_stone";
  EXPECT_EQ(run["failure"]["step"].get<int>(), static_cast<int>(steps.size()) - (missed ? 1 : 0));
  if (!steps.empty()) {
    // steps.csv writes t to the millisecond.
    EXPECT_LE(steps.back().t, run["failure"]["t"].get<double>() + 1e-3);
  }
}

// Infeasible QPs are injected in tests/sim/closed_loop_walk_test.cc (an inadmissible
// contact region).
TEST_F(Faults, JointLimitAndTippingAreEachReportedOnce) {
  const nlohmann::json run = ReadJson(root_ + "/pushed/run.json");
  for (const char* kind : {"joint_limit", "foot_tip"}) {
    const nlohmann::json e = FirstEvent(run, kind);
    ASSERT_FALSE(e.is_null()) << kind << " was not reported";
    EXPECT_GE(e["t"].get<double>(), kPushStart) << kind << " before the push";
    EXPECT_GT(run["faults"]["ticks"][kind].get<int>(), 0);
  }
  // Reported once per step, however many ticks it lasts.
  std::set<std::string> seen;
  for (const auto& e : run["faults"]["events"]) {
    const std::string key =
        e["kind"].get<std::string>() + "@" + std::to_string(e["step"].get<int>());
    EXPECT_TRUE(seen.insert(key).second) << "duplicate event " << key;
  }
}

// trace.csv's torques are what MuJoCo got, after FaultMonitor::SendTorque replaced a
// non-finite one by 0 and the QP's clamp to the limits: the controller's own torques are
// judged by the non_finite_torque fault and the count of clamped ticks.
TEST_F(Faults, TorquesStayFiniteAndWithinTheirLimitsThroughTheFaults) {
  const nlohmann::json run = ReadJson(root_ + "/pushed/run.json");
  ASSERT_GT(run["counts"]["ticks"].get<int>(), 100);
  EXPECT_FALSE(run["faults"]["ticks"].contains("non_finite_torque")) << run["faults"].dump();
  EXPECT_TRUE(FirstEvent(run, "non_finite_torque").is_null()) << run["faults"].dump();
  EXPECT_EQ(run["qp"]["torque_clamped_ticks"], 0) << run["qp"].dump();
}

TEST_F(Faults, UnpushedStartHasNoFaultBeforeTheFirstLiftOff) {
  ASSERT_EQ(calm_status_, 0);  // two steps on flat complete (docs/status.md)
  const nlohmann::json run = ReadJson(root_ + "/calm/run.json");
  for (const auto& e : run["faults"]["events"]) {
    EXPECT_GT(e["t"].get<double>(), 1.0) << e.dump();
  }
}

}  // namespace
}  // namespace stonewalk::reliability
