#include "run_files/steps_csv.h"

#include "core/csv.h"
#include "run_files/csv_fields.h"
#include "run_files/trace_csv.h"

namespace stonewalk::run_files {

const std::vector<std::string>& StepColumns() {
  static const std::vector<std::string> columns = {
      "step",  "foot",         "t",           "target_length",    "target_width", "length",
      "width", "length_error", "width_error", "within_tolerance", "on_stone"};
  return columns;
}

void WriteStepsCsv(const std::string& path, const std::vector<StepRow>& rows) {
  CsvWriter csv(path, StepColumns());
  for (const StepRow& row : rows) {
    csv.field(row.step);
    csv.field(ToString(row.foot));
    csv.field(row.t);
    csv.field(row.target_length);
    csv.field(row.target_width);
    csv.field(row.length);
    csv.field(row.width);
    csv.field(row.length_error);
    csv.field(row.width_error);
    csv.field(row.within_tolerance ? 1.0 : 0.0);
    csv.field(row.on_stone ? 1.0 : 0.0);
    csv.end_row();
  }
  csv.close();
}

std::vector<StepRow> ReadStepsCsv(const std::string& path) {
  const CsvTable table = ReadCsv(path);
  const std::vector<int> col = ColumnIndices(table, StepColumns());
  std::vector<StepRow> rows;
  for (size_t r = 0; r < table.rows.size(); ++r) {
    StepRow row;
    size_t c = 0;
    row.step = IntegerField(table, r, col[c++]);
    const bool left = WordField(table, r, col[c++], FootWords()) == "left";
    row.foot = left ? Foot::kLeft : Foot::kRight;
    row.t = NumberField(table, r, col[c++]);
    row.target_length = NumberField(table, r, col[c++]);
    row.target_width = NumberField(table, r, col[c++]);
    row.length = NumberField(table, r, col[c++]);
    row.width = NumberField(table, r, col[c++]);
    row.length_error = NumberField(table, r, col[c++]);
    row.width_error = NumberField(table, r, col[c++]);
    row.within_tolerance = FlagField(table, r, col[c++]);
    row.on_stone = FlagField(table, r, col[c++]);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace stonewalk::run_files
