#include "report/run_data.h"

#include <cmath>
#include <filesystem>

#include "core/csv.h"
#include "core/error.h"
#include "run_files/run_json.h"
#include "run_files/run_paths.h"
#include "run_files/stones_json.h"
#include "run_files/timing_csv.h"
#include "run_files/trace_csv.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

constexpr int kActuatorCount = 15;

void RequireFile(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path, 0, "", "missing file");
}

RunInfo ReadRunInfo(const std::string& path, FigureData& figures) {
  const run_files::RunJson run = run_files::RunJson::Read(path);
  RunInfo info;
  info.status = run.status();
  info.seed = run.seed();
  info.scenario = run.scenario();
  figures.desired_velocity = run.vd();
  info.wall_times_s = run.timings();
  if (const std::optional<run_files::RunFailure> failure = run.failure()) {
    info.failure_reason = failure->reason;
  }
  return info;
}

// Each touchdown's stone must exist and be the landed foot's; the figures show its window.
void ReadSteps(const std::string& path, const terrain::Course& course, RunData& run) {
  run.steps = run_files::ReadStepsCsv(path);
  FigureData& figures = run.figures;
  for (size_t r = 0; r < run.steps.size(); ++r) {
    const run_files::StepRow& step = run.steps[r];
    if (step.step < 0 || step.step >= static_cast<int>(course.stones.size())) {
      throw InputError(path, CsvTable::line_of(r), "step",
                       "no stone with index " + std::to_string(step.step) + " in stones.json");
    }
    const terrain::Stone& stone = course.stones[static_cast<size_t>(step.step)];
    if (step.foot != stone.foot) {
      throw InputError(
          path, CsvTable::line_of(r), "foot",
          "stones.json assigns stone " + std::to_string(step.step) + " to the other foot");
    }
    Placement placement;
    placement.step = step.step;
    placement.left_foot = step.foot == Foot::kLeft;
    placement.target_length = step.target_length;
    placement.target_width = step.target_width;
    placement.length = step.length;
    placement.width = step.width;
    placement.tolerance = stone.tolerance;
    figures.placements.push_back(placement);
    figures.touchdown_times.push_back(step.t);
    figures.length_error.push_back(step.length_error);
    figures.width_error.push_back(step.width_error);
  }
}

// The state columns the figures show must be in the trace.
void RequireFigureColumns(const run_files::TraceData& trace, const std::string& path) {
  const auto require = [&](int count, int index, const char* prefix) {
    if (index >= count) throw InputError(path, 1, prefix + std::to_string(index), "missing column");
  };
  for (int q : {12, 13, 14, 20}) require(trace.shape.nq, q, "qpos");
  for (int v : {0, 12, 19}) require(trace.shape.nv, v, "qvel");
  require(trace.shape.nu, kActuatorCount - 1, "ctrl");
}

// Column `index` of a row-major block `width` wide.
std::vector<double> Column(const std::vector<double>& block, int width, int index) {
  const size_t stride = static_cast<size_t>(width);
  std::vector<double> out;
  for (size_t at = static_cast<size_t>(index); at < block.size(); at += stride) {
    out.push_back(block[at]);
  }
  return out;
}

void ReadTrace(const std::string& path, RunData& run) {
  run_files::TraceData trace = run_files::ReadTraceCsv(path);
  RequireFigureColumns(trace, path);
  const run_files::TraceShape& shape = trace.shape;
  FigureData& figures = run.figures;
  figures.time = trace.t;
  for (size_t i = 0; i < 4; ++i) figures.barrier[i] = trace.h[i];
  figures.left_hip_pitch = Column(trace.qpos, shape.nq, 12);
  figures.left_knee_pitch = Column(trace.qpos, shape.nq, 13);
  figures.left_ankle_pitch = Column(trace.qpos, shape.nq, 14);
  figures.right_knee_pitch = Column(trace.qpos, shape.nq, 20);
  figures.hip_velocity = Column(trace.qvel, shape.nv, 0);
  figures.left_knee_rate = Column(trace.qvel, shape.nv, 12);
  figures.right_knee_rate = Column(trace.qvel, shape.nv, 19);
  figures.clf_value = trace.V;
  figures.clf_relaxation = trace.delta;

  figures.torque_norm.assign(trace.rows(), 0.0);
  for (size_t r = 0; r < trace.rows(); ++r) {
    const double* ctrl = trace.ctrl_row(r);
    for (int i = 0; i < kActuatorCount; ++i) figures.torque_norm[r] += ctrl[i] * ctrl[i];
    figures.torque_norm[r] = std::sqrt(figures.torque_norm[r]);
  }
  // Runs from before timing.csv kept the measured solve times here.
  for (size_t r = 0; r < trace.rows(); ++r) {
    if (trace.qp_status[r] == "none" || !std::isfinite(trace.qp_us[r])) continue;
    figures.qp_solve_us.push_back(trace.qp_us[r]);
    figures.qp_solve_time.push_back(trace.t[r]);
  }
  run.qp_status = std::move(trace.qp_status);
}

// timing.csv: the measured solve times a run keeps out of trace.csv so that trace.csv is
// reproducible byte for byte. They replace the trace's.
void ReadTiming(const std::string& path, RunData& run) {
  const run_files::TimingData timing = run_files::ReadTimingCsv(path);
  FigureData& figures = run.figures;
  figures.qp_solve_us.clear();
  figures.qp_solve_time.clear();
  for (size_t r = 0; r < timing.rows(); ++r) {
    if (timing.qp_status[r] == "none") continue;
    figures.qp_solve_us.push_back(timing.qp_us[r]);
    figures.qp_solve_time.push_back(timing.t[r]);
  }
}

}  // namespace

RunData ReadRunData(const std::string& run_dir) {
  using run_files::RunFilePath;
  const std::string trace = RunFilePath(run_dir, run_files::kTraceCsv);
  const std::string steps = RunFilePath(run_dir, run_files::kStepsCsv);
  const std::string stones = RunFilePath(run_dir, run_files::kStonesJson);
  const std::string run_json = RunFilePath(run_dir, run_files::kRunJson);
  const std::string timing = RunFilePath(run_dir, run_files::kTimingCsv);
  for (const std::string& path : {run_json, stones, steps, trace}) RequireFile(path);

  RunData run;
  run.run_dir = run_dir;
  run.info = ReadRunInfo(run_json, run.figures);
  const terrain::Course course = run_files::ReadStonesJson(stones);
  run.info.planned_steps = static_cast<int>(course.stones.size());
  ReadSteps(steps, course, run);
  ReadTrace(trace, run);
  if (fs::exists(timing)) ReadTiming(timing, run);
  return run;
}

}  // namespace stonewalk
