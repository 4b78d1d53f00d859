// End-to-end tests of the command line: exit statuses, messages, and that bad input
// writes nothing (docs/method.md §7).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/json_file.h"
#include "model/model.h"
#include "run_files/run_json.h"
#include "run_files/stones_json.h"
#include "run_files/trace_csv.h"
#include "support/scratch.h"

namespace stonewalk {
namespace {
namespace fs = std::filesystem;

struct Result {
  int status = -1;
  std::string err;
};

// A scratch path of this test process: ctest runs the Cli tests in parallel, each in
// its own process, and they must not share files.
fs::path Scratch(const std::string& name) { return test::ScratchPath("cli-" + name); }

// Runs the stonewalk binary with `args`; captures stderr.
Result Stonewalk(const std::string& args) {
  const char* bin = std::getenv("STONEWALK_BIN");
  EXPECT_NE(bin, nullptr);
  const fs::path err_file = Scratch("stderr.txt");
  const std::string command =
      std::string(bin) + " " + args + " 2>" + err_file.string() + " >/dev/null";
  const int raw = std::system(command.c_str());
  Result r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(err_file);
  r.err.assign(std::istreambuf_iterator<char>(in), {});
  return r;
}

fs::path Fresh(const std::string& name) {
  const fs::path p = Scratch(name);
  fs::remove_all(p);
  return p;
}

fs::path WriteFile(const std::string& name, const std::string& text) {
  const fs::path p = Scratch(name);
  std::ofstream(p) << text;
  return p;
}

TEST(Cli, HelpTellsTheCommands) {
  const char* bin = std::getenv("STONEWALK_BIN");
  ASSERT_NE(bin, nullptr);
  const fs::path out = Scratch("help.txt");
  ASSERT_EQ(std::system((std::string(bin) + " --help >" + out.string()).c_str()), 0);
  std::ifstream in(out);
  const std::string help(std::istreambuf_iterator<char>(in), {});
  for (const char* word : {"run", "demo"}) EXPECT_NE(help.find(word), std::string::npos) << word;
}

TEST(Cli, BadInputExitsTwoAndWritesNothing) {
  const fs::path bad_toml = WriteFile("typo.toml", "[walk]\nspeed = 0.6\nsetps = 4\n");
  const fs::path broken_toml = WriteFile("broken.toml", "[walk\nspeed = 0.6\n");
  const fs::path negative =
      WriteFile("neg.toml", "[terrain]\nlength = { min = -0.2, max = 0.3 }\n");
  const fs::path wide_tol = WriteFile("tol.toml", "[terrain]\ntolerance = 0.4\n");
  const fs::path zero_steps = WriteFile("zero.toml", "[walk]\nsteps = 0\n");
  // The gait file walks at its own vd; another speed with reference = "gait" is an error.
  const fs::path gait_speed =
      WriteFile("gait_speed.toml", "[walk]\nspeed = 0.5\n[controller]\nreference = \"gait\"\n");
  const fs::path bad_reference = WriteFile("reference.toml", "[controller]\nreference = \"hzd\"\n");
  struct Case {
    std::string args;
    std::string expected_in_message;
  };
  const Case cases[] = {
      {"run nosuchcase", "unknown scenario"},
      {"run " + bad_toml.string(), "typo.toml:3: walk.setps: unknown key"},
      {"run " + broken_toml.string(), "broken.toml:1"},
      {"run " + negative.string(), "terrain.length.min"},
      {"run " + wide_tol.string(), "terrain.tolerance"},
      {"run " + zero_steps.string(), "walk.steps"},
      {"run " + gait_speed.string(), "walk.speed: the gait"},
      {"run " + bad_reference.string(), "reference.toml:2: controller.reference"},
      {"run flat --steps 0", "--steps"},
      {"run flat --seed notanumber", "--seed"},
      {"run /nonexistent/scenario.toml", "cannot open"},
      {"run flat --out /nonexistent/dir/run", "--out"},
      {"frobnicate", "<command line>: A subcommand is required"},
  };
  for (const Case& c : cases) {
    const fs::path out = Fresh("bad_out");
    const std::string args =
        c.args.find("--out") == std::string::npos ? c.args + " --out " + out.string() : c.args;
    const Result r = Stonewalk(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    ASSERT_FALSE(c.expected_in_message.empty()) << args;  // "" is found in any message
    EXPECT_NE(r.err.find(c.expected_in_message), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

TEST(Cli, BadInputLeavesAnEarlierRunAsItWas) {
  const fs::path out = Fresh("keep");
  fs::create_directories(out);
  std::ofstream(out / "run.json") << "{\"status\": \"earlier\"}";
  const fs::path bad = WriteFile("keep.toml", "[terrain]\nwidth = { min = 0.3, max = 0.1 }\n");
  EXPECT_EQ(Stonewalk("run " + bad.string() + " --out " + out.string()).status, 2);
  EXPECT_EQ(ReadJson((out / "run.json").string())["status"], "earlier");
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 1);
}

TEST(Cli, RunWritesTheWholeRunDirectory) {
  const fs::path out = Fresh("case3");
  const Result r =
      Stonewalk("run case3 --seed 1 --steps 2 --no-video --no-report --out " + out.string());
  ASSERT_TRUE(r.status == 0 || r.status == 1) << r.err;
  for (const char* file : {"run.json", "scene.xml", "stones.json", "steps.csv", "trace.csv"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  // No staging directory is left beside the run.
  for (const auto& entry : fs::directory_iterator(out.parent_path())) {
    EXPECT_EQ(entry.path().string().find(out.string() + ".partial"), std::string::npos);
  }
  // scene.xml loads on its own from its directory, with the course's stones.
  ModelPtr m = LoadModel((out / "scene.xml").string());
  EXPECT_EQ(m->nq, 24);
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_GEOM, "stone_0"), 0);
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_GEOM, "stone_1"), 0);
  // The run's files agree with each other.
  const run_files::RunJson run = run_files::RunJson::Read((out / "run.json").string());
  EXPECT_EQ(run.seed(), 1);
  EXPECT_EQ(run_files::ReadStonesJson((out / "stones.json").string()).stones.size(), 2u);
  const run_files::TraceData trace = run_files::ReadTraceCsv((out / "trace.csv").string());
  EXPECT_EQ(run_files::TraceColumns(trace.shape).size(), 4u + 24 + 23 + 15 + 13);
  EXPECT_EQ(static_cast<int>(trace.rows()), run.counts().ticks);
}

TEST(Cli, LibraryModeRefusesStepsOutsideTheLibrary) {
  // The shipped library spans 22-50 cm of step length; 15-60 cm is outside it.
  const fs::path scenario =
      WriteFile("outside_library.toml",
                "[walk]\nsteps = 5\n[terrain]\nlength = { min = 0.15, max = 0.60 }\n"
                "[controller]\nreference = \"library\"\n");
  const fs::path out = Fresh("outside_library_run");
  const Result r =
      Stonewalk("run " + scenario.string() + " --no-video --no-report --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(scenario.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("terrain.length"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("outside the gait library"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, MalformedGaitLibraryIsExitTwoNamingFileAndKey) {
  const fs::path library =
      WriteFile("broken_library.json", R"({"format": "stonewalk-gait-library-1",
    "step_lengths": [0.3, 0.4], "step_widths": [0.2, 0.3],
    "gaits": [{"format": "stonewalk-gait-1"}]})");
  const fs::path scenario = WriteFile("broken_library.toml",
                                      "[walk]\nsteps = 5\n[controller]\nreference = \"library\"\n"
                                      "library = \"" +
                                          library.string() + "\"\n");
  const fs::path out = Fresh("broken_library_run");
  const Result r =
      Stonewalk("run " + scenario.string() + " --no-video --no-report --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(library.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("gaits[0]"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, GaitLibraryConfigErrorsNameFileLineAndKey) {
  const fs::path config = WriteFile(
      "bad_library.toml", "[library]\nstep_lengths = [0.3, 0.2]\nstep_widths = [0.2, 0.3]\n");
  const fs::path out = Scratch("bad_library.json");
  fs::remove(out);
  const Result r = Stonewalk("gait library --config " + config.string() + " --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(config.string() + ":2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("library.step_lengths"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace stonewalk
