// steps.csv: one row per simulated touchdown. Columns, defined here once for the writer
// (the run loop) and the readers: step, foot, t, target_length, target_width, length, width,
// length_error, width_error, within_tolerance, on_stone.
#pragma once

#include <string>
#include <vector>

#include "terrain/course.h"

namespace stonewalk::run_files {

const std::vector<std::string>& StepColumns();

// One touchdown.
struct StepRow {
  int step = 0;             // the step, and the index of its target stone
  Foot foot = Foot::kLeft;  // the foot that landed
  double t = 0.0;
  double target_length = 0.0, target_width = 0.0;  // the course's (ld_k, wd_k) [m]
  double length = 0.0, width = 0.0;                // achieved, from the actual stance sole [m]
  double length_error = 0.0;                       // sole x minus target x [m]
  double width_error = 0.0;                        // sole y minus target y [m]
  bool within_tolerance = false;                   // both errors inside ±tolerance
  bool on_stone = false;                           // the whole sole rests on the target stone
};

// Writes every row; throws when a write failed, naming the file.
void WriteStepsCsv(const std::string& path, const std::vector<StepRow>& rows);

// Reads steps.csv: step a whole number, foot left or right, the flags 0 or 1. Throws
// InputError naming the file, line and column.
std::vector<StepRow> ReadStepsCsv(const std::string& path);

}  // namespace stonewalk::run_files
