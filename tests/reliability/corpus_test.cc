// Every malformed scenario in tests/corpus/scenario/ goes through the real binary:
// exit 2, one stderr line naming file:line:key (MANIFEST.tsv says which), no crash,
// nothing written at --out, and an earlier run directory there left byte-identical.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/scenario.h"
#include "harness.h"
#include "support/scratch.h"

namespace stonewalk::reliability {
namespace {
namespace fs = std::filesystem;

const fs::path kCorpus = fs::path(STONEWALK_SOURCE_DIR) / "tests" / "corpus" / "scenario";

struct Expectation {
  std::string file;
  int line = 0;
  std::string key;   // empty: a syntax error the message cannot tie to a key
  std::string what;  // a substring of the message after the key
};

std::vector<Expectation> ReadManifest() {
  std::ifstream in(kCorpus / "MANIFEST.tsv");
  std::vector<Expectation> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, '\t')) fields.push_back(field);
    if (fields.size() != 4) {
      ADD_FAILURE() << "bad manifest line: " << line;
      continue;
    }
    rows.push_back({fields[0], std::stoi(fields[1]), fields[2], fields[3]});
  }
  return rows;
}

// Checks one rejected input: status, the single message, and the untouched --out.
void ExpectRejected(const Finished& r, const std::string& named, const std::string& what,
                    const std::string& out, const std::vector<std::string>& before) {
  EXPECT_EQ(r.signal, 0) << "crashed with signal " << r.signal;
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("stonewalk: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(named), std::string::npos) << r.err << "\nlacks: " << named;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err << "\nlacks: " << what;
  EXPECT_EQ(Fingerprint(out), before) << "the earlier run at --out changed";
  EXPECT_EQ(Entries(fs::path(out).parent_path().string()), std::vector<std::string>{"earlier"})
      << "something was written beside --out";
}

class Corpus : public ::testing::Test {
 protected:
  // One real (short) run, the "earlier" directory every bad input must leave alone.
  static void SetUpTestSuite() {
    root_ = ScratchDir("corpus");
    earlier_ = (fs::path(root_) / "earlier").string();
    const Finished r = RunStonewalk(
        {"run", "flat", "--steps", "1", "--no-video", "--no-report", "--out", earlier_});
    ASSERT_TRUE(r.status == 0 || r.status == 1) << r.err;
    before_ = Fingerprint(earlier_);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static std::string root_, earlier_;
  static std::vector<std::string> before_;
};
std::string Corpus::root_, Corpus::earlier_;
std::vector<std::string> Corpus::before_;

// "path:line: key" as the message starts (or "path:line: what" without a key).
std::string Named(const Expectation& e) {
  return (kCorpus / e.file).string() + ":" + std::to_string(e.line) + ": " +
         (e.key.empty() ? e.what : e.key);
}

// Every file through the parser the binary uses, checking the error's fields.
TEST(CorpusParser, EveryMalformedScenarioIsAnInputErrorNamingFileLineKey) {
  const std::vector<Expectation> rows = ReadManifest();
  EXPECT_GE(rows.size(), 50u);
  // Every corpus file is listed, and every listed file exists.
  size_t files = 0;
  for (const auto& entry : fs::directory_iterator(kCorpus)) {
    files += entry.path().extension() == ".toml";
  }
  EXPECT_EQ(files, rows.size());
  for (const Expectation& e : rows) {
    SCOPED_TRACE(e.file);
    const std::string path = (kCorpus / e.file).string();
    ASSERT_TRUE(fs::is_regular_file(path));
    try {
      LoadScenario(path);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& error) {
      const std::string what = error.what();
      EXPECT_EQ(error.file(), path);
      EXPECT_EQ(error.line(), e.line) << what;
      EXPECT_EQ(what.rfind(Named(e), 0), 0u) << what;
      EXPECT_NE(what.find(e.what), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

// The same files through the real binary. Each start of stonewalk costs about
// 0.6 s of CPU (it links some 270 shared libraries), so by default every fourth file
// goes through it, covering each kind of fault; STONEWALK_CORPUS_ALL=1 sends all.
TEST_F(Corpus, MalformedScenariosThroughTheBinaryWriteNothing) {
  ASSERT_FALSE(before_.empty());
  const std::vector<Expectation> rows = ReadManifest();
  const bool all = std::getenv("STONEWALK_CORPUS_ALL") != nullptr;
  int sent = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (!all && i % 4 != 0) continue;
    const Expectation& e = rows[i];
    SCOPED_TRACE(e.file);
    const Finished r = RunStonewalk(
        {"run", (kCorpus / e.file).string(), "--out", earlier_, "--no-video", "--no-report"}, 30);
    ExpectRejected(r, Named(e), e.what, earlier_, before_);
    ++sent;
  }
  std::printf("%d corpus files through %s\n", sent, StonewalkBinary().c_str());
  EXPECT_GE(sent, all ? 50 : 24);
}

TEST_F(Corpus, InputsThatAreNotScenarioFiles) {
  const std::string big = test::ScratchPath("reliability-big.toml").string();
  {
    std::ofstream f(big, std::ios::binary);
    const std::string comment = "# " + std::string(1000, 'x') + "\n";
    for (int i = 0; i < 1100; ++i) f << comment;  // 1.1 MB of valid TOML comments
  }
  struct Case {
    std::string scenario, named;
  };
  const Case cases[] = {
      {kCorpus.string() + "/", kCorpus.string() + "/: is a directory"},
      {"/nonexistent/walk.toml", "/nonexistent/walk.toml: cannot open"},
      {"/dev/null", "/dev/null:1: walk: empty scenario"},
      {"/dev/zero", "/dev/zero: larger than 1 MiB"},
      {big, big + ": larger than 1 MiB"},
      {"case7", "case7: unknown scenario"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.scenario);
    const Finished r =
        RunStonewalk({"run", c.scenario, "--out", earlier_, "--no-video", "--no-report"}, 30);
    ExpectRejected(r, c.named, "", earlier_, before_);
  }
  fs::remove(big);
  // Without an earlier run: no --out directory appears.
  const fs::path fresh = fs::path(root_) / "fresh";
  for (const char* file : {"binary_random.toml", "empty.toml", "unknown_key_with_newline.toml"}) {
    SCOPED_TRACE(file);
    const Finished r = RunStonewalk(
        {"run", (kCorpus / file).string(), "--out", fresh.string(), "--no-video", "--no-report"},
        30);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_EQ(Entries(root_), std::vector<std::string>{"earlier"});
  }
}

// Flags are input too: each bad one is exit 2 with one line naming it.
TEST_F(Corpus, BadFlagsAreRejected) {
  const std::vector<std::vector<std::string>> cases = {
      {"run", "flat", "--steps", "0"},
      {"run", "flat", "--steps", "-3"},
      {"run", "flat", "--steps", "99999999999"},
      {"run", "flat", "--steps", "nan"},
      {"run", "flat", "--seed", "-1", "--steps", "1"},
      {"run", "flat", "--seed", "1e3", "--steps", "1"},
      {"run", "flat", "--seed", "99999999999999999999999", "--steps", "1"},
  };
  for (std::vector<std::string> args : cases) {
    const std::string flag = args[2];
    SCOPED_TRACE(args[2] + " " + args[3]);
    for (const char* extra : {"--out", earlier_.c_str(), "--no-video", "--no-report"}) {
      args.push_back(extra);
    }
    const Finished r = RunStonewalk(args, 30);
    ExpectRejected(r, flag, "", earlier_, before_);
  }
}

}  // namespace
}  // namespace stonewalk::reliability
