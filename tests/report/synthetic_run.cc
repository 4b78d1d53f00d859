#include "synthetic_run.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/json_file.h"
#include "core/walking_terms.h"
#include "run_files/run_json.h"
#include "run_files/run_paths.h"
#include "run_files/steps_csv.h"
#include "run_files/stones_json.h"
#include "run_files/timing_csv.h"
#include "run_files/trace_csv.h"

namespace stonewalk::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using run_files::RunFilePath;

constexpr int kNq = 24;
constexpr int kNv = 23;
constexpr int kNu = 15;
constexpr double kStepLength = 0.366;
constexpr double kStepWidth = 0.233;

// `count` stones at the nominal step, left foot first: targets (0.366 (k + 1), ±0.1165).
void WriteStones(const std::string& dir, int count) {
  terrain::CourseSpec spec;
  spec.steps = count;
  spec.targets = {{kStepLength, kStepWidth}};
  run_files::WriteStonesJson(RunFilePath(dir, run_files::kStonesJson),
                             terrain::GenerateCourse(spec));
}

// The trace's fixed joint posture plus the signals each figure shows.
struct Pose {
  std::array<double, kNq> qpos{};
  std::array<double, kNv> qvel{};
};

Pose PoseAt(double t) {
  const double w = 2 * kPi;  // one gait cycle per second
  Pose pose;
  pose.qpos[0] = 0.6 * t;
  pose.qpos[2] = 0.95;
  pose.qpos[3] = 1.0;
  pose.qpos[12] = -0.3 + 0.25 * std::sin(w * t);
  pose.qpos[13] = 0.5 + 0.3 * std::sin(w * t + 1.0);
  pose.qpos[14] = -0.2 + 0.1 * std::sin(w * t);
  pose.qpos[20] = 0.5 + 0.3 * std::sin(w * t + 1.0 + kPi);
  pose.qvel[0] = 0.6 + 0.08 * std::sin(2 * w * t);
  pose.qvel[12] = 0.3 * w * std::cos(w * t + 1.0);
  pose.qvel[19] = 0.3 * w * std::cos(w * t + 1.0 + kPi);
  return pose;
}

// run.json with the fields the report reads.
run_files::RunJsonFields RunFields(const std::string& status, const std::string& scenario, int seed,
                                   const run_files::RunCounts& counts, double simulate_wall_s) {
  run_files::RunJsonFields fields;
  fields.status = status;
  fields.scenario = scenario;
  fields.seed = static_cast<std::uint64_t>(seed);
  fields.vd = 0.6;
  fields.counts = counts;
  fields.simulated_time_s = counts.ticks * 0.005;
  fields.timings = {{"simulate_wall_s", simulate_wall_s}};
  return fields;
}

void WriteRunJson(const std::string& dir, const run_files::RunJsonFields& fields) {
  json run = json::object();
  run_files::SetRunJsonFields(fields, run);
  WriteJson(RunFilePath(dir, run_files::kRunJson), run);
}

// Blanks every "nan" field of the trace's data rows (a controller that leaves its
// quantities empty instead).
void BlankNotANumberFields(const std::string& path) {
  std::ifstream in(path);
  std::string text, line;
  for (bool header = true; std::getline(in, line); header = false) {
    if (!header) {
      std::string blanked;
      std::stringstream fields(line);
      std::string field;
      for (bool first = true; std::getline(fields, field, ','); first = false) {
        blanked += (first ? "" : ",") + (field == "nan" ? std::string() : field);
      }
      if (!line.empty() && line.back() == ',') blanked += ',';
      line = blanked;
    }
    text += line + "\n";
  }
  in.close();
  std::ofstream(path, std::ios::trunc) << text;
}

}  // namespace

