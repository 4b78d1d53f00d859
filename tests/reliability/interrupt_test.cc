// An interrupted run (SIGINT, SIGTERM) stops within a second with a message and
// status 130, leaves the earlier run at --out byte-identical and leaves no staging
// directory behind (atomic outputs).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "harness.h"

namespace stonewalk::reliability {
namespace {
namespace fs = std::filesystem;

// Sends `signal_number` once the child is simulating (its staging directory holds a
// trace.csv, so the signal lands mid-run), or after 10 s (times TimeScale()) if it
// never gets there.
void InterruptAndCheck(int signal_number, const std::string& name) {
  const std::string root = ScratchDir(name);
  const std::string out = (fs::path(root) / "run").string();
  const Finished first =
      RunStonewalk({"run", "flat", "--steps", "1", "--no-video", "--no-report", "--out", out});
  ASSERT_TRUE(first.status == 0 || first.status == 1) << first.err;
  const std::vector<std::string> before = Fingerprint(out);

  // 200 steps of standing: minutes of simulated time, far longer than the test.
  const Child child =
      Spawn({"run", "flat", "--steps", "200", "--no-video", "--no-report", "--out", out});
  const fs::path trace = out + ".partial-" + std::to_string(child.pid) + "/trace.csv";
  WaitUntil([&] { return fs::exists(trace); }, 10.0);
  EXPECT_TRUE(fs::exists(trace)) << "the run never started simulating";
  // Half a second (times TimeScale()) into the simulation.
  std::this_thread::sleep_for(std::chrono::duration<double>(0.5 * TimeScale()));
  ASSERT_EQ(kill(child.pid, signal_number), 0);
  const Finished r = Wait(child, 10.0);
  std::printf("signal %d: exit %d after %.3f s: %s", signal_number, r.status, r.seconds,
              r.err.c_str());

  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.status, 130) << r.err;
  EXPECT_LT(r.seconds, 1.0 * TimeScale()) << "took " << r.seconds << " s to stop";
  EXPECT_NE(r.err.find("interrupted"), std::string::npos) << r.err;
  EXPECT_EQ(Fingerprint(out), before) << "the earlier run changed";
  EXPECT_EQ(Entries(root), std::vector<std::string>{"run"}) << "a staging directory was left";
  fs::remove_all(root);
}

TEST(Interrupt, SigintKeepsTheEarlierRun) { InterruptAndCheck(SIGINT, "sigint"); }

TEST(Interrupt, SigtermKeepsTheEarlierRun) { InterruptAndCheck(SIGTERM, "sigterm"); }

// A run killed outright (SIGKILL: no handler runs) leaves its staging directory; the
// earlier run is still intact, and the next run removes the dead process's leftovers.
TEST(Interrupt, SigkillLeavesTheEarlierRunAndTheNextRunCleansUp) {
  const std::string root = ScratchDir("sigkill");
  const std::string out = (fs::path(root) / "run").string();
  const std::vector<std::string> quick = {"run",        "flat",        "--steps", "1",
                                          "--no-video", "--no-report", "--out",   out};
  ASSERT_LE(RunStonewalk(quick).status, 1);
  const std::vector<std::string> before = Fingerprint(out);

  const Child child =
      Spawn({"run", "flat", "--steps", "200", "--no-video", "--no-report", "--out", out});
  const fs::path staging = out + ".partial-" + std::to_string(child.pid);
  WaitUntil([&] { return fs::exists(staging / "trace.csv"); }, 10.0);
  ASSERT_EQ(kill(child.pid, SIGKILL), 0);
  EXPECT_EQ(Wait(child, 10.0).signal, SIGKILL);
  EXPECT_EQ(Fingerprint(out), before);
  EXPECT_TRUE(fs::exists(staging));

  ASSERT_LE(RunStonewalk(quick).status, 1);
  EXPECT_EQ(Entries(root), std::vector<std::string>{"run"});
  fs::remove_all(root);
}

}  // namespace
}  // namespace stonewalk::reliability
