// Real run directories, simulated here, read back through every reader: the run_files
// readers, the report's, the renderer's and the suite's. A file, column or run.json key
// that the run stops writing (or writes otherwise) while a reader still needs it fails
// here, as the report's "falls" once did (it read a key no run wrote).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "core/scenario.h"
#include "model/model.h"
#include "render/run_files.h"
#include "report/metrics.h"
#include "report/run_data.h"
#include "run_files/run_json.h"
#include "run_files/run_paths.h"
#include "run_files/steps_csv.h"
#include "run_files/stones_json.h"
#include "run_files/timing_csv.h"
#include "run_files/trace_csv.h"
#include "sim/run_loop.h"
#include "sim/walking_controller.h"
#include "suite/run_verdict.h"
#include "support/scratch.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

// Simulates `scenario` into a fresh scratch directory `name`.
fs::path Simulate(const Scenario& scenario, const std::string& name) {
  RunSettings settings;
  settings.robot_xml = DefaultModelPath();
  const fs::path dir = test::FreshScratchDir(name);
  SimulateRun(scenario, settings, WalkingControllerFactory(scenario), dir.string());
  return dir;
}

std::string File(const fs::path& dir, const char* name) {
  return run_files::RunFilePath(dir.string(), name);
}

TEST(RealRun, TheRunFilesReadBackThroughTheModule) {
  Scenario scenario = LoadScenario("case1");
  scenario.walk.steps = 3;
  scenario.pushes.push_back(Push{0.6, {0.0, 40.0, 0.0}, 0.05});
  const fs::path dir = Simulate(scenario, "run_files_real_walk");

  const run_files::RunJson run = run_files::RunJson::Read(File(dir, run_files::kRunJson));
  const run_files::TraceData trace = run_files::ReadTraceCsv(File(dir, run_files::kTraceCsv));
  const run_files::TimingData timing = run_files::ReadTimingCsv(File(dir, run_files::kTimingCsv));
  const std::vector<run_files::StepRow> steps =
      run_files::ReadStepsCsv(File(dir, run_files::kStepsCsv));
  const terrain::Course course = run_files::ReadStonesJson(File(dir, run_files::kStonesJson));

  EXPECT_EQ(run.scenario(), "case1");
  EXPECT_EQ(run.seed(), static_cast<std::int64_t>(scenario.terrain.seed));
  EXPECT_EQ(run.vd(), scenario.walk.speed);
  EXPECT_EQ(run.render().width, scenario.render.width);
  const run_files::RunCounts counts = run.counts();
  EXPECT_EQ(counts.steps_planned, 3);
  EXPECT_EQ(static_cast<int>(course.stones.size()), counts.steps_planned);
  EXPECT_EQ(static_cast<int>(steps.size()), counts.touchdowns);
  EXPECT_EQ(static_cast<int>(trace.rows()), counts.ticks);
  EXPECT_EQ(timing.rows(), trace.rows());
  EXPECT_EQ(timing.t, trace.t);
  EXPECT_EQ(trace.shape.nq, 24);
  EXPECT_EQ(trace.shape.nv, 23);
  EXPECT_EQ(trace.shape.nu, 15);
  EXPECT_NEAR(run.simulated_time_s(), trace.t.back() + 0.001, 1e-9) << "a tick after the last row";
  EXPECT_EQ(run.failure().has_value(), run.status() != "completed");
  run.barrier_min();
  run.qp_failures();
  bool pushed = false;
  for (const run_files::FaultRecord& event : run.fault_events()) pushed |= event.kind == "push";
  EXPECT_TRUE(pushed);
  ASSERT_EQ(run.timings().size(), 2u);
  EXPECT_EQ(run.timings()[1].first, "simulate_wall_s");
  fs::remove_all(dir);
}

// A run that falls (a NaN velocity at 0.3 s) and one that walks, through the report, the
// renderer and the suite's verdict.
TEST(RealRun, ReportRendererAndSuiteReadWhatTheRunWrote) {
  Scenario walking = LoadScenario("flat");
  walking.walk.steps = 2;
  Scenario falling = walking;
  falling.injections.push_back(Injection{0.3, "qvel", 6, std::nan("")});
  for (const Scenario& scenario : {walking, falling}) {
    const bool falls = !scenario.injections.empty();
    SCOPED_TRACE(falls ? "falling" : "walking");
    const fs::path dir = Simulate(scenario, falls ? "run_files_real_fall" : "run_files_real_flat");
    const run_files::RunJson run = run_files::RunJson::Read(File(dir, run_files::kRunJson));
    EXPECT_EQ(run.status(), falls ? "fell" : "completed");

    const RunData data = ReadRunData(dir.string());
    const RunMetrics metrics = ComputeMetrics(data);
    EXPECT_EQ(data.info.status, run.status());
    EXPECT_EQ(metrics.falls, falls ? 1 : 0);
    EXPECT_EQ(metrics.planned_steps, 2);
    EXPECT_EQ(metrics.failure_reason, falls ? run.failure()->reason : "");
    EXPECT_EQ(data.figures.qp_solve_us.size(),
              static_cast<size_t>(std::count_if(data.qp_status.begin(), data.qp_status.end(),
                                                [](const auto& s) { return s != "none"; })));

    const RunFiles files = LoadRun(dir.string());
    EXPECT_EQ(files.title, RunTitle(run.scenario(), run.seed()));
    EXPECT_EQ(files.format.fps, scenario.render.fps);
    EXPECT_EQ(files.touchdowns.size(), data.steps.size());

    const RunVerdict verdict = JudgeRunDirectory(dir.string());
    EXPECT_EQ(verdict.passed, !falls) << verdict.reason;
    if (falls) {
      EXPECT_EQ(verdict.reason, "fell: " + run.failure()->reason);
    }
    fs::remove_all(dir);
  }
}

}  // namespace
}  // namespace stonewalk
