#include "harness.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "support/scratch.h"

namespace stonewalk::reliability {
namespace fs = std::filesystem;

std::string StonewalkBinary() {
  const char* bin = std::getenv("STONEWALK_BIN");
  EXPECT_NE(bin, nullptr) << "STONEWALK_BIN is not set";
  return bin ? bin : "stonewalk";
}

Child Spawn(const std::vector<std::string>& args, const std::string& cwd) {
  static int serial = 0;
  Child child;
  child.err_path =
      (fs::temp_directory_path() / ("stonewalk_reliab_err_" + std::to_string(getpid()) + "_" +
                                    std::to_string(serial++) + ".txt"))
          .string();
  const std::string bin = StonewalkBinary();
  std::vector<std::string> argv_storage = {bin};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int err = open(child.err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = open("/dev/null", O_WRONLY);
    if (err < 0 || null < 0 || dup2(null, STDOUT_FILENO) < 0 || dup2(err, STDERR_FILENO) < 0) {
      _exit(120);
    }
    if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(121);
    execv(bin.c_str(), argv.data());
    _exit(122);
  }
  EXPECT_GT(pid, 0) << "fork failed";
  child.pid = pid;
  return child;
}

Finished Wait(const Child& child, double idle_timeout_s) {
  const double timeout_s = idle_timeout_s * TimeScale();
  Finished result;
  const auto start = std::chrono::steady_clock::now();
  int raw = 0;
  while (true) {
    const pid_t done = waitpid(child.pid, &raw, WNOHANG);
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (done == child.pid) break;
    if (done < 0) {
      ADD_FAILURE() << "waitpid failed";
      return result;
    }
    if (result.seconds > timeout_s) {
      kill(child.pid, SIGKILL);
      waitpid(child.pid, &raw, 0);
      ADD_FAILURE() << "stonewalk did not finish within " << timeout_s << " s";
      return result;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (WIFEXITED(raw)) result.status = WEXITSTATUS(raw);
  if (WIFSIGNALED(raw)) result.signal = WTERMSIG(raw);
  std::ifstream in(child.err_path, std::ios::binary);
  result.err.assign(std::istreambuf_iterator<char>(in), {});
  std::error_code ec;
  fs::remove(child.err_path, ec);
  return result;
}

bool WaitUntil(const std::function<bool()>& done, double idle_timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration<double>(idle_timeout_s * TimeScale());
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

Finished RunStonewalk(const std::vector<std::string>& args, double timeout_s,
                      const std::string& cwd) {
  return Wait(Spawn(args, cwd), timeout_s);
}

std::string HashFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::uint64_t h = 1469598103934665603ULL;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      h = (h ^ static_cast<unsigned char>(buffer[i])) * 1099511628211ULL;
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

std::vector<std::string> Fingerprint(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    std::string line = fs::relative(entry.path(), dir).generic_string();
    if (entry.is_regular_file()) {
      line += " " + std::to_string(entry.file_size()) + " " + HashFile(entry.path().string());
    }
    out.push_back(line);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string ScratchDir(const std::string& name) {
  return test::FreshScratchDir("reliability-" + name).string();
}

std::vector<std::string> Entries(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

int CountLines(const std::string& text) {
  int n = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  if (!text.empty() && text.back() != '\n') ++n;
  return n;
}

}  // namespace stonewalk::reliability
