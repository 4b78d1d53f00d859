// `stonewalk suite` end to end, on short runs: a suite with one toppling run (exit 1,
// junit.xml and summary.json agree on it, index.html loads with its thumbnails in
// headless Chromium), the same suite in two shards through GNU parallel merged into the
// same summary, and bad suite files that exit 2 writing nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <tinyxml2.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <string>

#include "core/json_file.h"
#include "run_files/run_json.h"
#include "support/shell_command.h"
#include "support/time_scale.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;
constexpr const char* kChromium = "/usr/bin/chromium";

using test::Command;
using test::ReadText;
using test::Scratch;
using test::Shell;
using test::Stonewalk;

// Short runs: two steps of case1's stones at a small video size, and a run pushed over
// sideways after its first touchdown.
fs::path WriteMixedSuite(const fs::path& dir) {
  fs::create_directories(dir);
  std::ofstream(dir / "walk.toml") << "[walk]\nspeed = 0.6\nsteps = 2\n[terrain]\nseed = 1\n"
                                      "length = { min = 0.22, max = 0.50 }\n"
                                      "[render]\nwidth = 320\nheight = 180\nfps = 10\n";
  std::ofstream(dir / "topple.toml") << "[walk]\nsteps = 3\n[render]\nwidth = 320\nheight = 180\n"
                                        "fps = 10\n[[push]]\nt = 1.7\nforce = [0, 1500, 0]\n"
                                        "duration = 0.3\n";
  std::ofstream(dir / "mixed.toml") << "[suite]\nname = \"mixed\"\n"
                                       "[[run]]\nscenario = \"walk.toml\"\nseeds = [1001, 1002]\n"
                                       "[[run]]\nscenario = \"topple.toml\"\nseeds = [5]\n";
  return dir / "mixed.toml";
}

// The summary without what differs from run to run (wall times).
nlohmann::json WithoutTimings(nlohmann::json summary) {
  summary["totals"].erase("wall_s");
  for (auto& run : summary["runs"]) run.erase("wall_s");
  return summary;
}

std::string ChromiumCommand(const fs::path& profile, const std::string& flags,
                            const fs::path& page) {
  return test::ShellTimeout(90) + kChromium +
         " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
         " --disable-background-networking --disable-component-update --disable-sync"
         " --hide-scrollbars --mute-audio --user-data-dir=" +
         profile.string() + " --virtual-time-budget=10000 " + flags + " 'file://" +
         fs::absolute(page).string() + "'";
}

int Attribute(const std::string& dom, const std::string& name) {
  std::smatch match;
  if (!std::regex_search(dom, match, std::regex(name + "=\"([0-9]+)\""))) return -1;
  return std::stoi(match[1].str());
}

