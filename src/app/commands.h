// The stonewalk commands. Each returns the process exit status (docs/method.md §7):
// 0 walked the whole course, 1 the run finished but fell, missed a stone or timed
// out (outputs written), 2 bad input (nothing written), 3 internal error.
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

#include "core/scenario.h"
#include "sim/run_loop.h"

namespace stonewalk {

struct RunCommandOptions {
  std::string scenario;                // built-in name or TOML path
  std::optional<std::uint64_t> seed;   // overrides [terrain] seed
  std::optional<int> steps;            // overrides [walk] steps
  std::string out;                     // run directory (default output/<scenario>)
  bool video = true;
  bool report = true;
  // Render video.mp4 and strip.png on a second thread while the simulation runs
  // (false: from the files afterwards; the bytes are the same).
  bool render_beside = true;
  // When set, held while this run renders video.mp4 and strip.png (with render_beside,
  // from before the simulation): runs sharing it render one video at a time.
  std::mutex* video_turn = nullptr;
};

// The controller `run` and `demo` use: the CLF-ECBF-QP walking controller with its
// start sequence (sim/walking_controller.h).
ControllerFactory DefaultController(const Scenario& scenario);

int RunCommand(const RunCommandOptions& options);
int DemoCommand(const std::string& out_dir);

}  // namespace stonewalk
