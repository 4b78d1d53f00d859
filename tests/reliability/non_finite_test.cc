// A non-finite state is a controller fault (non_finite_state) reported in run.json
// with its time and step, and the run then ends cleanly: status fell, exit 1, every
// output written, and no non-finite torque from the controller. The state is corrupted
// through the scenario's documented fault injection ([[inject]]) in the real binary:
// a NaN velocity, found before the controller reads it, and a huge one (1e12), which
// the controller does read and on which MuJoCo's mj_step gives up and resets the data
// (a reset that must not pass for a fresh start).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/json_file.h"
#include "harness.h"
#include "run_files/trace_csv.h"

namespace stonewalk::reliability {
namespace {
namespace fs = std::filesystem;

constexpr double kInjectAt = 0.3;         // [s]
constexpr double kControlPeriod = 0.001;  // [s]

std::string InjectionScenario(const std::string& dir, const std::string& name,
                              const std::string& value, int index = 6) {
  const std::string path = (fs::path(dir) / (name + ".toml")).string();
  std::ofstream(path) << "[walk]\nsteps = 2\n\n[[inject]]\nt = " << kInjectAt
                      << "\nstate = \"qvel\"\nindex = " << index << "\nvalue = " << value << "\n";
  return path;
}

class NonFiniteState : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = ScratchDir("non_finite");
    nan_ = RunStonewalk({"run", InjectionScenario(root_, "nan", "nan"), "--out", root_ + "/nan"});
    fs::create_directory(root_ + "/cwd");
    huge_ = RunStonewalk({"run", InjectionScenario(root_, "huge", "1e12"), "--out", root_ + "/huge",
                          "--no-video", "--no-report"},
                         120, root_ + "/cwd");
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static std::string root_;
  static Finished nan_, huge_;
};
std::string NonFiniteState::root_;
Finished NonFiniteState::nan_, NonFiniteState::huge_;

nlohmann::json FirstEvent(const nlohmann::json& run, const std::string& kind) {
  for (const auto& e : run["faults"]["events"]) {
    if (e["kind"] == kind) return e;
  }
  return nullptr;
}

// The controller gave no non-finite torque: FaultMonitor::SendTorque would have sent 0
// instead (so trace.csv's ctrl, MuJoCo's d->ctrl, is finite anyway) and recorded the fault.
void ExpectFiniteTorques(const nlohmann::json& run) {
  EXPECT_FALSE(run["faults"]["ticks"].contains("non_finite_torque")) << run["faults"].dump();
  EXPECT_TRUE(FirstEvent(run, "non_finite_torque").is_null()) << run["faults"].dump();
}

// The run's non_finite_state fault: its detail, at step 0, within a tick and a half of
// the injection.
nlohmann::json ExpectInjectedFault(const nlohmann::json& run, const std::string& detail) {
  EXPECT_EQ(run["status"], "fell");
  const nlohmann::json fault = FirstEvent(run, "non_finite_state");
  EXPECT_FALSE(fault.is_null()) << run["faults"].dump();
  if (fault.is_null()) return fault;
  EXPECT_EQ(fault["detail"], detail);
  EXPECT_EQ(fault["step"], 0);
  EXPECT_GE(fault["t"].get<double>(), kInjectAt - 1e-9);
  EXPECT_LT(fault["t"].get<double>(), kInjectAt + 1.5 * kControlPeriod);
  return fault;
}

TEST_F(NonFiniteState, NanVelocityEndsTheRunWithItsTimeAndStep) {
  EXPECT_EQ(nan_.status, 1) << nan_.err;
  const std::string dir = root_ + "/nan";
  const nlohmann::json run = ReadJson(dir + "/run.json");
  const nlohmann::json fault = ExpectInjectedFault(run, "qvel[6] = nan");
  ASSERT_FALSE(fault.is_null());
  const nlohmann::json injection = FirstEvent(run, "injection");
  ASSERT_FALSE(injection.is_null());
  EXPECT_EQ(injection["t"], fault["t"]);
  EXPECT_EQ(run["failure"]["reason"], "non_finite_state: qvel[6] = nan");
  EXPECT_EQ(run["failure"]["t"], fault["t"]);
  EXPECT_EQ(run["failure"]["step"], 0);
  EXPECT_NEAR(run["simulated_time_s"].get<double>(), fault["t"].get<double>(), 1e-12);
  // Found before the controller or the trace saw it: every traced state and torque is
  // finite and the trace stops at the tick before.
  const run_files::TraceData trace = run_files::ReadTraceCsv(dir + "/trace.csv");
  ASSERT_GT(trace.rows(), 250u);
  for (const std::vector<double>* column : {&trace.t, &trace.qpos, &trace.qvel}) {
    for (size_t i = 0; i < column->size(); ++i) {
      ASSERT_TRUE(std::isfinite((*column)[i])) << "t, qpos or qvel value " << i;
    }
  }
  EXPECT_LT(trace.t.back(), fault["t"].get<double>());
  ExpectFiniteTorques(run);
  // The run ended cleanly: all its outputs are there.
  for (const char* file : {"scene.xml", "stones.json", "steps.csv", "video.mp4", "strip.png",
                           "report.html", "figures"}) {
    EXPECT_TRUE(fs::exists(fs::path(dir) / file)) << file;
  }
}

TEST_F(NonFiniteState, MujocoResetOfAHugeVelocityIsCaughtNotContinued) {
  EXPECT_EQ(huge_.status, 1) << huge_.err;
  const nlohmann::json run = ReadJson(root_ + "/huge/run.json");
  const nlohmann::json fault =
      ExpectInjectedFault(run, "MuJoCo reset the simulation: bad qvel at 6");
  ASSERT_FALSE(fault.is_null());
  // Not restarted from MuJoCo's reset state at time 0: the run's time is the fault's
  // and the trace's time only grows.
  EXPECT_NEAR(run["simulated_time_s"].get<double>(), fault["t"].get<double>(), 1e-12);
  const run_files::TraceData trace = run_files::ReadTraceCsv(root_ + "/huge/trace.csv");
  const std::vector<double>& t = trace.t;
  for (size_t r = 1; r < t.size(); ++r) ASSERT_GT(t[r], t[r - 1]) << "row " << r;
  // The state checks at the start of the injected tick reset the 1e12 velocity before
  // the controller could read it: the last row is the tick before.
  EXPECT_NEAR(t.back(), fault["t"].get<double>() - kControlPeriod, 1e-9);
  EXPECT_LT(std::abs(trace.qvel_row(trace.rows() - 1)[6]), 100.0);
  ExpectFiniteTorques(run);
  // MuJoCo's warning went to stderr, not to a MUJOCO_LOG.TXT in the working directory.
  EXPECT_NE(huge_.err.find("stonewalk: MuJoCo warning: Nan, Inf or huge value in QVEL"),
            std::string::npos)
      << huge_.err;
  EXPECT_TRUE(fs::is_empty(root_ + "/cwd"));
}

TEST_F(NonFiniteState, InjectionOutsideTheModelIsBadInput) {
  const std::string out = root_ + "/outside";
  const Finished r = RunStonewalk({"run", InjectionScenario(root_, "outside", "nan", 23), "--out",
                                   out, "--no-video", "--no-report"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("outside.toml: inject: qvel index 23 is outside 0..22"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
}

}  // namespace
}  // namespace stonewalk::reliability
