#include "run_files/timing_csv.h"

#include "run_files/csv_fields.h"
#include "run_files/trace_csv.h"

namespace stonewalk::run_files {

const std::vector<std::string>& TimingColumns() {
  static const std::vector<std::string> columns = {"t", "qp_status", "qp_us", "tick_us"};
  return columns;
}

TimingCsvWriter::TimingCsvWriter(const std::string& path) : csv_(path, TimingColumns()) {}

void TimingCsvWriter::Write(const TimingRow& row) {
  csv_.field(row.t);
  csv_.field(row.qp_status);
  csv_.field(row.qp_us);
  csv_.field(row.tick_us);
  csv_.end_row();
}

TimingData ReadTimingCsv(const std::string& path) {
  constexpr bool kMayBeEmpty = true;
  const CsvTable table = ReadCsv(path);
  const std::vector<int> col = ColumnIndices(table, TimingColumns());
  TimingData timing;
  for (size_t r = 0; r < table.rows.size(); ++r) {
    timing.t.push_back(NumberField(table, r, col[0]));
    timing.qp_status.push_back(WordField(table, r, col[1], QpStatusWords()));
    timing.qp_us.push_back(NumberField(table, r, col[2], kMayBeEmpty));
    timing.tick_us.push_back(NumberField(table, r, col[3], kMayBeEmpty));
  }
  return timing;
}

}  // namespace stonewalk::run_files
