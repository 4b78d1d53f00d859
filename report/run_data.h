// Everything the report needs from a run directory, read and validated in one pass.
// The report reads only what the run wrote (trace.csv, steps.csv, stones.json,
// run.json), so it can be rebuilt from an old run without simulating again. Any
// missing file, malformed row or missing key throws InputError naming the file, the
// line and the column or key, before anything is written.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "report/figures.h"

namespace stonewalk {

// One row of steps.csv (one touchdown). Lengths in metres, time in seconds.
struct StepRecord {
  int step = 0;
  std::string foot;  // "left" or "right"
  double time = 0;
  double target_length = 0;
  double target_width = 0;
  double length = 0;
  double width = 0;
  double length_error = 0;
  double width_error = 0;
  bool within_tolerance = false;
  bool on_stone = false;
};

// The part of run.json the report shows.
struct RunInfo {
  std::string scenario;  // run.json "scenario", else the run directory's name
  std::string status;    // run.json "status"
  std::int64_t seed = 0;
  int planned_steps = 0;  // number of stones in stones.json
  // run.json "counts"."falls" or "falls" when the run wrote it; -1 otherwise.
  int falls_reported = -1;
  // run.json "failure"."reason" (why the run stopped early); empty when it did not.
  std::string failure_reason;
  // run.json "timings": wall time per phase, seconds, in file order.
  std::vector<std::pair<std::string, double>> wall_times_s;
};

struct RunData {
  std::string run_dir;
  RunInfo info;
  FigureData figures;
  std::vector<StepRecord> steps;
  std::vector<std::string> qp_status;  // per control tick
};

// Reads and validates trace.csv, steps.csv, stones.json and run.json of `run_dir`.
RunData ReadRunData(const std::string& run_dir);

}  // namespace stonewalk
