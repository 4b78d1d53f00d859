// The same scenario and seed give byte-identical trace.csv, steps.csv and stones.json,
// run after run and when runs execute at the same time (the demo's parallel mode);
// another seed gives another course, so the comparison can tell runs apart.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "harness.h"

namespace stonewalk::reliability {
namespace {
namespace fs = std::filesystem;

const char* const kCompared[] = {"trace.csv", "steps.csv", "stones.json"};

std::vector<std::string> RunArgs(const std::string& seed, const std::string& out) {
  return {"run", "case3", "--seed", seed, "--steps", "1", "--no-video", "--no-report",
          "--out", out};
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

}  // namespace
}  // namespace stonewalk::reliability
