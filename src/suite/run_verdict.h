// Whether a run passes: the one definition of the README's "passes" in code. A run
// passes when it completed, every touchdown is on its stone and within tolerance, no
// QP failed, and every barrier's minimum is at least -1 mm. A failing run gets the
// first of these it breaks, with the step and time it broke it at.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "run_files/run_json.h"
#include "run_files/steps_csv.h"

namespace stonewalk {

// A barrier minimum below this fails the run [m].
constexpr double kBarrierFloor = -1e-3;

struct RunVerdict {
  bool passed = false;
  std::string reason;       // empty when passed
  std::optional<int> step;  // the step the run failed at, when known
  std::optional<double> t;  // its simulated time [s], when known
};

// Judges a run from its run.json and steps.csv rows. `first_barrier_breach` is asked,
// only when a barrier minimum is below the floor, for the time it first was (NaN when
// unknown); the step follows from the touchdowns before it. Throws InputError naming
// run.json and the key when a field it needs is missing.
RunVerdict JudgeRun(const run_files::RunJson& run,
                    const std::vector<run_files::StepRow>& touchdowns,
                    const std::function<double()>& first_barrier_breach = {});

// JudgeRun on a run directory's run.json, steps.csv and (for a barrier breach) trace.csv.
// Throws InputError naming a missing or malformed file.
RunVerdict JudgeRunDirectory(const std::string& run_dir);

// The first tick of a run directory's trace.csv with a barrier below the floor [s], or NaN.
double FirstBarrierBreach(const std::string& run_dir);

}  // namespace stonewalk
