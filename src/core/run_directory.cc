#include "core/run_directory.h"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "core/error.h"

namespace stonewalk {
namespace fs = std::filesystem;

StagedDirectory::StagedDirectory(const std::string& final_path) {
  fs::path target = fs::absolute(fs::path(final_path)).lexically_normal();
  if (target.has_filename() == false) target = target.parent_path();
  final_ = target.string();
  const fs::path parent = target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) {
    throw InputError(final_path, 0, "--out", "parent directory does not exist");
  }
  if (fs::exists(target, ec) && !fs::is_directory(target, ec)) {
    throw InputError(final_path, 0, "--out", "exists and is not a directory");
  }
  if (access(parent.c_str(), W_OK) != 0) {
    throw InputError(final_path, 0, "--out", "parent directory is not writable");
  }
  staging_ = final_ + ".partial-" + std::to_string(getpid());
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec)) {
    throw InputError(final_path, 0, "--out", "cannot create directory: " + ec.message());
  }
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

void StagedDirectory::Commit() {
  const std::string old = final_ + ".old-" + std::to_string(getpid());
  std::error_code ec;
  const bool had_old = fs::exists(final_, ec);
  if (had_old) fs::rename(final_, old);
  fs::rename(staging_, final_);
  committed_ = true;
  if (had_old) fs::remove_all(old, ec);
}

}  // namespace stonewalk
