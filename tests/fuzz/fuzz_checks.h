// Properties every fuzz target checks on each input: a reader either accepts the
// bytes or throws one InputError whose message is a single line naming a line that
// exists in the input. Anything else (another exception, a sanitizer report, a
// violated property) aborts, which libFuzzer and the replay test report as a crash.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.h"

namespace stonewalk::fuzz {

[[noreturn]] inline void Fail(const char* property, const std::string& detail) {
  std::fprintf(stderr, "fuzz property violated: %s: %s\n", property, detail.c_str());
  std::abort();
}

inline void Require(bool ok, const char* property, const std::string& detail = "") {
  if (!ok) Fail(property, detail);
}

// Checks an InputError raised for `text` read as `file`.
inline void CheckInputError(const InputError& e, const std::string& text, const std::string& file) {
  const std::string what = e.what();
  Require(what.find('\n') == std::string::npos, "message is one line", what);
  Require(what.size() < 2000, "message is bounded", what);
  Require(e.file() == file, "message names the file", what);
  const int lines = 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  Require(e.line() >= 0 && e.line() <= lines, "line exists in the input", what);
}

}  // namespace stonewalk::fuzz
