#include "run_files/csv_fields.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace stonewalk::run_files {
namespace {

[[noreturn]] void Fail(const CsvTable& table, size_t row, int col, const std::string& what) {
  throw InputError(table.path, CsvTable::line_of(row), table.header[static_cast<size_t>(col)],
                   what);
}

}  // namespace

double NumberField(const CsvTable& table, size_t row, int col, bool may_be_empty) {
  if (may_be_empty && table.rows[row][static_cast<size_t>(col)].empty()) return NAN;
  return table.number(row, col);
}

int IntegerField(const CsvTable& table, size_t row, int col) {
  const double value = table.number(row, col);
  if (!std::isfinite(value) || value != std::floor(value) || std::abs(value) > 2e9) {
    Fail(table, row, col, "expected an integer");
  }
  return static_cast<int>(value);
}

bool FlagField(const CsvTable& table, size_t row, int col) {
  const double value = table.number(row, col);
  if (value != 0.0 && value != 1.0) Fail(table, row, col, "expected 0 or 1");
  return value == 1.0;
}

std::string WordField(const CsvTable& table, size_t row, int col,
                      const std::vector<std::string>& allowed) {
  std::string text(table.rows[row][static_cast<size_t>(col)]);
  if (std::find(allowed.begin(), allowed.end(), text) == allowed.end()) {
    std::string list;
    for (const std::string& word : allowed) list += (list.empty() ? "" : ", ") + word;
    Fail(table, row, col, "expected one of {" + list + "}, found '" + text + "'");
  }
  return text;
}

std::vector<int> ColumnIndices(const CsvTable& table, const std::vector<std::string>& names) {
  std::vector<int> indices;
  indices.reserve(names.size());
  for (const std::string& name : names) indices.push_back(table.column(name));
  return indices;
}

}  // namespace stonewalk::run_files
