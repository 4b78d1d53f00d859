// `render`, `report`, `snapshot`, `bench` and `suite` stop within a second of SIGINT/SIGTERM
// with a message and status 130, leave their earlier outputs byte-identical and leave
// nothing half-written (no staging directory or file) behind, like an interrupted
// `run` (interrupt_test.cc). Each command is signalled once it is visibly working
// (frames or figures coming out, the simulation running), past its start-up, whose
// first OpenGL frame compiles shaders for a while that cannot be cut short.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "harness.h"

namespace stonewalk::reliability {
namespace {
namespace fs = std::filesystem;

class InterruptCommands : public ::testing::Test {
 protected:
  // One short run with video and report: the earlier outputs of render and report.
  static void SetUpTestSuite() {
    root_ = ScratchDir("interrupt_commands");
    run_ = root_ + "/run";
    const Finished r = RunStonewalk({"run", "flat", "--steps", "1", "--out", run_}, 600);
    run_status_ = r.status;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  void SetUp() override { ASSERT_TRUE(run_status_ == 0 || run_status_ == 1); }

  static std::string root_, run_;
  static int run_status_;
};
std::string InterruptCommands::root_, InterruptCommands::run_;
int InterruptCommands::run_status_ = -1;

// Starts `args`, waits until `working(child)` holds and `delay_s` more, sends `signal`
// and checks the stop: status 130 within a second (times TimeScale()), the message, and
// `keep` unchanged.
void InterruptWhenWorking(const std::vector<std::string>& args,
                          const std::function<bool(const Child&)>& working, double delay_s,
                          int signal, const std::string& keep) {
  const std::vector<std::string> before = Fingerprint(keep);
  const Child child = Spawn(args);
  const bool started = WaitUntil([&] { return working(child); }, 60.0);
  EXPECT_TRUE(started) << "the command never got to work";
  std::this_thread::sleep_for(std::chrono::duration<double>(delay_s * TimeScale()));
  ASSERT_EQ(kill(child.pid, signal), 0);
  const Finished r = Wait(child, 30.0);
  std::printf("%s, signal %d: exit %d after %.3f s (bound %.2f s): %s", args[0].c_str(), signal,
              r.status, r.seconds, 1.0 * TimeScale(), r.err.c_str());
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.status, 130) << r.err;
  EXPECT_LT(r.seconds, 1.0 * TimeScale()) << "took " << r.seconds << " s to stop";
  EXPECT_NE(r.err.find("stonewalk: interrupted"), std::string::npos) << r.err;
  EXPECT_EQ(Fingerprint(keep), before) << keep << " changed";
}

// The child reported progress ("<label>: i/n frames") on stderr.
bool ReportedFrames(const Child& child) {
  std::ifstream in(child.err_path);
  const std::string err(std::istreambuf_iterator<char>(in), {});
  return err.find(" frames") != std::string::npos;
}

// A PNG figure is in the staging directory of `figures` of process `pid`.
bool FigureWritten(const std::string& figures, int pid) {
  std::error_code ec;
  const fs::path staging = figures + ".partial-" + std::to_string(pid);
  for (fs::directory_iterator it(staging, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() == ".png") return true;
  }
  return false;
}

TEST_F(InterruptCommands, RenderKeepsTheRunsVideoAndStrip) {
  for (const int signal : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(signal);
    InterruptWhenWorking({"render", run_}, ReportedFrames, 0.1, signal, run_);
  }
}

TEST_F(InterruptCommands, ReportKeepsTheRunsFiguresAndReport) {
  for (const int signal : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(signal);
    InterruptWhenWorking(
        {"report", run_},
        [&](const Child& child) { return FigureWritten(run_ + "/figures", child.pid); }, 0.0,
        signal, run_);
  }
}

TEST_F(InterruptCommands, SnapshotKeepsTheEarlierSnapshots) {
  const std::string out = root_ + "/snapshots/set";
  fs::create_directories(root_ + "/snapshots");
  ASSERT_EQ(RunStonewalk({"snapshot", run_, "--out", out, "--times", "0,0.5"}).status, 0);
  // Enough frames to take seconds.
  std::string times = "0";
  for (int i = 1; i <= 80; ++i) times += "," + std::to_string(i * 0.02);
  const std::vector<std::string> args = {"snapshot", run_,      "--out", out,        "--times",
                                         times,      "--width", "1280",  "--height", "720"};
  for (const int signal : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(signal);
    InterruptWhenWorking(args, ReportedFrames, 0.1, signal, root_ + "/snapshots");
  }
  EXPECT_EQ(Entries(root_ + "/snapshots"), std::vector<std::string>{"set"});
}

// The bench's scratch directory (under the temporary directory, named by its pid).
fs::path BenchScratch(int pid) {
  return fs::temp_directory_path() / ("stonewalk-bench-" + std::to_string(pid));
}

TEST_F(InterruptCommands, BenchKeepsTheEarlierJsonAndRemovesItsScratch) {
  const std::string dir = root_ + "/bench";
  fs::create_directories(dir);
  const std::string json = dir + "/bench.json";
  FILE* f = std::fopen(json.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("{\"earlier\": true}\n", f);
  std::fclose(f);
  // Signalled in the closed loop.
  int bench_pid = -1;
  for (const int signal : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(signal);
    InterruptWhenWorking(
        {"bench", "--only", "physics", "--json", json},
        [&](const Child& child) {
          bench_pid = child.pid;
          return fs::exists(BenchScratch(child.pid) / "flat" / "trace.csv");
        },
        0.3, signal, dir);
    EXPECT_FALSE(fs::exists(BenchScratch(bench_pid)));
  }
}

// The demo runs in a child process of the bench: it is stopped too, and reaped.
TEST_F(InterruptCommands, BenchStopsItsDemoChild) {
  const std::string dir = root_ + "/bench_demo";
  fs::create_directories(dir);
  int bench_pid = -1, demo_pid = -1;
  // The demo child's pid is in the name of the run directory it stages.
  const auto demo_simulating = [&](const Child& child) {
    const int pid = bench_pid = child.pid;
    std::error_code ec;
    for (fs::directory_iterator it(BenchScratch(pid) / "demo", ec), end; !ec && it != end;
         it.increment(ec)) {
      const std::string name = it->path().filename().string();
      const std::string prefix = "flat.partial-";
      if (name.rfind(prefix, 0) == 0 && fs::exists(it->path() / "trace.csv")) {
        demo_pid = std::stoi(name.substr(prefix.size()));
        return true;
      }
    }
    return false;
  };
  InterruptWhenWorking({"bench", "--only", "demo", "--json", dir + "/bench.json"}, demo_simulating,
                       0.5, SIGINT, dir);
  EXPECT_TRUE(fs::is_empty(dir));
  EXPECT_FALSE(fs::exists(BenchScratch(bench_pid)));
  ASSERT_GT(demo_pid, 0);
  EXPECT_EQ(kill(demo_pid, 0), -1) << "the demo child still runs";
  EXPECT_EQ(errno, ESRCH);
}

// A suite stops its running runs (their staging directories go) and writes no summary:
// the earlier summary.json in its --out stays as it was.
// (Not an InterruptCommands test: it needs none of the fixture's run.)
TEST(InterruptSuite, StopsItsRunsAndKeepsTheEarlierSummary) {
  const std::string out = ScratchDir("interrupt_suite");
  fs::create_directories(out);
  FILE* f = std::fopen((out + "/summary.json").c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("{\"earlier\": true}\n", f);
  std::fclose(f);
  for (const int signal : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(signal);
    InterruptWhenWorking(
        {"suite", "demo", "--out", out, "--jobs", "2", "--no-video", "--no-report"},
        [&](const Child& child) {
          return fs::exists(out + "/flat-s1.partial-" + std::to_string(child.pid) + "/trace.csv");
        },
        0.2, signal, out);
  }
  fs::remove_all(out);
}

}  // namespace
}  // namespace stonewalk::reliability
