// Shell commands for the command-line tests (suite, media): run one through /bin/sh,
// with its stdout and stderr captured in files under the temp directory, and the
// stonewalk binary the build names (STONEWALK_BIN).
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "support/scratch.h"

namespace stonewalk::test {

struct Command {
  int status = -1;  // exit status; -1 if it did not exit normally
  std::string out;
  std::string err;
};

// A path under the temp directory unique to this process and `name`.
inline std::filesystem::path Scratch(const std::string& name) { return ScratchPath("cli-" + name); }

inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

inline Command Shell(const std::string& command) {
  const std::filesystem::path out = Scratch("stdout.txt"), err = Scratch("stderr.txt");
  const int raw = std::system((command + " >" + out.string() + " 2>" + err.string()).c_str());
  Command c;
  c.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  c.out = ReadText(out);
  c.err = ReadText(err);
  return c;
}

inline std::string StonewalkBin() {
  const char* bin = std::getenv("STONEWALK_BIN");
  return bin ? bin : "stonewalk";
}

inline Command Stonewalk(const std::string& args) { return Shell(StonewalkBin() + " " + args); }

}  // namespace stonewalk::test
