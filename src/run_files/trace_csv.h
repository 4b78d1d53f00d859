// trace.csv: one row per control tick. Its columns, in order, are defined here once for the
// writer (the run loop) and the readers (render, report, suite):
//   t, domain, stance, tau, qpos0.., qvel0.., ctrl0.., h1..h4, B1..B4, V, delta,
//   delta_gamma, qp_status, qp_us.
// qp_us is always written nan: measured times differ from run to run and live in
// timing.csv, so trace.csv is byte-identical for the same scenario and seed.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/csv.h"

namespace stonewalk::run_files {

// The sizes of the state and command columns (the simulated model's nq, nv, nu).
struct TraceShape {
  int nq = 0;
  int nv = 0;
  int nu = 0;
};

// Every column name of trace.csv, in file order.
std::vector<std::string> TraceColumns(const TraceShape& shape);

// The words each word column may hold.
const std::vector<std::string>& DomainWords();    // ds, ss
const std::vector<std::string>& FootWords();      // left, right (stance, steps.csv foot)
const std::vector<std::string>& QpStatusWords();  // ok, infeasible, max_iter, ...

// One row as it is written; qpos, qvel and ctrl point at shape.nq, nv and nu values.
struct TraceRow {
  double t = 0.0;
  const char* domain = "ds";
  const char* stance = "right";
  double tau = NAN;
  const double* qpos = nullptr;
  const double* qvel = nullptr;
  const double* ctrl = nullptr;
  std::array<double, 4> h{NAN, NAN, NAN, NAN};  // barrier values h1..h4
  std::array<double, 4> B{NAN, NAN, NAN, NAN};  // their ECBF terms B1..B4
  double V = NAN;
  double delta = NAN;
  double delta_gamma = NAN;
  const char* qp_status = "none";
};

class TraceCsvWriter {
 public:
  TraceCsvWriter(const std::string& path, const TraceShape& shape);
  void Write(const TraceRow& row);
  // Throws when a write failed (a full disk), naming the file.
  void Close() { csv_.close(); }

 private:
  TraceShape shape_;
  CsvWriter csv_;
};

// trace.csv as read back, column by column; qpos, qvel and ctrl row-major.
struct TraceData {
  TraceShape shape;
  std::vector<double> t;
  std::vector<std::string> domain;
  std::vector<std::string> stance;
  std::vector<double> tau;
  std::vector<double> qpos, qvel, ctrl;
  std::array<std::vector<double>, 4> h, B;
  std::vector<double> V, delta, delta_gamma;
  std::vector<std::string> qp_status;
  std::vector<double> qp_us;  // nan in files written since timing.csv exists

  size_t rows() const { return t.size(); }
  const double* qpos_row(size_t row) const { return qpos.data() + row * Width(shape.nq); }
  const double* qvel_row(size_t row) const { return qvel.data() + row * Width(shape.nv); }
  const double* ctrl_row(size_t row) const { return ctrl.data() + row * Width(shape.nu); }

 private:
  static size_t Width(int n) { return static_cast<size_t>(n); }
};

// Reads trace.csv. The shape comes from the qpos/qvel/ctrl columns; every column of that
// layout must be there (others are ignored), every number parse (the controller's
// quantities h1..delta_gamma and qp_us may be empty, read as NaN), every word be one of its
// column's, and t never decrease. Throws InputError naming the file, line and column.
TraceData ReadTraceCsv(const std::string& path);

}  // namespace stonewalk::run_files
