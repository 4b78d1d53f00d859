// Whether a run passes: the one definition of the README's "passes" in code. A run
// passes when it completed, every touchdown is on its stone and within tolerance, no
// QP failed, and every barrier's minimum is at least -1 mm. A failing run gets the
// first of these it breaks, with the step and time it broke it at.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace stonewalk {

// A barrier minimum below this fails the run [m].
constexpr double kBarrierFloor = -1e-3;

// One row of steps.csv, as far as the verdict needs it.
struct TouchdownCheck {
  int step = 0;
  double t = 0.0;
  bool on_stone = false;
  bool within_tolerance = false;
};

struct RunVerdict {
  bool passed = false;
  std::string reason;       // empty when passed
  std::optional<int> step;  // the step the run failed at, when known
  std::optional<double> t;  // its simulated time [s], when known
};

// Judges a run from its run.json and steps.csv rows. `first_barrier_breach` is asked,
// only when a barrier minimum is below the floor, for the time it first was (NaN when
// unknown); the step follows from the touchdowns before it.
RunVerdict JudgeRun(const nlohmann::json& run, const std::vector<TouchdownCheck>& touchdowns,
                    const std::function<double()>& first_barrier_breach = {});

// JudgeRun on a run directory's run.json, steps.csv and (for a barrier breach) trace.csv.
// Throws InputError naming a missing or malformed file.
RunVerdict JudgeRunDirectory(const std::string& run_dir);

// The touchdown rows of a run directory's steps.csv.
std::vector<TouchdownCheck> ReadTouchdownChecks(const std::string& steps_csv);

}  // namespace stonewalk
