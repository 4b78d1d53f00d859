// Everything the report needs from a run directory, read (through run_files/) and
// validated in one pass. The report reads only what the run wrote (trace.csv, steps.csv,
// stones.json, run.json, timing.csv when there), so it can be rebuilt from an old run
// without simulating again. Any missing file, malformed row or missing key throws
// InputError naming the file, the line and the column or key, before anything is written.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "report/figures.h"
#include "run_files/steps_csv.h"

namespace stonewalk {

// The part of run.json the report shows.
struct RunInfo {
  std::string scenario;  // run.json "scenario"
  std::string status;    // run.json "status" (completed, fell, missed_stone, timeout)
  std::int64_t seed = 0;
  int planned_steps = 0;  // number of stones in stones.json
  // run.json "failure"."reason" (why the run stopped early); empty when it did not.
  std::string failure_reason;
  // run.json "timings": wall time per phase, seconds, in file order.
  std::vector<std::pair<std::string, double>> wall_times_s;
};

struct RunData {
  std::string run_dir;
  RunInfo info;
  FigureData figures;
  std::vector<run_files::StepRow> steps;
  std::vector<std::string> qp_status;  // per control tick
};

// Reads and validates trace.csv, steps.csv, stones.json and run.json of `run_dir`.
RunData ReadRunData(const std::string& run_dir);

}  // namespace stonewalk
