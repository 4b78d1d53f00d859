// trace.csv, timing.csv and steps.csv: what the writers write reads back exactly, and a
// malformed file is refused with an error naming the file, the line and the column.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include "core/error.h"
#include "run_files/steps_csv.h"
#include "run_files/timing_csv.h"
#include "run_files/trace_csv.h"
#include "support/scratch.h"

namespace stonewalk::run_files {
namespace {

namespace fs = std::filesystem;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Values that %.9g writes exactly, so they read back equal.
const double kQpos[2][3] = {{0.125, -1.5, 3e-7}, {0.25, 2.75, -4.5}};
const double kQvel[2][2] = {{1.0, -0.0625}, {kInf, 7.0}};
const double kCtrl[2][1] = {{-12.5}, {40.0}};

TraceRow Row(int r) {
  TraceRow row;
  row.t = 0.001 * (r + 1);
  row.domain = r == 0 ? "ds" : "ss";
  row.stance = r == 0 ? "right" : "left";
  row.tau = r == 0 ? NAN : 0.5;
  row.qpos = kQpos[r];
  row.qvel = kQvel[r];
  row.ctrl = kCtrl[r];
  row.h = {0.01, -0.002, NAN, 0.0};
  row.B = {1.0, 2.0, 3.0, 4.0};
  row.V = 0.75;
  row.delta = r == 0 ? NAN : 1e-3;
  row.delta_gamma = 0.0;
  row.qp_status = r == 0 ? "none" : "infeasible";
  return row;
}

// Both NaN, or equal.
void ExpectSame(double read, double written, const std::string& what) {
  if (std::isnan(written)) {
    EXPECT_TRUE(std::isnan(read)) << what;
  } else {
    EXPECT_EQ(read, written) << what;
  }
}

// The error `read` throws: file, line and column must name the fault.
InputError ErrorOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const InputError& error) {
    return error;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("", 0, "", "");
}

// Replaces line `number` (1-based) of a file.
void ReplaceLine(const fs::path& path, int number, const std::string& text) {
  std::ifstream in(path);
  std::string all, line;
  for (int n = 1; std::getline(in, line); ++n) all += (n == number ? text : line) + "\n";
  in.close();
  std::ofstream(path, std::ios::trunc) << all;
}

class CsvFilesTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::FreshScratchDir("run_files_csv"); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string File(const char* name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

TEST_F(CsvFilesTest, TraceColumnsAreTheDocumentedOrder) {
  const std::vector<std::string> columns = TraceColumns({2, 1, 1});
  const std::vector<std::string> expected = {
      "t",     "domain", "stance", "tau",   "qpos0",       "qpos1",     "qvel0",
      "ctrl0", "h1",     "h2",     "h3",    "h4",          "B1",        "B2",
      "B3",    "B4",     "V",      "delta", "delta_gamma", "qp_status", "qp_us"};
  EXPECT_EQ(columns, expected);
}

TEST_F(CsvFilesTest, TraceRoundTripIsExact) {
  const TraceShape shape{3, 2, 1};
  TraceCsvWriter writer(File("trace.csv"), shape);
  writer.Write(Row(0));
  writer.Write(Row(1));
  writer.Close();

  const TraceData trace = ReadTraceCsv(File("trace.csv"));
  ASSERT_EQ(trace.rows(), 2u);
  EXPECT_EQ(trace.shape.nq, 3);
  EXPECT_EQ(trace.shape.nv, 2);
  EXPECT_EQ(trace.shape.nu, 1);
  for (size_t r = 0; r < 2; ++r) {
    SCOPED_TRACE(r);
    const TraceRow row = Row(static_cast<int>(r));
    EXPECT_EQ(trace.t[r], row.t);
    EXPECT_EQ(trace.domain[r], row.domain);
    EXPECT_EQ(trace.stance[r], row.stance);
    ExpectSame(trace.tau[r], row.tau, "tau");
    for (int i = 0; i < 3; ++i) EXPECT_EQ(trace.qpos_row(r)[i], row.qpos[i]) << "qpos" << i;
    for (int i = 0; i < 2; ++i) EXPECT_EQ(trace.qvel_row(r)[i], row.qvel[i]) << "qvel" << i;
    EXPECT_EQ(trace.ctrl_row(r)[0], row.ctrl[0]);
    for (size_t k = 0; k < 4; ++k) {
      ExpectSame(trace.h[k][r], row.h[k], "h" + std::to_string(k + 1));
      ExpectSame(trace.B[k][r], row.B[k], "B" + std::to_string(k + 1));
    }
    ExpectSame(trace.V[r], row.V, "V");
    ExpectSame(trace.delta[r], row.delta, "delta");
    ExpectSame(trace.delta_gamma[r], row.delta_gamma, "delta_gamma");
    EXPECT_EQ(trace.qp_status[r], row.qp_status);
    EXPECT_TRUE(std::isnan(trace.qp_us[r]));  // measured times live in timing.csv
  }
}

TEST_F(CsvFilesTest, TraceControllerQuantitiesMayBeEmpty) {
  std::ofstream(File("trace.csv")) << "t,domain,stance,tau,qpos0,qvel0,ctrl0,h1,h2,h3,h4,B1,B2,"
                                      "B3,B4,V,delta,delta_gamma,qp_status,qp_us\n"
                                      "0,ds,left,0,1,2,3,,,,,,,,,,,,none,\n";
  const TraceData trace = ReadTraceCsv(File("trace.csv"));
  ASSERT_EQ(trace.rows(), 1u);
  EXPECT_TRUE(std::isnan(trace.h[0][0]));
  EXPECT_TRUE(std::isnan(trace.qp_us[0]));
  EXPECT_EQ(trace.ctrl[0], 3.0);
}

TEST_F(CsvFilesTest, MalformedTraceNamesFileLineAndColumn) {
  const auto write = [&] {
    TraceCsvWriter writer(File("trace.csv"), {3, 2, 1});
    for (int r = 0; r < 2; ++r) writer.Write(Row(r));
    writer.Close();
  };
  const auto read = [&] { ReadTraceCsv(File("trace.csv")); };

  write();
  std::string header =
      "t,domain,stance,tau,qpos0,qpos1,qpos2,qvel0,qvel1,ctrl0,h1,h2,hx,h4,B1,"
      "B2,B3,B4,V,delta,delta_gamma,qp_status,qp_us";
  ReplaceLine(File("trace.csv"), 1, header);
  InputError error = ErrorOf(read);
  EXPECT_EQ(error.file(), File("trace.csv"));
  EXPECT_EQ(error.line(), 1);
  EXPECT_EQ(error.key(), "h3");

  write();
  ReplaceLine(File("trace.csv"), 3,
              "0.002,ss,left,0.5,0.25,abc,-4.5,inf,7,40,0.01,-0.002,nan,"
              "0,1,2,3,4,0.75,0.001,0,infeasible,nan");
  error = ErrorOf(read);
  EXPECT_EQ(error.line(), 3);
  EXPECT_EQ(error.key(), "qpos1");

  write();
  ReplaceLine(File("trace.csv"), 2,
              "0.001,xx,right,nan,0.125,-1.5,3e-07,1,-0.0625,-12.5,0.01,"
              "-0.002,nan,0,1,2,3,4,0.75,nan,0,none,nan");
  error = ErrorOf(read);
  EXPECT_EQ(error.line(), 2);
  EXPECT_EQ(error.key(), "domain");
  EXPECT_NE(std::string(error.what()).find("trace.csv:2: domain"), std::string::npos)
      << error.what();

  write();
  ReplaceLine(File("trace.csv"), 3,
              "0.0005,ss,left,0.5,0.25,2.75,-4.5,inf,7,40,0.01,-0.002,"
              "nan,0,1,2,3,4,0.75,0.001,0,infeasible,nan");
  error = ErrorOf(read);
  EXPECT_EQ(error.line(), 3);
  EXPECT_EQ(error.key(), "t");
}

TEST_F(CsvFilesTest, TimingRoundTripIsExactAndErrorsNameTheColumn) {
  TimingCsvWriter writer(File("timing.csv"));
  writer.Write({0.001, "ok", 12.5, 40.25});
  writer.Write({0.002, "none", 0.0, 3.0});
  writer.Close();
  const TimingData timing = ReadTimingCsv(File("timing.csv"));
  ASSERT_EQ(timing.rows(), 2u);
  EXPECT_EQ(timing.t[0], 0.001);
  EXPECT_EQ(timing.qp_status[0], "ok");
  EXPECT_EQ(timing.qp_us[0], 12.5);
  EXPECT_EQ(timing.tick_us[0], 40.25);
  EXPECT_EQ(timing.t[1], 0.002);
  EXPECT_EQ(timing.qp_status[1], "none");
  EXPECT_EQ(timing.qp_us[1], 0.0);
  EXPECT_EQ(timing.tick_us[1], 3.0);

  ReplaceLine(File("timing.csv"), 3, "0.002,maybe,0,3");
  const InputError error = ErrorOf([&] { ReadTimingCsv(File("timing.csv")); });
  EXPECT_EQ(error.file(), File("timing.csv"));
  EXPECT_EQ(error.line(), 3);
  EXPECT_EQ(error.key(), "qp_status");
}

TEST_F(CsvFilesTest, StepsRoundTripIsExact) {
  StepRow first;
  first.step = 0;
  first.foot = Foot::kLeft;
  first.t = 0.875;
  first.target_length = 0.366;
  first.target_width = 0.233;
  first.length = 0.3705;
  first.width = 0.2291;
  first.length_error = 0.0045;
  first.width_error = -0.0039;
  first.within_tolerance = true;
  first.on_stone = true;
  StepRow second = first;
  second.step = 1;
  second.foot = Foot::kRight;
  second.t = 1.5;
  second.length_error = -0.03125;
  second.within_tolerance = false;
  second.on_stone = false;
  WriteStepsCsv(File("steps.csv"), {first, second});

  const std::vector<StepRow> rows = ReadStepsCsv(File("steps.csv"));
  ASSERT_EQ(rows.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    SCOPED_TRACE(i);
    const StepRow& written = i == 0 ? first : second;
    const StepRow& read = rows[i];
    EXPECT_EQ(read.step, written.step);
    EXPECT_EQ(read.foot, written.foot);
    EXPECT_EQ(read.t, written.t);
    EXPECT_EQ(read.target_length, written.target_length);
    EXPECT_EQ(read.target_width, written.target_width);
    EXPECT_EQ(read.length, written.length);
    EXPECT_EQ(read.width, written.width);
    EXPECT_EQ(read.length_error, written.length_error);
    EXPECT_EQ(read.width_error, written.width_error);
    EXPECT_EQ(read.within_tolerance, written.within_tolerance);
    EXPECT_EQ(read.on_stone, written.on_stone);
  }
}

TEST_F(CsvFilesTest, MalformedStepsNameFileLineAndColumn) {
  const auto read = [&] { ReadStepsCsv(File("steps.csv")); };
  const std::string header =
      "step,foot,t,target_length,target_width,length,width,length_error,width_error,"
      "within_tolerance,on_stone\n";
  std::ofstream(File("steps.csv")) << header << "0,left,0.9,0.3,0.2,0.3,0.2,0,0,1,1\n"
                                   << "1,middle,1.5,0.3,0.2,0.3,0.2,0,0,1,1\n";
  InputError error = ErrorOf(read);
  EXPECT_EQ(error.file(), File("steps.csv"));
  EXPECT_EQ(error.line(), 3);
  EXPECT_EQ(error.key(), "foot");

  std::ofstream(File("steps.csv")) << header << "0,left,0.9,0.3,0.2,0.3,0.2,0,0,1,2\n";
  error = ErrorOf(read);
  EXPECT_EQ(error.line(), 2);
  EXPECT_EQ(error.key(), "on_stone");

  std::ofstream(File("steps.csv")) << header << "0.5,left,0.9,0.3,0.2,0.3,0.2,0,0,1,1\n";
  error = ErrorOf(read);
  EXPECT_EQ(error.line(), 2);
  EXPECT_EQ(error.key(), "step");

  std::ofstream(File("steps.csv")) << "step,foot,t\n0,left,0.9\n";
  error = ErrorOf(read);
  EXPECT_EQ(error.line(), 1);
  EXPECT_EQ(error.key(), "target_length");
}

}  // namespace
}  // namespace stonewalk::run_files
