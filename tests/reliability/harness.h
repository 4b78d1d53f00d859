// Helpers for the reliability tests: run the real stonewalk binary as a child
// process (no shell, so corpus file names and bytes reach it unchanged), and take a
// byte-exact fingerprint of a directory tree.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "support/time_scale.h"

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
  int status = -1;     // exit status, or -1 when the child did not exit normally
  int signal = 0;      // the signal that killed it, if any
  std::string err;     // its stderr
  double seconds = 0;  // from the call of Wait to the child's end
};

// Waits for the child; kills it (SIGKILL) after `timeout_s` times TimeScale() and
// reports status -1. `timeout_s` is the bound on an idle machine.
Finished Wait(const Child& child, double timeout_s);

// Polls `done` every 5 ms until it holds or `idle_timeout_s` times TimeScale() have
// passed; returns its last value.
bool WaitUntil(const std::function<bool()>& done, double idle_timeout_s);

// Spawn and Wait.
Finished RunStonewalk(const std::vector<std::string>& args, double timeout_s = 120,
                      const std::string& cwd = "");

// Every entry under `dir`, sorted, with each regular file's size and a 64-bit
// FNV-1a hash of its bytes: equal fingerprints mean byte-identical trees.
std::vector<std::string> Fingerprint(const std::string& dir);

// FNV-1a (64 bit) of a file's bytes, as 16 hex digits.
std::string HashFile(const std::string& path);

// A fresh, empty scratch directory under the system's temporary directory, unique to
// this process (test::FreshScratchDir).
std::string ScratchDir(const std::string& name);

// Names in `dir` (not recursive), sorted.
std::vector<std::string> Entries(const std::string& dir);

// Lines of `text` (a last line without '\n' counts).
int CountLines(const std::string& text);

// test::TimeScale() (support/time_scale.h): the factor wall-clock bounds are multiplied by.
inline double TimeScale() { return test::TimeScale(); }

}  // namespace stonewalk::reliability
