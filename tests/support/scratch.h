// Scratch paths of the tests under the system's temporary directory, unique to the test
// process: two build trees running ctest at once, or one test binary run twice, never
// write or delete each other's files.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace stonewalk::test {

// <temp>/stonewalk-<pid>-<name> (the name last, so a file keeps its extension); nothing
// is created.
inline std::filesystem::path ScratchPath(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("stonewalk-" + std::to_string(static_cast<long>(getpid())) + "-" + name);
}

// ScratchPath(name) as a new, empty directory.
inline std::filesystem::path FreshScratchDir(const std::string& name) {
  const std::filesystem::path dir = ScratchPath(name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace stonewalk::test
