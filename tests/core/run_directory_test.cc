#include "core/run_directory.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "support/scratch.h"

namespace stonewalk {
namespace {
namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(StagedDirectory, ReplacesOnlyOnCommit) {
  const fs::path root = test::FreshScratchDir("staged");
  fs::create_directories(root / "run");
  std::ofstream(root / "run" / "run.json") << "old";
  {
    StagedDirectory staged((root / "run").string());
    std::ofstream(fs::path(staged.path()) / "run.json") << "new-but-abandoned";
  }  // not committed: the old run stays, the staging dir is gone
  EXPECT_EQ(Slurp(root / "run" / "run.json"), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(root), fs::directory_iterator()), 1);
  {
    StagedDirectory staged((root / "run").string());
    std::ofstream(fs::path(staged.path()) / "run.json") << "new";
    staged.Commit();
  }
  EXPECT_EQ(Slurp(root / "run" / "run.json"), "new");
  EXPECT_EQ(std::distance(fs::directory_iterator(root), fs::directory_iterator()), 1);
}

TEST(StagedDirectory, MissingParentIsAnInputError) {
  EXPECT_THROW(StagedDirectory("/nonexistent/dir/run"), InputError);
}

}  // namespace
}  // namespace stonewalk
