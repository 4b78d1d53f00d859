// A run directory written by the test itself, with known values, so the report's
// numbers and figures can be checked against the trace they came from. The files are
// written by the run's own writers (run_files/: trace.csv, timing.csv, steps.csv,
// stones.json, run.json).
#pragma once

#include <array>
#include <string>
#include <vector>

namespace stonewalk::testing {

struct SyntheticRun {
  std::string dir;
  int ticks = 0;
  double dt = 0;                        // s between trace rows
  std::array<double, 4> h_min{};        // min of h1..h4 over the trace, m
  std::array<double, 4> h_min_time{};   // where each minimum occurs, s
  std::vector<double> touchdown_times;  // s
  std::vector<double> length_errors;    // m, per touchdown
  std::vector<double> width_errors;     // m, per touchdown
  std::vector<double> qp_us;            // per tick that solved a QP (timing.csv)
  int qp_failures = 0;                  // ticks with qp_status infeasible
  double torque_norm_max = 0;           // max over ticks of ||ctrl||, N m
  double simulate_wall_s = 0;
  int seed = 0;
};

// Writes a four-step run with smooth known signals into `dir` (created; must not
// exist), run.json naming `scenario`. The barriers dip to known minima between
// touchdowns.
SyntheticRun WriteSyntheticRun(const std::string& dir, const std::string& scenario = "synthetic");

// A run as the joint-hold controller writes it: no touchdowns, every barrier and
// CLF column NaN (or empty when `empty_fields`), qp_status "none".
void WriteStandingRun(const std::string& dir, bool empty_fields);

}  // namespace stonewalk::testing
