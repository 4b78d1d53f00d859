// Helpers for the reliability tests: run the real stonewalk binary as a child
// process (no shell, so corpus file names and bytes reach it unchanged), and take a
// byte-exact fingerprint of a directory tree.
#pragma once

#include <string>
#include <vector>

namespace stonewalk::reliability {

// $STONEWALK_BIN (set by stonewalk_test); fails the current test when unset.
std::string StonewalkBinary();

struct Child {
  int pid = -1;
  std::string err_path;  // the child's stderr goes here
};

// Starts `stonewalk args...` with stdout to /dev/null and stderr to a file; `cwd` is
// its working directory when not empty.
Child Spawn(const std::vector<std::string>& args, const std::string& cwd = "");

struct Finished {
  int status = -1;      // exit status, or -1 when the child did not exit normally
  int signal = 0;       // the signal that killed it, if any
  std::string err;      // its stderr
  double seconds = 0;   // from the call of Wait to the child's end
};

// Waits for the child; kills it (SIGKILL) after `timeout_s` and reports status -1.
Finished Wait(const Child& child, double timeout_s);

// Spawn and Wait.
Finished RunStonewalk(const std::vector<std::string>& args, double timeout_s = 120,
                      const std::string& cwd = "");

// Every entry under `dir`, sorted, with each regular file's size and a 64-bit
// FNV-1a hash of its bytes: equal fingerprints mean byte-identical trees.
std::vector<std::string> Fingerprint(const std::string& dir);

// FNV-1a (64 bit) of a file's bytes, as 16 hex digits.
std::string HashFile(const std::string& path);

// A fresh, empty scratch directory under the system's temporary directory.
std::string ScratchDir(const std::string& name);

// Names in `dir` (not recursive), sorted.
std::vector<std::string> Entries(const std::string& dir);

// Lines of `text` (a last line without '\n' counts).
int CountLines(const std::string& text);

// The factor wall-clock bounds are multiplied by: $STONEWALK_TEST_TIME_SCALE (1 when
// unset; .ci/sanitize.sh sets it, as sanitized code runs several times slower and
// LeakSanitizer scans the heap at exit) times the machine's one-minute load average per
// core when that exceeds 1 (a shared machine gives each process only that share).
double TimeScale();

}  // namespace stonewalk::reliability
