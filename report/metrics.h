// The numbers of one run, computed only from the files it wrote: completion and
// falls, foot-placement error against the ±tolerance windows (paper eq. 37), barrier
// minima (h >= 0 is the paper's claim), QP failures and solve times, wall times.
#pragma once

#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "report/run_data.h"

namespace stonewalk {

struct RunMetrics {
  std::string scenario;
  std::string status;
  std::int64_t seed = 0;
  int planned_steps = 0;  // stones in stones.json
  int steps = 0;          // touchdowns in steps.csv
  int missed_stones = 0;  // touchdowns with on_stone = 0
  // 1 when run.json's status is "fell" (a fall ends the run), else 0.
  int falls = 0;
  std::string failure_reason;  // run.json "failure"."reason", empty if none
  // Placement errors |achieved - target|, m; NaN without touchdowns.
  double length_error_max = 0;
  double length_error_mean = 0;
  double width_error_max = 0;
  double width_error_mean = 0;
  double within_tolerance_fraction = 0;  // NaN without touchdowns
  // Ranges of the targets the course asked for, m (from steps.csv).
  double target_length_min = 0;
  double target_length_max = 0;
  double target_width_min = 0;
  double target_width_max = 0;
  std::array<double, 4> barrier_min{};  // min over the trace of h1..h4, m
  int ticks = 0;                        // rows of trace.csv
  int qp_solves = 0;                    // ticks with qp_status != none
  int qp_failures = 0;                  // ticks whose QP did not solve (not ok, not none)
  std::map<std::string, int> qp_status_counts;
  // qp_us over the ticks that solved a QP, microseconds.
  double qp_us_median = 0;
  double qp_us_p99 = 0;
  double qp_us_max = 0;
  std::vector<std::pair<std::string, double>> wall_times_s;  // run.json "timings"

  // True when the trace holds barrier values at all (a joint-hold controller writes
  // none), and when every barrier stayed >= 0 over the whole trace (docs/method.md §1).
  bool barriers_computed() const;
  bool barriers_satisfied() const;
};

RunMetrics ComputeMetrics(const RunData& run);

}  // namespace stonewalk
