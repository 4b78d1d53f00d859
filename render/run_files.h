// What the renderer reads from a run directory (through run_files/): the simulated MJCF
// (scene.xml), the joint trajectory (trace.csv qpos and barrier columns), the stones'
// foothold windows (stones.json) and the touchdowns (steps.csv); run.json is optional
// and gives the video's title (scenario, seed) and format (its "render" object).
// Nothing here simulates: a run can be rendered again long after it was made.
// Missing or malformed files throw InputError (core/error.h) naming the file.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "model/model.h"
#include "run_files/run_json.h"

namespace stonewalk {

struct StoneWindow {
  int index = 0;
  std::string foot;
  std::array<double, 2> target = {0.0, 0.0};
  double tolerance = 0.025;
  double top_z = 0.0;
  std::array<double, 3> center = {0.0, 0.0, 0.0};
  std::array<double, 3> half_size = {0.0, 0.0, 0.0};
};

struct Touchdown {
  int step = 0;
  std::string foot;
  double t = 0.0;
};

struct TraceSamples {
  int nq = 0;
  std::vector<double> t;
  // Row-major, t.size() x nq.
  std::vector<double> qpos;
  // "left" or "right" per row; "ds" or "ss" per row.
  std::vector<std::string> stance;
  std::vector<std::string> domain;
  // h1..h4 per row (NaN where a barrier is inactive: the file holds nan or nothing).
  std::vector<std::array<double, 4>> barriers;

  size_t rows() const { return t.size(); }
  const double* qpos_row(size_t row) const { return qpos.data() + row * static_cast<size_t>(nq); }
  // The last row with t <= time (the first row for earlier times).
  size_t RowAt(double time) const;
};

// The scenario's [render] settings as run.json records them.
using VideoFormat = run_files::VideoFormat;

struct RunFiles {
  std::string dir;
  ModelPtr model;
  TraceSamples trace;
  std::vector<StoneWindow> stones;
  std::vector<Touchdown> touchdowns;
  // "<scenario>  seed <seed>" from run.json, or the directory's name.
  std::string title;
  VideoFormat format;

  double start_time() const { return trace.t.front(); }
  double duration() const { return trace.t.back() - trace.t.front(); }
};

// Loads scene.xml with mj_loadXML (so relative includes resolve against the run
// directory), trace.csv, stones.json, steps.csv and, when present, run.json. The
// format must have a positive even size (H.264 needs it) and a positive fps.
RunFiles LoadRun(const std::string& run_dir);

// What a run directory holds before the simulation starts: scene.xml and stones.json
// (no trace, touchdowns, title or format yet).
RunFiles LoadRunSetup(const std::string& run_dir);

// The video title LoadRun makes from run.json: "<scenario>  seed <seed>".
std::string RunTitle(const std::string& scenario, long long seed);

}  // namespace stonewalk
