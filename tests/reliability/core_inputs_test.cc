// Edge cases of the core readers and of the staged output directory found while
// hardening them: each test names the fault it guards against.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cfloat>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/csv.h"
#include "core/error.h"
#include "core/json_file.h"
#include "core/run_directory.h"
#include "core/scenario.h"
#include "harness.h"

namespace stonewalk {
namespace {
namespace fs = std::filesystem;
using reliability::Entries;
using reliability::ScratchDir;

void WriteText(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

template <typename F>
InputError ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("", 0, "", "");
}

TEST(InputErrorMessage, IsOneBoundedLineWhateverTheBytes) {
  const InputError e("a\nb.toml", 3, std::string("k\ney\x01") + std::string(5000, 'x'),
                     "bad\r\nvalue");
  const std::string what = e.what();
  EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  EXPECT_EQ(what.find('\r'), std::string::npos) << what;
  EXPECT_NE(what.find("a\\nb.toml:3: k\\ney\\x01"), std::string::npos) << what;
  EXPECT_LT(what.size(), 1000u);
  EXPECT_EQ(e.key().size(), 5005u);  // the key itself is kept whole
}

TEST(CsvReader, ReadsSubnormalNumbersItsWriterWrites) {
  const std::string dir = ScratchDir("csv_subnormal");
  const std::string path = dir + "/t.csv";
  {
    CsvWriter w(path, {"a", "b"});
    w.field(4.9406564584124654e-324);
    w.field(1e-310);
    w.end_row();
    w.close();
  }
  const CsvTable t = ReadCsv(path);
  EXPECT_DOUBLE_EQ(t.number(0, 1), 1e-310);
  EXPECT_GT(t.number(0, 0), 0.0);
  EXPECT_LT(t.number(0, 0), DBL_MIN);
  WriteText(path, "a\n1e999\n");
  EXPECT_EQ(ErrorOf([&] { ReadCsv(path).number(0, 0); }).line(), 2);
  fs::remove_all(dir);
}

TEST(CsvReader, DuplicateColumnAndDirectoryAreInputErrors) {
  const std::string dir = ScratchDir("csv_dup");
  WriteText(dir + "/d.csv", "t,x,t\n1,2,3\n");
  const InputError dup = ErrorOf([&] { ReadCsv(dir + "/d.csv"); });
  EXPECT_EQ(dup.key(), "t");
  EXPECT_EQ(dup.line(), 1);
  EXPECT_NE(std::string(ErrorOf([&] { ReadCsv(dir); }).what()).find("is a directory"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(JsonReader, NumberOverflowAndDirectoryAreInputErrors) {
  const std::string dir = ScratchDir("json_overflow");
  WriteText(dir + "/o.json", "{\n  \"a\": 1e400\n}\n");
  const std::string what = ErrorOf([&] { ReadJson(dir + "/o.json"); }).what();
  EXPECT_NE(what.find("o.json"), std::string::npos) << what;
  EXPECT_NE(what.find("1e400"), std::string::npos) << what;
  WriteText(dir + "/s.json", "{\n  \"a\": [1,\n 2,,]\n}\n");
  EXPECT_EQ(ErrorOf([&] { ReadJson(dir + "/s.json"); }).line(), 3);
  EXPECT_NE(std::string(ErrorOf([&] { ReadJson(dir); }).what()).find("is a directory"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(JsonWriter, InvalidUtf8FromAFileNameIsReplacedNotFatal) {
  const std::string dir = ScratchDir("json_utf8");
  const std::string path = dir + "/r.json";
  WriteJson(path, nlohmann::json{{"scenario", std::string("walk\xff\xfe")}});
  const nlohmann::json back = ReadJson(path);
  EXPECT_EQ(back["scenario"].get<std::string>().rfind("walk", 0), 0u);
  fs::remove_all(dir);
}

TEST(ScenarioName, NeverNamesTheParentOrTheOutputFolderItself) {
  // The name is the default --out (output/<name>): "..", "." or "" would replace
  // output/ itself or its parent.
  for (const char* file : {"/srv/...toml", "/srv/..toml", "/srv/.toml", "dir/"}) {
    const Scenario s = ParseScenario("[walk]\nsteps = 2\n", file);
    EXPECT_NE(s.name, "..") << file;
    EXPECT_NE(s.name, ".") << file;
    EXPECT_FALSE(s.name.empty()) << file;
  }
}

class StagedOut : public ::testing::Test {
 protected:
  void SetUp() override { root_ = ScratchDir("staged"); }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(StagedOut, RefusesToReplaceADirectoryStonewalkDidNotWrite) {
  const fs::path mine = root_ / "thesis";
  fs::create_directories(mine / "chapter1");
  WriteText(mine / "notes.txt", "a year of work");
  const InputError e = ErrorOf([&] { StagedDirectory staged(mine.string()); });
  EXPECT_EQ(e.key(), "--out");
  EXPECT_EQ(Slurp(mine / "notes.txt"), "a year of work");
  EXPECT_EQ(Entries(root_.string()), std::vector<std::string>{"thesis"});
}

TEST_F(StagedOut, RefusesTheWorkingDirectoryAndItsAncestors) {
  const fs::path cwd = fs::current_path();
  fs::create_directories(root_ / "work");
  WriteText(root_ / "work" / "run.json", "{}");  // even one that looks like a run
  fs::current_path(root_ / "work");
  for (const char* out : {".", "./", "..", "../work"}) {
    EXPECT_EQ(ErrorOf([&] { StagedDirectory staged(out); }).key(), "--out") << out;
  }
  fs::current_path(cwd);
  EXPECT_EQ(ErrorOf([&] { StagedDirectory staged("/"); }).key(), "--out");
  EXPECT_EQ(Entries(root_.string()), std::vector<std::string>{"work"});
}

TEST_F(StagedOut, ReplacesItsOwnOutputAndMarksIt) {
  const fs::path out = root_ / "run";
  for (const char* content : {"first", "second"}) {
    StagedDirectory staged(out.string());
    WriteText(fs::path(staged.path()) / "run.json", content);
    staged.Commit();
  }
  EXPECT_EQ(Slurp(out / "run.json"), "second");
  EXPECT_TRUE(fs::exists(out / ".stonewalk"));
  EXPECT_EQ(Entries(root_.string()), std::vector<std::string>{"run"});
  // An empty directory (made by the user for the run) may be filled.
  fs::create_directories(root_ / "empty");
  StagedDirectory staged((root_ / "empty").string());
  staged.Commit();
  EXPECT_TRUE(fs::exists(root_ / "empty" / ".stonewalk"));
}

TEST_F(StagedOut, RemovesStagingOfDeadProcessesButNotOfLiveOnes) {
  const fs::path out = root_ / "run";
  // pid 1 (init) is alive; a pid above the kernel's limit (2^22) never is.
  fs::create_directories(root_ / "run.partial-1");
  fs::create_directories(root_ / "run.partial-99999999");
  fs::create_directories(root_ / "run.partial-notapid");
  {
    StagedDirectory staged(out.string());
    staged.Commit();
  }
  EXPECT_EQ(Entries(root_.string()),
            (std::vector<std::string>{"run", "run.partial-1", "run.partial-notapid"}));
}

}  // namespace
}  // namespace stonewalk
