// The same scenario and seed give byte-identical trace.csv, steps.csv and stones.json,
// run after run and when runs execute at the same time (the demo's parallel mode);
// another seed gives another course, so the comparison can tell runs apart. The video
// rendered beside the simulation is the one rendered after it, byte for byte.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "core/json_file.h"
#include "harness.h"

namespace stonewalk::reliability {
namespace {
namespace fs = std::filesystem;

const char* const kCompared[] = {"trace.csv", "steps.csv", "stones.json"};

std::vector<std::string> RunArgs(const std::string& seed, const std::string& out) {
  return {"run", "case3",      "--seed",      seed,    "--steps",
          "1",   "--no-video", "--no-report", "--out", out};
}

std::map<std::string, std::string> Hashes(const std::string& dir) {
  std::map<std::string, std::string> hashes;
  for (const char* file : kCompared) {
    const fs::path p = fs::path(dir) / file;
    EXPECT_TRUE(fs::is_regular_file(p)) << p;
    EXPECT_GT(fs::file_size(p), 0u) << p;
    hashes[file] = HashFile(p.string());
  }
  return hashes;
}

TEST(Determinism, SameSeedSameBytesInSequenceAndInParallel) {
  const std::string root = ScratchDir("determinism");
  const auto dir = [&](const char* name) { return (fs::path(root) / name).string(); };

  ASSERT_LE(RunStonewalk(RunArgs("7", dir("a"))).status, 1);
  // Again, twice at once, as the demo runs its scenarios in parallel.
  const Child c = Spawn(RunArgs("7", dir("c")));
  const Child d = Spawn(RunArgs("7", dir("d")));
  ASSERT_LE(Wait(c, 120).status, 1);
  ASSERT_LE(Wait(d, 120).status, 1);
  ASSERT_LE(RunStonewalk(RunArgs("8", dir("other_seed"))).status, 1);

  const auto a = Hashes(dir("a"));
  for (const auto& [file, hash] : a) std::printf("%s %s\n", hash.c_str(), file.c_str());
  for (const char* name : {"c", "d"}) {
    const auto h = Hashes(dir(name));
    for (const char* file : kCompared) {
      EXPECT_EQ(h.at(file), a.at(file)) << name << "/" << file << " differs from a/" << file;
    }
  }
  // A different seed draws different stones (case3 varies length and width).
  EXPECT_NE(Hashes(dir("other_seed")).at("stones.json"), a.at("stones.json"));
  fs::remove_all(root);
}

// Every file under `dir` (relative path -> hash), recursively.
std::map<std::string, std::string> TreeHashes(const std::string& dir) {
  std::map<std::string, std::string> hashes;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    hashes[fs::relative(entry.path(), dir).string()] = HashFile(entry.path().string());
  }
  return hashes;
}

// run.json without what is measured (wall times, QP and tick times).
nlohmann::json WithoutMeasuredTimes(nlohmann::json run) {
  run.erase("timings");
  run.erase("memory");  // the process's resident set, measured
  run.erase("control_tick");
  for (const char* key : {"median_us", "p99_us", "max_us"}) run["qp"].erase(key);
  return run;
}

// `run` renders video.mp4 and strip.png on a second thread while it simulates;
// --render-after renders them from the finished files. Both must write the same bytes
// in every file, except the ones that hold measured times: timing.csv, run.json's
// timings and memory, and the report's QP-time figure and tables.
TEST(Determinism, VideoRenderedBesideTheSimulationIsByteIdenticalToAfterIt) {
  const std::string root = ScratchDir("render_beside");
  const std::string beside = (fs::path(root) / "beside").string();
  const std::string after = (fs::path(root) / "after").string();
  ASSERT_LE(RunStonewalk({"run", "flat", "--out", beside}, 600).status, 1);
  ASSERT_LE(RunStonewalk({"run", "flat", "--render-after", "--out", after}, 600).status, 1);

  const std::set<std::string> measured = {"timing.csv", "run.json", "report.html",
                                          "figures/qp_times.svg", "figures/qp_times.png"};
  const auto a = TreeHashes(beside);
  const auto b = TreeHashes(after);
  ASSERT_TRUE(a.count("video.mp4") && a.count("strip.png") && a.count("trace.csv"));
  EXPECT_GT(fs::file_size(fs::path(beside) / "video.mp4"), 10000u);
  std::vector<std::string> names_a, names_b;
  for (const auto& [name, hash] : a) names_a.push_back(name);
  for (const auto& [name, hash] : b) names_b.push_back(name);
  ASSERT_EQ(names_a, names_b);
  for (const auto& [name, hash] : a) {
    if (measured.count(name)) continue;
    EXPECT_EQ(hash, b.at(name)) << name << " differs between a run rendered beside and after";
  }
  EXPECT_EQ(WithoutMeasuredTimes(ReadJson(beside + "/run.json")),
            WithoutMeasuredTimes(ReadJson(after + "/run.json")));
  fs::remove_all(root);
}

}  // namespace
}  // namespace stonewalk::reliability