SyntheticRun WriteSyntheticRun(const std::string& dir_name, const std::string& scenario) {
  fs::create_directories(dir_name);
  SyntheticRun run;
  run.dir = dir_name;
  run.dt = 0.005;
  run.ticks = 441;  // 0 .. 2.2 s
  run.touchdown_times = {0.5, 1.0, 1.5, 2.0};
  run.length_errors = {0.012, -0.018, 0.004, 0.021};
  run.width_errors = {-0.009, 0.015, -0.022, 0.006};
  run.simulate_wall_s = 3.25;
  run.seed = 7;
  run.h_min.fill(std::numeric_limits<double>::infinity());

  run_files::TraceCsvWriter trace(RunFilePath(dir_name, run_files::kTraceCsv), {kNq, kNv, kNu});
  run_files::TimingCsvWriter timing(RunFilePath(dir_name, run_files::kTimingCsv));
  for (int k = 0; k < run.ticks; ++k) {
    const double t = k * run.dt;
    int step = 0;
    while (step < 4 && t >= run.touchdown_times[step]) ++step;
    const double last_touchdown = step == 0 ? 0.0 : run.touchdown_times[step - 1];
    const Pose pose = PoseAt(t);
    std::array<double, kNu> torque{};
    double torque_sq = 0;
    for (int i = 0; i < kNu; ++i) {
      torque[i] = 20 * std::sin(2 * kPi * t + i) + 5 * i;
      torque_sq += torque[i] * torque[i];
    }
    run.torque_norm_max = std::max(run.torque_norm_max, std::sqrt(torque_sq));
    run_files::TraceRow row;
    row.t = t;
    row.domain = t - last_touchdown < 0.1 && step > 0 ? "ds" : "ss";
    row.stance = step % 2 == 0 ? "right" : "left";  // the left foot swings at even steps
    row.tau = std::fmod(t, 0.5) / 0.5;
    row.qpos = pose.qpos.data();
    row.qvel = pose.qvel.data();
    row.ctrl = torque.data();
    // Barriers (m): h1 and h3 dip in narrow wells, h3 below zero; h2 a slow wave.
    row.h = {0.05 - 0.04 * std::exp(-std::pow((t - 0.73) / 0.08, 2)),
             0.04 + 0.02 * std::sin(2 * kPi * t / 1.1),
             0.03 - 0.035 * std::exp(-std::pow((t - 1.52) / 0.1, 2)), 0.06 - 0.01 * t};
    for (int i = 0; i < 4; ++i) {
      row.B[i] = 10 * row.h[i];
      if (row.h[i] < run.h_min[i]) {
        run.h_min[i] = row.h[i];
        run.h_min_time[i] = t;
      }
    }
    row.V = 0.5 * std::exp(-t);
    row.delta = 0.1 * std::pow(std::sin(3 * t), 2);
    row.delta_gamma = 0.0;
    const bool failed = k == 200;
    row.qp_status = failed ? "infeasible" : "ok";
    trace.Write(row);
    const double qp_us = 12 + 3 * std::sin(0.37 * k) + (k == 300 ? 80 : 0);
    timing.Write({t, row.qp_status, qp_us, qp_us + 5});
    run.qp_us.push_back(qp_us);
    run.qp_failures += failed ? 1 : 0;
  }
  trace.Close();
  timing.Close();

  std::vector<run_files::StepRow> steps;
  for (int k = 0; k < 4; ++k) {
    run_files::StepRow step;
    step.step = k;
    step.foot = k % 2 == 0 ? Foot::kLeft : Foot::kRight;
    step.t = run.touchdown_times[k];
    step.target_length = kStepLength;
    step.target_width = kStepWidth;
    step.length = kStepLength + run.length_errors[k];
    step.width = kStepWidth + (k % 2 == 0 ? 1 : -1) * run.width_errors[k];
    step.length_error = run.length_errors[k];
    step.width_error = run.width_errors[k];
    step.within_tolerance = true;
    step.on_stone = true;
    steps.push_back(step);
  }
  run_files::WriteStepsCsv(RunFilePath(dir_name, run_files::kStepsCsv), steps);
  WriteStones(dir_name, 4);

  run_files::RunJsonFields fields =
      RunFields("completed", scenario, run.seed, {4, 4, 4, 4, run.ticks}, run.simulate_wall_s);
  fields.barrier_min = run.h_min;
  fields.qp_failures = run.qp_failures;
  WriteRunJson(dir_name, fields);
  return run;
}

void WriteStandingRun(const std::string& dir_name, bool empty_fields) {
  fs::create_directories(dir_name);
  const std::string trace_path = RunFilePath(dir_name, run_files::kTraceCsv);
  run_files::TraceCsvWriter trace(trace_path, {kNq, kNv, kNu});
  const Pose pose = PoseAt(0.0);
  std::array<double, kNu> torque{};
  for (int i = 0; i < kNu; ++i) torque[i] = 30.0 + i;
  for (int k = 0; k < 200; ++k) {
    run_files::TraceRow row;  // every controller quantity NaN, qp_status none
    row.t = k * 0.005;
    row.domain = "ds";
    row.stance = "right";
    row.tau = 0.0;
    row.qpos = pose.qpos.data();
    row.qvel = pose.qvel.data();
    row.ctrl = torque.data();
    trace.Write(row);
  }
  trace.Close();
  if (empty_fields) BlankNotANumberFields(trace_path);
  run_files::WriteStepsCsv(RunFilePath(dir_name, run_files::kStepsCsv), {});
  WriteStones(dir_name, 6);
  WriteRunJson(dir_name, RunFields("timeout", "standing", 1, {6, 0, 0, 0, 200}, 0.5));
}

}  // namespace stonewalk::testing
