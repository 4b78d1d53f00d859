// Writes trace.csv (one row per control tick, docs/method.md §7 columns), timing.csv (the
// measured QP solve time of each tick) and steps.csv (one row per simulated touchdown).
// Measured times differ from run to run, so trace.csv keeps its qp_us column but
// writes nan there: trace.csv is then byte-identical for the same scenario and seed,
// and the times live in timing.csv (t, qp_status, qp_us, tick_us) beside it.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "core/csv.h"
#include "sim/walk_types.h"

namespace stonewalk {

std::vector<std::string> TraceColumns(int nq, int nv, int nu);

class TraceWriter {
 public:
  TraceWriter(const std::string& trace_path, const std::string& timing_path, const mjModel* m);
  void Write(const mjData* d, const StepContext& context, const TickRecord& record);
  void Close() {
    csv_.close();
    timing_.close();
  }

 private:
  const mjModel* m_;
  CsvWriter csv_;
  CsvWriter timing_;
};

// One simulated touchdown as written to steps.csv.
struct TouchdownRow {
  int step = 0;
  Foot foot = Foot::kLeft;
  double t = 0.0;
  double target_length = 0.0, target_width = 0.0;  // the course's (ld_k, wd_k) [m]
  double length = 0.0, width = 0.0;  // achieved, from the actual stance sole [m]
  double length_error = 0.0;         // sole x minus target x [m]
  double width_error = 0.0;          // sole y minus target y [m]
  bool within_tolerance = false;     // both errors inside ±tolerance
  bool on_stone = false;             // the whole sole rests on the target stone
};

const std::vector<std::string>& StepColumns();

void WriteSteps(const std::string& path, const std::vector<TouchdownRow>& rows);

}  // namespace stonewalk
