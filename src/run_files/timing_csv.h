// timing.csv: per control tick the measured times, which differ from run to run (so they
// stay out of trace.csv). Columns: t, qp_status, qp_us, tick_us.
#pragma once

#include <string>
#include <vector>

#include "core/csv.h"

namespace stonewalk::run_files {

const std::vector<std::string>& TimingColumns();

struct TimingRow {
  double t = 0.0;
  const char* qp_status = "none";  // as in trace.csv
  double qp_us = 0.0;              // the QP solve [µs]
  double tick_us = 0.0;            // the whole controller tick [µs]
};

class TimingCsvWriter {
 public:
  explicit TimingCsvWriter(const std::string& path);
  void Write(const TimingRow& row);
  // Throws when a write failed (a full disk), naming the file.
  void Close() { csv_.close(); }

 private:
  CsvWriter csv_;
};

struct TimingData {
  std::vector<double> t;
  std::vector<std::string> qp_status;
  std::vector<double> qp_us;
  std::vector<double> tick_us;

  size_t rows() const { return t.size(); }
};

// Reads timing.csv (the times may be empty, read as NaN); throws InputError naming the
// file, line and column.
TimingData ReadTimingCsv(const std::string& path);

}  // namespace stonewalk::run_files
