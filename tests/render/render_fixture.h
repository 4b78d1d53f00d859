// A synthetic run directory for the render tests, the benchmark and the golden
// images: the real scene composition (robot MJCF + a seeded stepping-stone course,
// exactly as `stonewalk run` writes scene.xml and stones.json) with a kinematic trace
// instead of a simulation, so the pictures do not change when the controller does.
// The robot holds its `stand` pose, glides forward at a constant speed and lifts the
// swing leg (hip, knee, ankle pitch on a half sine) in each single-support phase;
// steps.csv lists a touchdown at the end of each phase.
#pragma once

#include <cstdint>
#include <string>

namespace stonewalk::testing {

struct FixtureSpec {
  // Seed of the course (case3's ranges of step length and width).
  std::uint64_t seed = 1;
  // Stones in the course.
  int steps = 6;
  // Trace length and row spacing, s.
  double duration = 2.0;
  double row_interval = 0.005;
  // Forward glide speed of the root, m/s.
  double speed = 0.3;
  // Length of each single-support phase, s; a touchdown ends every phase that
  // finishes inside the trace.
  double phase = 0.5;
  // Written into run.json's "render" object.
  int width = 1280;
  int height = 720;
  double fps = 30.0;
};

// Writes scene.xml, stones.json, trace.csv, steps.csv and run.json into dir (created);
// returns the number of touchdowns written.
int WriteFixtureRun(const std::string& dir, const FixtureSpec& spec = {});

// tests/golden/snapshots in the source tree: the goldens of WriteFixtureRun({}) at
// 320 x 180 (regenerate them with tests/golden/README.md).
std::string GoldenSnapshotDir();

}  // namespace stonewalk::testing
