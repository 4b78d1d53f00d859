#include "run_files/run_paths.h"

#include <filesystem>

namespace stonewalk::run_files {

std::string RunFilePath(const std::string& dir, const char* name) {
  return (std::filesystem::path(dir) / name).string();
}

}  // namespace stonewalk::run_files
