// The controllers compared course by course: a suite's scenarios.csv (one row per scenario,
// named "<course>-<controller>", e.g. "case2-library-nobarriers") read back and laid out as
// an HTML table with a row per controller and a column group per course. The demo index
// shows the shipped one, assets/eval/comparison_scenarios.csv: `stonewalk suite
// assets/eval/comparison.toml` on the held-out seeds.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace stonewalk {

// One row of scenarios.csv; NaN where the suite wrote no value (no barrier active).
struct ScenarioTotalsRow {
  std::string course;      // the scenario name up to its first '-'
  std::string controller;  // the rest ("planned", "library-nobarriers", ...)
  int runs = 0, passed = 0;
  long touchdowns = 0, within_tolerance = 0;
  double barrier_min = 0.0;              // [m]
  double barrier_active_fraction = 0.0;  // of the single-support ticks
  double mean_torque_norm = 0.0;         // [N·m]
  double cost_of_transport = 0.0;
  std::int64_t seed_first = 0, seed_last = 0;
};

// Reads a scenarios.csv; throws InputError naming the file, line and column of a missing
// column, a value that is not a number, or a scenario name without a '-'.
std::vector<ScenarioTotalsRow> ReadScenarioTotals(const std::string& path);

// The table (a <table id="comparison"> with a caption naming the seeds): controllers in the
// order planned, gait, library, library-nobarriers, library-nofeedback, then any other in
// file order; courses in file order.
std::string ComparisonTableHtml(const std::vector<ScenarioTotalsRow>& rows);

// assets/eval/comparison_scenarios.csv in the source tree.
std::string DefaultComparisonPath();

}  // namespace stonewalk
