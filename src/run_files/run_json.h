// run.json: the run's summary. The run writes many statistics; the fields that render,
// report and suite read back are written and read here, with their keys in one place:
// status, scenario, seed, vd, render, counts, barrier_min, qp.failures, simulated_time_s,
// failure and timings, and read: faults.events (which the fault monitor writes),
// barrier_activity and effort (sim/tick_statistics writes them).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace stonewalk::run_files {

// The scenario's [render] settings (run.json "render").
struct VideoFormat {
  int width = 1280;
  int height = 720;
  double fps = 30.0;
};

// run.json "counts".
struct RunCounts {
  int steps_planned = 0;  // stones on the course
  int touchdowns = 0;
  int within_tolerance = 0;
  int on_stone = 0;
  int ticks = 0;  // control ticks, the rows of trace.csv
};

// run.json "failure": why the run stopped early.
struct RunFailure {
  std::string reason;
  int step = 0;
  double t = 0.0;  // [s]
};

// One entry of run.json "faults"."events".
struct FaultRecord {
  std::string kind;  // qp_failure, joint_limit, ..., push, injection
  int step = 0;
  double t = 0.0;  // [s]
};

// run.json "barrier_activity": single-support ticks, and those with a binding barrier row.
struct BarrierActivity {
  int single_support_ticks = 0;
  int active_ticks = 0;
};

// run.json "effort".
struct RunEffort {
  double mean_torque_norm = 0.0;   // mean ‖u‖ over the ticks [N·m]
  double cost_of_transport = 0.0;  // motor work / (weight × distance walked)
};

// The fields of run.json that the readers need, as the run writes them.
struct RunJsonFields {
  std::string status;  // completed, fell, missed_stone, timeout
  std::string scenario;
  std::uint64_t seed = 0;
  double vd = 0.0;  // desired walking speed [m/s]
  VideoFormat render;
  RunCounts counts;
  std::array<double, 4> barrier_min{NAN, NAN, NAN, NAN};  // h1..h4; NaN: never active (null)
  int qp_failures = 0;
  double simulated_time_s = 0.0;
  std::optional<RunFailure> failure;                    // null when the run did not stop early
  std::vector<std::pair<std::string, double>> timings;  // wall times [s] by name
};

// Sets `fields` in `run` (the document of run.json); the run's other keys stay as they are.
void SetRunJsonFields(const RunJsonFields& fields, nlohmann::json& run);

// Typed access to a run.json document. Each accessor reads its key when called and throws
// InputError naming the file and the key path ("counts.touchdowns") when it is missing or
// has the wrong type, so a reader requires only what it uses.
class RunJson {
 public:
  RunJson(nlohmann::json document, std::string file);
  // Parses `path`, which must hold a JSON object.
  static RunJson Read(const std::string& path);

  const std::string& file() const { return file_; }
  const nlohmann::json& document() const { return document_; }

  std::string status() const;
  std::string scenario() const;
  std::int64_t seed() const;
  double vd() const;
  VideoFormat render() const;
  RunCounts counts() const;
  std::array<double, 4> barrier_min() const;  // NaN where null
  int qp_failures() const;                    // "qp"."failures"
  double simulated_time_s() const;
  std::optional<RunFailure> failure() const;
  std::vector<FaultRecord> fault_events() const;  // "faults"."events"
  BarrierActivity barrier_activity() const;
  RunEffort effort() const;
  // Every number under "timings", nested keys joined with '.', in file (key) order.
  std::vector<std::pair<std::string, double>> timings() const;

 private:
  nlohmann::json document_;
  std::string file_;
};

}  // namespace stonewalk::run_files
