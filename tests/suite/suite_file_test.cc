// The suite file: runs in file order, seed lists and ranges, built-in suites, shards
// that partition the runs, and errors that name file, line and key.
#include "suite/suite_file.h"

#include <gtest/gtest.h>

#include <set>

#include "core/error.h"
#include "core/scenario.h"

namespace stonewalk {
namespace {

TEST(SuiteFile, ExpandsSeedListsAndRangesInFileOrder) {
  const Suite suite = ParseSuite(R"([suite]
name = "regression"
[[run]]
scenario = "case1"
seeds = [1001, 1002]
steps = 30
[[run]]
scenario = "case3"
seeds = { from = 7, to = 9 }
[[run]]
scenario = "flat"
)",
                                 "/srv/suites/regression.toml");
  EXPECT_EQ(suite.name, "regression");
  ASSERT_EQ(suite.runs.size(), 6u);
  const char* names[] = {"case1-s1001", "case1-s1002", "case3-s7",
                         "case3-s8",    "case3-s9",    "flat-s1"};
  for (size_t i = 0; i < suite.runs.size(); ++i) {
    EXPECT_EQ(suite.runs[i].name, names[i]);
    EXPECT_EQ(suite.runs[i].index, static_cast<int>(i));
  }
  EXPECT_EQ(suite.runs[0].steps, 30);
  EXPECT_FALSE(suite.runs[2].steps.has_value());
  EXPECT_DOUBLE_EQ(suite.runs[0].tolerance, 0.025);
}

TEST(SuiteFile, BuiltinSuites) {
  const Suite paper = LoadSuite("paper");
  EXPECT_EQ(paper.runs.size(), 60u);
  EXPECT_EQ(paper.runs.front().name, "case1-s1001");
  EXPECT_EQ(paper.runs.back().name, "case3-s1020");
  EXPECT_EQ(paper.runs.back().steps, 30);
  const Suite demo = LoadSuite("demo");
  ASSERT_EQ(demo.runs.size(), 4u);
  EXPECT_EQ(demo.runs[0].scenario, "flat");
}

// The README's comparison table comes from assets/eval/comparison.toml: every course
// (case1-3) with each of the five controllers on the held-out seeds 1001-1020, 30 steps.
TEST(SuiteFile, ComparisonSuiteCoversTheReadmeTable) {
  const Suite suite = LoadSuite(STONEWALK_SOURCE_DIR "/assets/eval/comparison.toml");
  ASSERT_EQ(suite.runs.size(), 3u * 5u * 20u);
  std::set<std::string> scenarios;
  for (const SuiteRun& run : suite.runs) {
    scenarios.insert(run.scenario_name);
    EXPECT_GE(run.seed, 1001u);
    EXPECT_LE(run.seed, 1020u);
    EXPECT_EQ(LoadScenario(run.scenario).walk.steps, 30) << run.scenario;
  }
  EXPECT_EQ(scenarios.size(), 15u);
  EXPECT_EQ(LoadScenario(STONEWALK_SOURCE_DIR "/assets/eval/case2-library-nobarriers.toml")
                .controller.barriers,
            false);
}

TEST(SuiteFile, ShardsPartitionTheRuns) {
  const Suite paper = LoadSuite("paper");
  for (int n : {1, 2, 7, 60, 61}) {
    std::multiset<int> seen;
    for (int k = 1; k <= n; ++k) {
      for (const SuiteRun& run : ShardRuns(paper.runs, Shard{k, n})) seen.insert(run.index);
    }
    ASSERT_EQ(seen.size(), paper.runs.size()) << n;
    for (int i = 0; i < static_cast<int>(paper.runs.size()); ++i) EXPECT_EQ(seen.count(i), 1u);
  }
  const std::vector<SuiteRun> second = ShardRuns(paper.runs, ParseShard("2/3"));
  EXPECT_EQ(second.front().index, 1);
  EXPECT_EQ(second[1].index, 4);
}

TEST(SuiteFile, BadShardsAreInputErrors) {
  for (const char* text : {"0/2", "3/2", "1/0", "a/2", "1-2", "1/", "/2", "1/2/3"}) {
    try {
      ParseShard(text);
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "--shard") << text;
    }
  }
}

TEST(SuiteFile, ErrorsNameLineAndKey) {
  struct Case {
    const char* text;
    int line;
    const char* key;
  };
  const Case cases[] = {
      {"[suite]\nname = \"x\"\ncolour = 1\n[[run]]\nscenario = \"flat\"\n", 3, "suite.colour"},
      {"[[run]]\nscenario = \"flat\"\nseed = 4\n", 3, "run[0].seed"},
      {"[[run]]\nseeds = [1]\n", 1, "run[0].scenario"},
      {"[[run]]\nscenario = \"nosuch.toml\"\n", 2, "run[0].scenario"},
      {"[[run]]\nscenario = \"flat\"\nseeds = { from = 9, to = 3 }\n", 3, "run[0].seeds"},
      {"[[run]]\nscenario = \"flat\"\nseeds = [1, -2]\n", 3, "run[0].seeds[1]"},
      {"[[run]]\nscenario = \"flat\"\nseeds = [1, 1]\n", 3, "run[0].seeds"},
      {"[[run]]\nscenario = \"flat\"\nsteps = 0\n", 3, "run[0].steps"},
      {"[suite]\nname = \"x\"\n", 1, "run"},
  };
  for (const Case& c : cases) {
    try {
      ParseSuite(c.text, "/srv/suites/bad_suite.toml");
      ADD_FAILURE() << c.text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "/srv/suites/bad_suite.toml") << c.text;
      EXPECT_EQ(e.line(), c.line) << c.text << "\n" << e.what();
      EXPECT_EQ(e.key(), c.key) << c.text << "\n" << e.what();
    }
  }
}

}  // namespace
}  // namespace stonewalk
