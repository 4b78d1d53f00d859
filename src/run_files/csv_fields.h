// Typed fields of the run directory's CSV tables (trace.csv, timing.csv, steps.csv); every
// error names the file, the line and the column.
#pragma once

#include <string>
#include <vector>

#include "core/csv.h"

namespace stonewalk::run_files {

// The number at (row, col); with `may_be_empty` an empty field reads as NaN.
double NumberField(const CsvTable& table, size_t row, int col, bool may_be_empty = false);

// A whole number at (row, col).
int IntegerField(const CsvTable& table, size_t row, int col);

// 0 or 1 at (row, col), as false or true.
bool FlagField(const CsvTable& table, size_t row, int col);

// The text at (row, col), which must be one of `allowed`.
std::string WordField(const CsvTable& table, size_t row, int col,
                      const std::vector<std::string>& allowed);

// The index of every column of `names`, in their order; a missing one is an error.
std::vector<int> ColumnIndices(const CsvTable& table, const std::vector<std::string>& names);

}  // namespace stonewalk::run_files
