// The factor every wall-clock bound of the tests (a timeout, a wait, a sleep before a
// signal, a solver's time limit) is multiplied by, so that a slow or shared machine makes
// the tests wait longer instead of fail.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <thread>

namespace stonewalk::test {

// $STONEWALK_TEST_TIME_SCALE (1 when unset; .ci/sanitize.sh sets it, as sanitized code
// runs several times slower and LeakSanitizer scans the heap at exit) times the machine's
// one-minute load average per core when that exceeds 1 (a shared machine gives each
// process only that share).
inline double TimeScale() {
  const char* scale = std::getenv("STONEWALK_TEST_TIME_SCALE");
  const double factor = std::max(1.0, scale ? std::atof(scale) : 1.0);
  double load = 0.0;
  const unsigned cores = std::thread::hardware_concurrency();
  const double share = getloadavg(&load, 1) == 1 && cores > 0 ? load / cores : 1.0;
  return factor * std::max(1.0, share);
}

// "timeout N " to put before a shell command: N is `idle_seconds` times TimeScale(),
// rounded up to whole seconds.
inline std::string ShellTimeout(double idle_seconds) {
  return "timeout " + std::to_string(static_cast<long>(std::ceil(idle_seconds * TimeScale()))) +
         " ";
}

}  // namespace stonewalk::test
