#include "suite/run_verdict.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>

#include "core/csv.h"
#include "core/json_file.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

std::string Millimetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f mm", metres * 1000.0);
  return text;
}

RunVerdict Fail(std::string reason, std::optional<int> step, std::optional<double> t) {
  RunVerdict v;
  v.reason = std::move(reason);
  v.step = step;
  v.t = t;
  return v;
}

// The step being walked at time t: the number of touchdowns before it.
int StepAt(const std::vector<TouchdownCheck>& touchdowns, double t) {
  int step = 0;
  for (const TouchdownCheck& td : touchdowns) step += td.t <= t;
  return step;
}

// The first tick of trace.csv with a barrier below the floor [s], or NaN.
double FirstBarrierBreach(const std::string& trace_csv) {
  const CsvTable trace = ReadCsv(trace_csv);
  const int t_col = trace.column("t");
  int h_col[4];
  for (int i = 0; i < 4; ++i) h_col[i] = trace.column("h" + std::to_string(i + 1));
  for (size_t row = 0; row < trace.rows.size(); ++row) {
    for (const int col : h_col) {
      const double h = trace.number(row, col);
      if (std::isfinite(h) && h < kBarrierFloor) return trace.number(row, t_col);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

RunVerdict JudgeRun(const nlohmann::json& run, const std::vector<TouchdownCheck>& touchdowns,
                    const std::function<double()>& first_barrier_breach) {
  const std::string status = run.value("status", "");
  const nlohmann::json& failure = run.contains("failure") ? run["failure"] : nlohmann::json();
  if (status != "completed") {
    if (failure.is_object()) {
      return Fail(status + ": " + failure.value("reason", ""), failure.value("step", 0),
                  failure.value("t", 0.0));
    }
    return Fail(status, static_cast<int>(touchdowns.size()), run.value("simulated_time_s", 0.0));
  }
  for (const TouchdownCheck& td : touchdowns) {
    if (!td.on_stone) {
      return Fail("touchdown of step " + std::to_string(td.step) + " not on its stone", td.step,
                  td.t);
    }
  }
  for (const TouchdownCheck& td : touchdowns) {
    if (!td.within_tolerance) {
      return Fail("touchdown of step " + std::to_string(td.step) + " outside the tolerance",
                  td.step, td.t);
    }
  }
  const int planned = run["counts"].value("steps_planned", 0);
  if (static_cast<int>(touchdowns.size()) < planned) {
    return Fail(
        std::to_string(touchdowns.size()) + " of " + std::to_string(planned) + " touchdowns",
        static_cast<int>(touchdowns.size()), std::nullopt);
  }
  const int qp_failures = run["qp"].value("failures", 0);
  if (qp_failures > 0) {
    // faults.events lists each kind once per step with its time.
    if (run.contains("faults")) {
      for (const auto& event : run["faults"]["events"]) {
        if (event.value("kind", "") == "qp_failure") {
          return Fail(std::to_string(qp_failures) + " QP failures", event.value("step", 0),
                      event.value("t", 0.0));
        }
      }
    }
    return Fail(std::to_string(qp_failures) + " QP failures", std::nullopt, std::nullopt);
  }
  for (const auto& [name, value] : run["barrier_min"].items()) {
    if (!value.is_number() || value.get<double>() >= kBarrierFloor) continue;
    const std::string reason = "barrier " + name + " minimum " + Millimetres(value.get<double>()) +
                               " below " + Millimetres(kBarrierFloor);
    const double t =
        first_barrier_breach ? first_barrier_breach() : std::numeric_limits<double>::quiet_NaN();
    if (!std::isfinite(t)) return Fail(reason, std::nullopt, std::nullopt);
    return Fail(reason, StepAt(touchdowns, t), t);
  }
  RunVerdict passed;
  passed.passed = true;
  return passed;
}

std::vector<TouchdownCheck> ReadTouchdownChecks(const std::string& steps_csv) {
  const CsvTable steps = ReadCsv(steps_csv);
  const int step = steps.column("step"), t = steps.column("t");
  const int on_stone = steps.column("on_stone"), within = steps.column("within_tolerance");
  std::vector<TouchdownCheck> rows;
  for (size_t row = 0; row < steps.rows.size(); ++row) {
    TouchdownCheck td;
    td.step = static_cast<int>(steps.number(row, step));
    td.t = steps.number(row, t);
    td.on_stone = steps.number(row, on_stone) != 0.0;
    td.within_tolerance = steps.number(row, within) != 0.0;
    rows.push_back(td);
  }
  return rows;
}

RunVerdict JudgeRunDirectory(const std::string& run_dir) {
  const fs::path dir(run_dir);
  const nlohmann::json run = ReadJson((dir / "run.json").string());
  const std::vector<TouchdownCheck> touchdowns = ReadTouchdownChecks((dir / "steps.csv").string());
  return JudgeRun(run, touchdowns,
                  [&] { return FirstBarrierBreach((dir / "trace.csv").string()); });
}

}  // namespace stonewalk
