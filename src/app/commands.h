// The stonewalk commands. Each returns the process exit status (docs/method.md §7):
// 0 walked the whole course, 1 the run finished but fell, missed a stone or timed
// out (outputs written), 2 bad input (nothing written), 3 internal error.
#pragma once

#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "sim/run_loop.h"

namespace stonewalk {

struct RunCommandOptions {
  std::string scenario;               // built-in name or TOML path
  std::optional<std::uint64_t> seed;  // overrides [terrain] seed
  std::optional<int> steps;           // overrides [walk] steps
  std::string out;                    // run directory (default output/<scenario>)
  bool video = true;
  bool report = true;
  // Render video.mp4 and strip.png on a second thread while the simulation runs
  // (false: from the files afterwards; the bytes are the same).
  bool render_beside = true;
  // When set, held while this run renders video.mp4 and strip.png (with render_beside,
  // from before the simulation): runs sharing it render one video at a time.
  std::mutex* video_turn = nullptr;
  // No progress or phase lines on stderr and no result line on stdout (a suite reports
  // its runs itself).
  bool quiet = false;
  // When set, changes the loaded scenario (after --seed and --steps) before it runs, e.g.
  // a push or a mismatch `stonewalk robustness` tries; its values are not checked again.
  std::function<void(Scenario*)> adjust;
};

// How one of RunAll's runs ended: RunCommand's exit status (3 with the message of an
// error it threw, 130 when interrupted) and its wall time.
struct RunResult {
  int status = 0;
  std::string error;
  double wall_s = 0.0;
};

// The controller `run` and `demo` use: the CLF-ECBF-QP walking controller with its
// start sequence (sim/walking_controller.h).
ControllerFactory DefaultController(const Scenario& scenario);

int RunCommand(const RunCommandOptions& options);

// --seed as a whole decimal number from 0 to 2^63 − 1; else InputError naming --seed.
std::uint64_t ParseSeed(const std::string& text);
int DemoCommand(const std::string& out_dir);

// Runs every run with `jobs` worker threads taking them in order, one video at a time
// (the runs share one video turn). on_done, when set, is called from the worker that
// finished run i, as soon as it has (calls may overlap).
std::vector<RunResult> RunAll(std::vector<RunCommandOptions> runs, unsigned jobs,
                              const std::function<void(size_t, const RunResult&)>& on_done = {});

}  // namespace stonewalk
