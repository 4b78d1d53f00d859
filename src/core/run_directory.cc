#include "core/run_directory.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "core/error.h"

namespace stonewalk {
namespace fs = std::filesystem;
namespace {

// Written into every committed directory: the next run may replace it.
constexpr const char* kMarker = ".stonewalk";

bool IsEmptyDirectory(const fs::path& dir) {
  std::error_code ec;
  return fs::is_empty(dir, ec) && !ec;
}

// Figures or snapshots written before directories carried the marker.
bool HoldsOnlyImages(const fs::path& dir) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path ext = it->path().extension();
    if (!it->is_regular_file(ec) || (ext != ".png" && ext != ".svg")) return false;
  }
  return !ec;
}

// An existing directory at --out may be replaced only when stonewalk wrote it; a
// typo such as "--out ." or "--out ~" must not delete the user's files.
bool MayReplace(const fs::path& dir) {
  std::error_code ec;
  return IsEmptyDirectory(dir) || fs::exists(dir / kMarker, ec) ||
         fs::is_regular_file(dir / "run.json", ec) || HoldsOnlyImages(dir);
}

// True when `dir` is the working directory or one of its ancestors.
bool ContainsWorkingDirectory(const fs::path& dir) {
  std::error_code ec;
  const fs::path cwd = fs::weakly_canonical(fs::current_path(ec), ec);
  const fs::path target = fs::weakly_canonical(dir, ec);
  if (ec) return false;
  auto c = cwd.begin();
  for (auto t = target.begin(); t != target.end(); ++t, ++c) {
    if (c == cwd.end() || *t != *c) return false;
  }
  return true;
}

// Removes "<final>.partial-<pid>" left by a process that no longer exists (killed
// with SIGKILL or by a power loss), never one whose process still runs.
void RemoveStaleStaging(const fs::path& target) {
  const std::string prefix = target.filename().string() + ".partial-";
  std::error_code ec;
  for (fs::directory_iterator it(target.parent_path(), ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos ||
        digits.size() > 9) {
      continue;
    }
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid != getpid() && kill(pid, 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      fs::remove_all(it->path(), ignored);
    }
  }
}

}  // namespace

StagedDirectory::StagedDirectory(const std::string& final_path) {
  fs::path target = fs::absolute(fs::path(final_path)).lexically_normal();
  if (target.has_filename() == false) target = target.parent_path();
  final_ = target.string();
  const fs::path parent = target.parent_path();
  std::error_code ec;
  if (target == target.root_path() || ContainsWorkingDirectory(target)) {
    throw InputError(final_path, 0, "--out",
                     "is the working directory or contains it; choose a new directory");
  }
  if (!fs::is_directory(parent, ec)) {
    throw InputError(final_path, 0, "--out", "parent directory does not exist");
  }
  if (fs::exists(target, ec) && !fs::is_directory(target, ec)) {
    throw InputError(final_path, 0, "--out", "exists and is not a directory");
  }
  if (fs::is_directory(target, ec) && !MayReplace(target)) {
    throw InputError(final_path, 0, "--out",
                     "exists and was not written by stonewalk; remove it or choose another");
  }
  if (access(parent.c_str(), W_OK) != 0) {
    throw InputError(final_path, 0, "--out", "parent directory is not writable");
  }
  RemoveStaleStaging(target);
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
  {
    std::ofstream marker(fs::path(staging_) / kMarker, std::ios::binary);
    marker << "written by stonewalk; the next run with this --out replaces it\n";
    if (!marker) throw std::runtime_error("cannot write " + staging_ + "/" + kMarker);
  }
  // Swap the new directory and the old one in one step, so there is no moment at
  // which neither exists; the old one then sits at the staging path and is removed.
  if (renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) == 0) {
    committed_ = true;
    std::error_code ec;
    fs::remove_all(staging_, ec);
    return;
  }
  // No old directory (ENOENT), or a file system without RENAME_EXCHANGE.
  const std::string old = final_ + ".old-" + std::to_string(getpid());
  std::error_code ec;
  const bool had_old = fs::exists(final_, ec);
  if (had_old) fs::rename(final_, old);
  if (rename(staging_.c_str(), final_.c_str()) != 0) {
    const int error = errno;
    if (had_old) fs::rename(old, final_, ec);  // put the earlier directory back
    throw std::runtime_error("cannot rename " + staging_ + " to " + final_ + ": " +
                             std::strerror(error));
  }
  committed_ = true;
  if (had_old) fs::remove_all(old, ec);
}

}  // namespace stonewalk
