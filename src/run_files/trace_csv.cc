#include "run_files/trace_csv.h"

#include "core/error.h"
#include "run_files/csv_fields.h"

namespace stonewalk::run_files {
namespace {

// The columns before the state and after the command, in file order.
const std::vector<std::string>& LeadColumns() {
  static const std::vector<std::string> names = {"t", "domain", "stance", "tau"};
  return names;
}

const std::vector<std::string>& ControllerColumns() {
  static const std::vector<std::string> names = {"h1",          "h2",        "h3",   "h4", "B1",
                                                 "B2",          "B3",        "B4",   "V",  "delta",
                                                 "delta_gamma", "qp_status", "qp_us"};
  return names;
}

// The number of columns prefix0, prefix1, ... the header holds.
int CountIndexed(const CsvTable& table, const std::string& prefix) {
  int count = 0;
  while (table.has_column(prefix + std::to_string(count))) ++count;
  return count;
}

// Reads row r into `trace`, walking the columns in file order (`col` holds their indices).
void ReadRow(const CsvTable& table, size_t r, const std::vector<int>& col, TraceData& trace) {
  constexpr bool kMayBeEmpty = true;  // a controller without the quantity leaves it empty
  size_t c = 0;
  trace.t.push_back(NumberField(table, r, col[c++]));
  if (r > 0 && trace.t[r] < trace.t[r - 1]) {
    throw InputError(table.path, CsvTable::line_of(r), "t", "time does not increase");
  }
  trace.domain.push_back(WordField(table, r, col[c++], DomainWords()));
  trace.stance.push_back(WordField(table, r, col[c++], FootWords()));
  trace.tau.push_back(NumberField(table, r, col[c++]));
  for (int i = 0; i < trace.shape.nq; ++i) trace.qpos.push_back(NumberField(table, r, col[c++]));
  for (int i = 0; i < trace.shape.nv; ++i) trace.qvel.push_back(NumberField(table, r, col[c++]));
  for (int i = 0; i < trace.shape.nu; ++i) trace.ctrl.push_back(NumberField(table, r, col[c++]));
  for (auto& h : trace.h) h.push_back(NumberField(table, r, col[c++], kMayBeEmpty));
  for (auto& b : trace.B) b.push_back(NumberField(table, r, col[c++], kMayBeEmpty));
  trace.V.push_back(NumberField(table, r, col[c++], kMayBeEmpty));
  trace.delta.push_back(NumberField(table, r, col[c++], kMayBeEmpty));
  trace.delta_gamma.push_back(NumberField(table, r, col[c++], kMayBeEmpty));
  trace.qp_status.push_back(WordField(table, r, col[c++], QpStatusWords()));
  trace.qp_us.push_back(NumberField(table, r, col[c++], kMayBeEmpty));
}

void Reserve(size_t rows, TraceData& trace) {
  for (auto* column :
       {&trace.t, &trace.tau, &trace.V, &trace.delta, &trace.delta_gamma, &trace.qp_us}) {
    column->reserve(rows);
  }
  for (auto& column : trace.h) column.reserve(rows);
  for (auto& column : trace.B) column.reserve(rows);
  for (auto* column : {&trace.domain, &trace.stance, &trace.qp_status}) column->reserve(rows);
  trace.qpos.reserve(rows * static_cast<size_t>(trace.shape.nq));
  trace.qvel.reserve(rows * static_cast<size_t>(trace.shape.nv));
  trace.ctrl.reserve(rows * static_cast<size_t>(trace.shape.nu));
}

}  // namespace

std::vector<std::string> TraceColumns(const TraceShape& shape) {
  std::vector<std::string> columns = LeadColumns();
  for (int i = 0; i < shape.nq; ++i) columns.push_back("qpos" + std::to_string(i));
  for (int i = 0; i < shape.nv; ++i) columns.push_back("qvel" + std::to_string(i));
  for (int i = 0; i < shape.nu; ++i) columns.push_back("ctrl" + std::to_string(i));
  const std::vector<std::string>& tail = ControllerColumns();
  columns.insert(columns.end(), tail.begin(), tail.end());
  return columns;
}

const std::vector<std::string>& DomainWords() {
  static const std::vector<std::string> words = {"ds", "ss"};
  return words;
}

const std::vector<std::string>& FootWords() {
  static const std::vector<std::string> words = {"left", "right"};
  return words;
}

const std::vector<std::string>& QpStatusWords() {
  static const std::vector<std::string> words = {"ok",      "infeasible", "max_iter",
                                                 "invalid", "fallback",   "none"};
  return words;
}

TraceCsvWriter::TraceCsvWriter(const std::string& path, const TraceShape& shape)
    : shape_(shape), csv_(path, TraceColumns(shape)) {}

void TraceCsvWriter::Write(const TraceRow& row) {
  csv_.field(row.t);
  csv_.field(row.domain);
  csv_.field(row.stance);
  csv_.field(row.tau);
  for (int i = 0; i < shape_.nq; ++i) csv_.field(row.qpos[i]);
  for (int i = 0; i < shape_.nv; ++i) csv_.field(row.qvel[i]);
  for (int i = 0; i < shape_.nu; ++i) csv_.field(row.ctrl[i]);
  for (double h : row.h) csv_.field(h);
  for (double b : row.B) csv_.field(b);
  csv_.field(row.V);
  csv_.field(row.delta);
  csv_.field(row.delta_gamma);
  csv_.field(row.qp_status);
  csv_.field(NAN);  // qp_us: the measured time goes to timing.csv (see the header)
  csv_.end_row();
}

TraceData ReadTraceCsv(const std::string& path) {
  const CsvTable table = ReadCsv(path);
  TraceData trace;
  trace.shape = {CountIndexed(table, "qpos"), CountIndexed(table, "qvel"),
                 CountIndexed(table, "ctrl")};
  const std::vector<int> columns = ColumnIndices(table, TraceColumns(trace.shape));
  Reserve(table.rows.size(), trace);
  for (size_t r = 0; r < table.rows.size(); ++r) ReadRow(table, r, columns, trace);
  return trace;
}

}  // namespace stonewalk::run_files
