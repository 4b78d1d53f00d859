#include "suite/run_verdict.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "run_files/run_paths.h"
#include "run_files/trace_csv.h"

namespace stonewalk {
namespace {

using run_files::StepRow;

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
int StepAt(const std::vector<StepRow>& touchdowns, double t) {
  int step = 0;
  for (const StepRow& td : touchdowns) step += td.t <= t;
  return step;
}

// The run's QP failures, at the first qp_failure event (faults.events lists each kind once
// per step with its time).
RunVerdict QpFailures(const run_files::RunJson& run, int failures) {
  const std::string reason = std::to_string(failures) + " QP failures";
  for (const run_files::FaultRecord& event : run.fault_events()) {
    if (event.kind == "qp_failure") return Fail(reason, event.step, event.t);
  }
  return Fail(reason, std::nullopt, std::nullopt);
}

}  // namespace

RunVerdict JudgeRun(const run_files::RunJson& run, const std::vector<StepRow>& touchdowns,
                    const std::function<double()>& first_barrier_breach) {
  const std::string status = run.status();
  if (status != "completed") {
    if (const std::optional<run_files::RunFailure> failure = run.failure()) {
      return Fail(status + ": " + failure->reason, failure->step, failure->t);
    }
    return Fail(status, static_cast<int>(touchdowns.size()), run.simulated_time_s());
  }
  for (const StepRow& td : touchdowns) {
    if (!td.on_stone) {
      return Fail("touchdown of step " + std::to_string(td.step) + " not on its stone", td.step,
                  td.t);
    }
  }
  for (const StepRow& td : touchdowns) {
    if (!td.within_tolerance) {
      return Fail("touchdown of step " + std::to_string(td.step) + " outside the tolerance",
                  td.step, td.t);
    }
  }
  const int planned = run.counts().steps_planned;
  if (static_cast<int>(touchdowns.size()) < planned) {
    return Fail(
        std::to_string(touchdowns.size()) + " of " + std::to_string(planned) + " touchdowns",
        static_cast<int>(touchdowns.size()), std::nullopt);
  }
  if (const int failures = run.qp_failures(); failures > 0) return QpFailures(run, failures);
  const std::array<double, 4> barrier_min = run.barrier_min();
  for (size_t i = 0; i < barrier_min.size(); ++i) {
    const double h = barrier_min[i];  // NaN: the barrier was never active
    if (!(h < kBarrierFloor)) continue;
    const std::string reason = "barrier h" + std::to_string(i + 1) + " minimum " + Millimetres(h) +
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

double FirstBarrierBreach(const std::string& run_dir) {
  const run_files::TraceData trace =
      run_files::ReadTraceCsv(run_files::RunFilePath(run_dir, run_files::kTraceCsv));
  for (size_t row = 0; row < trace.rows(); ++row) {
    for (const std::vector<double>& h : trace.h) {
      if (std::isfinite(h[row]) && h[row] < kBarrierFloor) return trace.t[row];
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

RunVerdict JudgeRunDirectory(const std::string& run_dir) {
  using run_files::RunFilePath;
  const run_files::RunJson run =
      run_files::RunJson::Read(RunFilePath(run_dir, run_files::kRunJson));
  const std::vector<StepRow> touchdowns =
      run_files::ReadStepsCsv(RunFilePath(run_dir, run_files::kStepsCsv));
  return JudgeRun(run, touchdowns, [&] { return FirstBarrierBreach(run_dir); });
}

}  // namespace stonewalk
