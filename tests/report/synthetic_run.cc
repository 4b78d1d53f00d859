#include "synthetic_run.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/csv.h"
#include "core/json_file.h"
#include "core/walking_terms.h"

namespace stonewalk::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kNq = 24;
constexpr int kNv = 23;
constexpr int kNu = 15;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kStepLength = 0.366;
constexpr double kHalfWidth = 0.1165;

std::vector<std::string> TraceHeader() {
  std::vector<std::string> header = {"t", "domain", "stance", "tau"};
  for (int i = 0; i < kNq; ++i) header.push_back("qpos" + std::to_string(i));
  for (int i = 0; i < kNv; ++i) header.push_back("qvel" + std::to_string(i));
  for (int i = 0; i < kNu; ++i) header.push_back("ctrl" + std::to_string(i));
  for (const char* name : {"h1", "h2", "h3", "h4", "B1", "B2", "B3", "B4", "V", "delta",
                           "delta_gamma", "qp_status", "qp_us"}) {
    header.emplace_back(name);
  }
  return header;
}

void WriteStones(const fs::path& dir, int count) {
  json stones = json::array();
  for (int k = 0; k < count; ++k) {
    const double x = kStepLength * (k + 1);
    const double y = k % 2 == 0 ? kHalfWidth : -kHalfWidth;
    stones.push_back(
        {{"index", k},
         {"foot", k % 2 == 0 ? "left" : "right"},
         {"target", {x, y}},
         {"tolerance", 0.025},
         {"top_z", 0.0},
         {"top_polygon",
          {{x - 0.2, y - 0.1}, {x + 0.2, y - 0.1}, {x + 0.2, y + 0.1}, {x - 0.2, y + 0.1}}},
         {"center", {x, y, -0.25}},
         {"half_size", {0.2, 0.1, 0.25}},
         {"target_length", kStepLength},
         {"target_width", 2 * kHalfWidth}});
  }
  WriteJson((dir / "stones.json").string(), json{{"stones", stones}});
}

// The trace's fixed joint posture plus the signals each figure shows.
void WritePose(CsvWriter& csv, double t) {
  const double w = 2 * kPi;  // one gait cycle per second
  for (int i = 0; i < kNq; ++i) {
    double q = 0;
    if (i == 0) q = 0.6 * t;
    if (i == 2) q = 0.95;
    if (i == 3) q = 1.0;
    if (i == 12) q = -0.3 + 0.25 * std::sin(w * t);
    if (i == 13) q = 0.5 + 0.3 * std::sin(w * t + 1.0);
    if (i == 14) q = -0.2 + 0.1 * std::sin(w * t);
    if (i == 20) q = 0.5 + 0.3 * std::sin(w * t + 1.0 + kPi);
    csv.field(q);
  }
  for (int i = 0; i < kNv; ++i) {
    double v = 0;
    if (i == 0) v = 0.6 + 0.08 * std::sin(2 * w * t);
    if (i == 12) v = 0.3 * w * std::cos(w * t + 1.0);
    if (i == 19) v = 0.3 * w * std::cos(w * t + 1.0 + kPi);
    csv.field(v);
  }
}

}  // namespace