TEST(SuiteCli, OneToppledRunFailsTheSuiteAndEveryOutputSaysWhere) {
  const fs::path dir = Scratch("mixed");
  fs::remove_all(dir);
  const fs::path suite = WriteMixedSuite(dir);
  const fs::path out = dir / "out";
  const Command c = Stonewalk("suite " + suite.string() + " --out " + out.string() + " --jobs 2");
  ASSERT_EQ(c.status, 1) << c.out << c.err;

  // The toppled run's own run.json: it fell, at a step and a time.
  const run_files::RunJson fallen =
      run_files::RunJson::Read((out / "topple-s5" / "run.json").string());
  ASSERT_EQ(fallen.status(), "fell");
  ASSERT_TRUE(fallen.failure().has_value());
  const int step = fallen.failure()->step;
  const double t = fallen.failure()->t;

  const nlohmann::json summary = ReadJson((out / "summary.json").string());
  EXPECT_EQ(summary["totals"]["runs"], 3);
  EXPECT_EQ(summary["totals"]["passed"], 2);
  EXPECT_EQ(summary["totals"]["failed"], 1);
  ASSERT_EQ(summary["runs"].size(), 3u);
  EXPECT_EQ(summary["runs"][0]["name"], "walk-s1001");
  EXPECT_EQ(summary["runs"][1]["name"], "walk-s1002");
  const nlohmann::json& failed = summary["runs"][2];
  EXPECT_EQ(failed["name"], "topple-s5");
  EXPECT_EQ(failed["passed"], false);
  EXPECT_EQ(failed["status"], "fell");
  EXPECT_EQ(failed["failure"]["step"], step);
  EXPECT_DOUBLE_EQ(failed["failure"]["t"].get<double>(), t);
  for (int i = 0; i < 2; ++i) {
    const nlohmann::json& run = summary["runs"][static_cast<size_t>(i)];
    EXPECT_EQ(run["passed"], true) << run.dump();
    EXPECT_EQ(run["touchdowns"], 2);
    EXPECT_EQ(run["within_tolerance"], 2);
    EXPECT_TRUE(run["failure"].is_null());
  }

  // junit.xml parses, with three testcases and one failure naming the step and time.
  tinyxml2::XMLDocument junit;
  ASSERT_EQ(junit.LoadFile((out / "junit.xml").c_str()), tinyxml2::XML_SUCCESS);
  const tinyxml2::XMLElement* testsuite =
      junit.FirstChildElement("testsuites")->FirstChildElement("testsuite");
  ASSERT_NE(testsuite, nullptr);
  EXPECT_EQ(testsuite->IntAttribute("tests"), 3);
  EXPECT_EQ(testsuite->IntAttribute("failures"), 1);
  int testcases = 0, failures = 0;
  for (const auto* tc = testsuite->FirstChildElement("testcase"); tc;
       tc = tc->NextSiblingElement("testcase")) {
    ++testcases;
    if (const auto* failure = tc->FirstChildElement("failure")) {
      ++failures;
      EXPECT_STREQ(tc->Attribute("name"), "topple-s5");
      const std::string message = failure->Attribute("message");
      EXPECT_NE(message.find("step " + std::to_string(step)), std::string::npos) << message;
      char time[32];
      std::snprintf(time, sizeof time, "t = %.3f s", t);
      EXPECT_NE(message.find(time), std::string::npos) << message;
    }
  }
  EXPECT_EQ(testcases, 3);
  EXPECT_EQ(failures, 1);

  // summary.csv: a header and a row per run.
  const std::string csv = ReadText(out / "summary.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  EXPECT_NE(csv.find("topple-s5,topple,5,fell,false"), std::string::npos) << csv;

  // The walk scenario's totals pool its two runs' run.json: touchdowns summed, the
  // barrier-active share over all their single-support ticks, ‖u‖ and CoT averaged.
  const nlohmann::json& walk = summary["totals"]["scenarios"]["walk"];
  long single_support = 0, active = 0;
  double torque = 0.0, cot = 0.0;
  for (const char* name : {"walk-s1001", "walk-s1002"}) {
    const run_files::RunJson run = run_files::RunJson::Read((out / name / "run.json").string());
    single_support += run.barrier_activity().single_support_ticks;
    active += run.barrier_activity().active_ticks;
    torque += run.effort().mean_torque_norm / 2.0;
    cot += run.effort().cost_of_transport / 2.0;
  }
  ASSERT_GT(single_support, 0);
  ASSERT_GT(torque, 10.0);  // a walking robot's motors carry tens of N·m at least
  EXPECT_EQ(walk["runs"], 2);
  EXPECT_EQ(walk["passed"], 2);
  EXPECT_EQ(walk["touchdowns"], 4);
  EXPECT_EQ(walk["within_tolerance"], 4);
  EXPECT_NEAR(walk["barrier_active_fraction"].get<double>(),
              static_cast<double>(active) / single_support, 1e-12);
  EXPECT_NEAR(walk["mean_torque_norm"].get<double>(), torque, 1e-9 * torque);
  EXPECT_NEAR(walk["cost_of_transport"].get<double>(), cot, 1e-9 * std::max(cot, 1e-3));
  EXPECT_EQ(walk["seed_range"], nlohmann::json({1001, 1002}));
  EXPECT_EQ(summary["totals"]["scenarios"]["topple"]["passed"], 0);

  // scenarios.csv: a header and a row per scenario, with the same totals.
  const std::string scenarios = ReadText(out / "scenarios.csv");
  EXPECT_EQ(std::count(scenarios.begin(), scenarios.end(), '\n'), 3) << scenarios;
  EXPECT_NE(scenarios.find("\ntopple,1,0,"), std::string::npos) << scenarios;
  EXPECT_NE(scenarios.find("\nwalk,2,2,4,4,"), std::string::npos) << scenarios;

  // index.html in headless Chromium: every strip thumbnail loads, and it screenshots.
  if (!fs::exists(kChromium)) GTEST_SKIP() << kChromium << " is not installed";
  const fs::path page = out / "index.html";
  const std::string html = ReadText(page);
  EXPECT_NE(html.find("href=\"walk-s1001/report.html\""), std::string::npos);
  EXPECT_NE(html.find("href=\"topple-s5/video.mp4\""), std::string::npos);
  EXPECT_NE(html.find("<tr><td>walk</td><td>2 / 2</td><td>4 / 4</td>"), std::string::npos);
  const fs::path profile = dir / "profile";
  const Command dom = Shell(ChromiumCommand(profile, "--dump-dom", page));
  ASSERT_EQ(dom.status, 0) << dom.err;
  EXPECT_EQ(Attribute(dom.out, "data-images"), 3) << dom.out.substr(0, 3000);
  EXPECT_EQ(Attribute(dom.out, "data-images-failed"), 0);
  const fs::path shot = fs::absolute("suite_index_screenshot.png");
  fs::remove(shot);
  const Command screenshot = Shell(
      ChromiumCommand(profile, "--window-size=1280,1600 --screenshot=" + shot.string(), page));
  ASSERT_EQ(screenshot.status, 0) << screenshot.err;
  const cv::Mat image = cv::imread(shot.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 1280);
  fs::remove_all(dir);
}

TEST(SuiteCli, TwoShardsThroughGnuParallelMergeIntoTheUnshardedSummary) {
  if (std::system("command -v parallel >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "GNU parallel is not installed (Debian package parallel; "
                    ".ci/install-deps.sh installs it)";
  }
  const fs::path dir = Scratch("shards");
  fs::remove_all(dir);
  const fs::path suite = WriteMixedSuite(dir);
  const std::string common = " --no-video --no-report --jobs 1";
  const Command whole =
      Stonewalk("suite " + suite.string() + " --out " + (dir / "whole").string() + common);
  ASSERT_EQ(whole.status, 1) << whole.out << whole.err;
  // The README's form: one shard per job, then the merge.
  const Command sharded =
      Shell("cd " + dir.string() + " && parallel " + test::StonewalkBin() +
            " suite mixed.toml --out shard{} --shard {}/2" + common + " ::: 1 2");
  ASSERT_EQ(sharded.status, 1) << sharded.out << sharded.err;  // one shard has the failure
  const Command merged =
      Stonewalk("suite merge " + (dir / "shard1").string() + " " + (dir / "shard2").string() +
                " --out " + (dir / "merged").string());
  ASSERT_EQ(merged.status, 1) << merged.out << merged.err;
  const nlohmann::json one = ReadJson((dir / "whole" / "summary.json").string());
  const nlohmann::json two = ReadJson((dir / "merged" / "summary.json").string());
  EXPECT_EQ(WithoutTimings(one), WithoutTimings(two));
  EXPECT_EQ(ReadJson((dir / "shard1" / "summary.json").string())["runs"].size(), 2u);
  EXPECT_EQ(ReadJson((dir / "shard2" / "summary.json").string())["runs"].size(), 1u);
  for (const char* run : {"walk-s1001", "walk-s1002", "topple-s5"}) {
    EXPECT_TRUE(fs::exists(dir / "merged" / run / "run.json")) << run;
  }
  // The junit.xml files agree too, but for the times.
  const std::regex times("time=\"[0-9.]+\"");
  EXPECT_EQ(std::regex_replace(ReadText(dir / "whole" / "junit.xml"), times, ""),
            std::regex_replace(ReadText(dir / "merged" / "junit.xml"), times, ""));

  // A merge missing a shard, or given one twice, is exit 2 and writes nothing.
  for (const std::string& shards :
       {(dir / "shard1").string(), (dir / "shard2").string() + " " + (dir / "shard2").string()}) {
    const Command bad = Stonewalk("suite merge " + shards + " --out " + (dir / "bad").string());
    EXPECT_EQ(bad.status, 2) << bad.err;
    EXPECT_NE(bad.err.find("shard"), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(dir / "bad"));
  }
  // A merge never replaces a directory stonewalk did not write.
  const fs::path foreign = dir / "foreign";
  fs::create_directories(foreign / "walk-s1002");
  std::ofstream(foreign / "walk-s1002" / "notes.txt") << "mine\n";
  const Command refused = Stonewalk("suite merge " + (dir / "shard1").string() + " " +
                                    (dir / "shard2").string() + " --out " + foreign.string());
  EXPECT_EQ(refused.status, 2) << refused.err;
  EXPECT_NE(refused.err.find("not written by stonewalk"), std::string::npos) << refused.err;
  EXPECT_EQ(ReadText(foreign / "walk-s1002" / "notes.txt"), "mine\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(foreign), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(SuiteCli, ProgressOnATerminalAndARunThatCannotBeWrittenIsAnError) {
  if (std::system("command -v script >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "script (util-linux) is not installed: no terminal to test with";
  }
  const fs::path dir = Scratch("terminal");
  fs::remove_all(dir);
  const fs::path suite = WriteMixedSuite(dir);
  // A directory stonewalk did not write stands where one run goes: that run cannot be
  // written, the others can.
  const fs::path out = dir / "out";
  fs::create_directories(out / "walk-s1002");
  std::ofstream(out / "walk-s1002" / "notes.txt") << "mine\n";
  const fs::path typescript = dir / "typescript";
  const Command c =
      Shell("script -qfec '" + test::StonewalkBin() + " suite " + suite.string() + " --out " +
            out.string() + " --no-video --no-report --jobs 1' " + typescript.string());
  EXPECT_EQ(c.status, 3) << c.out << c.err;
  const std::string terminal = ReadText(typescript);
  EXPECT_NE(terminal.find("suite mixed: 0/3 runs done, 0 failed, ETA ?"), std::string::npos)
      << terminal;
  EXPECT_TRUE(
      std::regex_search(terminal, std::regex("1/3 runs done, 0 failed, ETA [0-9]+:[0-9]{2}")))
      << terminal;
  EXPECT_NE(terminal.find("3/3 runs done, 2 failed"), std::string::npos) << terminal;

  const nlohmann::json summary = ReadJson((out / "summary.json").string());
  EXPECT_EQ(summary["totals"]["errors"], 1);
  EXPECT_EQ(summary["totals"]["failed"], 2);
  const nlohmann::json& error = summary["runs"][1];
  EXPECT_EQ(error["status"], "error");
  EXPECT_NE(error["failure"]["reason"].get<std::string>().find("not written by stonewalk"),
            std::string::npos)
      << error.dump();
  EXPECT_EQ(ReadText(out / "walk-s1002" / "notes.txt"), "mine\n");
  tinyxml2::XMLDocument junit;
  ASSERT_EQ(junit.LoadFile((out / "junit.xml").c_str()), tinyxml2::XML_SUCCESS);
  const tinyxml2::XMLElement* testsuite =
      junit.FirstChildElement("testsuites")->FirstChildElement("testsuite");
  EXPECT_EQ(testsuite->IntAttribute("errors"), 1);
  EXPECT_EQ(testsuite->IntAttribute("failures"), 1);
  fs::remove_all(dir);
}

TEST(SuiteCli, BadSuiteFilesExitTwoAndWriteNothing) {
  const fs::path dir = Scratch("bad");
  fs::remove_all(dir);
  fs::create_directories(dir);
  struct Case {
    std::string text;
    std::string message;
  };
  const Case cases[] = {
      {"[suite]\nname = \"x\"\n[[run]]\nscenario = \"flat\"\nrepeat = 2\n",
       "bad.toml:5: run[0].repeat: unknown key"},
      {"[[run]]\nscenario = \"missing.toml\"\n", "bad.toml:2: run[0].scenario"},
      {"[[run]]\nseeds = [1]\n", "bad.toml:1: run[0].scenario: missing"},
      {"[[run]]\nscenario = \"flat\"\nseeds = { from = 20, to = 10 }\n",
       "bad.toml:3: run[0].seeds"},
      {"[[run]]\nscenario = \"flat\"\nseeds = { from = 1 }\n", "bad.toml:3: run[0].seeds"},
      {"[[run]]\nscenario = \"flat\"\nseeds = [\"one\"]\n", "bad.toml:3: run[0].seeds[0]"},
      {"[[run]\nscenario = \"flat\"\n", "bad.toml:1"},
  };
  for (const Case& c : cases) {
    std::ofstream(dir / "bad.toml") << c.text;
    const fs::path out = dir / "out";
    const Command r = Stonewalk("suite " + (dir / "bad.toml").string() + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << c.text << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.text << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.text;
  }
  std::ofstream(dir / "good.toml") << "[[run]]\nscenario = \"flat\"\n";
  const Command no_parent = Stonewalk("suite " + (dir / "good.toml").string() + " --out " +
                                      (dir / "no" / "such" / "out").string());
  EXPECT_EQ(no_parent.status, 2) << no_parent.err;
  EXPECT_NE(no_parent.err.find("--out: parent directory does not exist"), std::string::npos)
      << no_parent.err;
  EXPECT_FALSE(fs::exists(dir / "no"));
  for (const std::string args : {"--shard 3/2", "--shard x", "--jobs 0"}) {
    const Command r = Stonewalk("suite " + (dir / "good.toml").string() + " --out " +
                                (dir / "out").string() + " " + args);
    EXPECT_EQ(r.status, 2) << args << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << args;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stonewalk