SyntheticRun WriteSyntheticRun(const std::string& dir_name, const std::string& scenario) {
  const fs::path dir(dir_name);
  fs::create_directories(dir);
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

  CsvWriter trace((dir / "trace.csv").string(), TraceHeader());
  for (int k = 0; k < run.ticks; ++k) {
    const double t = k * run.dt;
    int step = 0;
    while (step < 4 && t >= run.touchdown_times[step]) ++step;
    const double last_touchdown = step == 0 ? 0.0 : run.touchdown_times[step - 1];
    trace.field(t);
    trace.field(t - last_touchdown < 0.1 && step > 0 ? "ds" : "ss");
    trace.field(step % 2 == 0 ? "right" : "left");  // the left foot swings at even steps
    trace.field(std::fmod(t, 0.5) / 0.5);
    WritePose(trace, t);
    double torque_sq = 0;
    for (int i = 0; i < kNu; ++i) {
      const double u = 20 * std::sin(2 * kPi * t + i) + 5 * i;
      torque_sq += u * u;
      trace.field(u);
    }
    run.torque_norm_max = std::max(run.torque_norm_max, std::sqrt(torque_sq));
    // Barriers (m): h1 and h3 dip in narrow wells, h3 below zero; h2 a slow wave.
    const std::array<double, 4> h = {0.05 - 0.04 * std::exp(-std::pow((t - 0.73) / 0.08, 2)),
                                     0.04 + 0.02 * std::sin(2 * kPi * t / 1.1),
                                     0.03 - 0.035 * std::exp(-std::pow((t - 1.52) / 0.1, 2)),
                                     0.06 - 0.01 * t};
    for (int i = 0; i < 4; ++i) {
      trace.field(h[i]);
      if (h[i] < run.h_min[i]) {
        run.h_min[i] = h[i];
        run.h_min_time[i] = t;
      }
    }
    for (int i = 0; i < 4; ++i) trace.field(10 * h[i]);
    trace.field(0.5 * std::exp(-t));
    trace.field(0.1 * std::pow(std::sin(3 * t), 2));
    trace.field(0.0);
    const bool failed = k == 200;
    const double qp_us = 12 + 3 * std::sin(0.37 * k) + (k == 300 ? 80 : 0);
    trace.field(failed ? "infeasible" : "ok");
    trace.field(qp_us);
    trace.end_row();
    run.qp_us.push_back(qp_us);
    run.qp_failures += failed ? 1 : 0;
  }
  trace.close();

  CsvWriter steps((dir / "steps.csv").string(),
                  {"step", "foot", "t", "target_length", "target_width", "length", "width",
                   "length_error", "width_error", "within_tolerance", "on_stone"});
  for (int k = 0; k < 4; ++k) {
    steps.field(k);
    steps.field(k % 2 == 0 ? "left" : "right");
    steps.field(run.touchdown_times[k]);
    steps.field(kStepLength);
    steps.field(2 * kHalfWidth);
    steps.field(kStepLength + run.length_errors[k]);
    steps.field(2 * kHalfWidth + (k % 2 == 0 ? 1 : -1) * run.width_errors[k]);
    steps.field(run.length_errors[k]);
    steps.field(run.width_errors[k]);
    steps.field(1.0);
    steps.field(1.0);
    steps.end_row();
  }
  steps.close();
  WriteStones(dir, 4);

  json barrier_min = json::object();
  for (int i = 0; i < 4; ++i) barrier_min["h" + std::to_string(i + 1)] = run.h_min[i];
  WriteJson((dir / "run.json").string(),
            {{"status", "completed"},
             {"scenario", scenario},
             {"seed", run.seed},
             {"vd", 0.6},
             {"counts", {{"steps_planned", 4}, {"touchdowns", 4}, {"ticks", run.ticks}}},
             {"barrier_min", barrier_min},
             {"timings", {{"simulate_wall_s", run.simulate_wall_s}}},
             {"failure", nullptr}});
  return run;
}

void WriteStandingRun(const std::string& dir_name, bool empty_fields) {
  const fs::path dir(dir_name);
  fs::create_directories(dir);
  const std::vector<std::string> header = TraceHeader();
  CsvWriter trace((dir / "trace.csv").string(), header);
  for (int k = 0; k < 200; ++k) {
    const double t = k * 0.005;
    trace.field(t);
    trace.field("ds");
    trace.field("right");
    trace.field(0.0);
    WritePose(trace, 0.0);
    for (int i = 0; i < kNu; ++i) trace.field(30.0 + i);
    for (int i = 0; i < 11; ++i) {
      if (empty_fields) {
        trace.field("");
      } else {
        trace.field(kNaN);
      }
    }
    trace.field("none");
    trace.field(0.0);
    trace.end_row();
  }
  trace.close();
  CsvWriter steps((dir / "steps.csv").string(),
                  {"step", "foot", "t", "target_length", "target_width", "length", "width",
                   "length_error", "width_error", "within_tolerance", "on_stone"});
  steps.close();
  WriteStones(dir, 6);
  WriteJson((dir / "run.json").string(),
            {{"status", "timeout"},
             {"scenario", "standing"},
             {"seed", 1},
             {"vd", 0.6},
             {"counts", {{"steps_planned", 6}, {"touchdowns", 0}, {"ticks", 200}}},
             {"timings", {{"simulate_wall_s", 0.5}}},
             {"failure", nullptr}});
}

}  // namespace stonewalk::testing
