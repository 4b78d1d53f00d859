// The stepping-stone criteria of a walking-controller run, from the files the run wrote:
// the run completes, every touchdown lands on its stone inside its ±2.5 cm window, no
// QP fails, no QP solution lies outside the torque limits before the clamp, no torque is
// non-finite, and every barrier stays at h ≥ −1 mm.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/json_file.h"
#include "core/scenario.h"
#include "model/model.h"
#include "run_files/run_json.h"
#include "run_files/run_paths.h"
#include "run_files/steps_csv.h"
#include "sim/run_loop.h"
#include "sim/walking_controller.h"
#include "support/scratch.h"

namespace stonewalk::test {

// run.json recorded no non_finite_torque fault: FaultMonitor::SendTorque replaces such a
// torque by 0 before MuJoCo (and trace.csv) see it, so only the fault tells.
inline void ExpectNoNonFiniteTorque(const nlohmann::json& run) {
  ASSERT_TRUE(run["faults"]["events"].is_array()) << run["faults"].dump();
  EXPECT_FALSE(run["faults"]["ticks"].contains("non_finite_torque")) << run["faults"].dump();
  for (const nlohmann::json& event : run["faults"]["events"]) {
    EXPECT_NE(event["kind"], "non_finite_torque") << event.dump();
  }
}

// The QP's torques were inside their limits on every tick before the clamp to them.
inline void ExpectNoClampedTorque(const nlohmann::json& run) {
  ASSERT_TRUE(run["qp"]["torque_clamped_ticks"].is_number()) << run["qp"].dump();
  EXPECT_EQ(run["qp"]["torque_clamped_ticks"].get<int>(), 0)
      << "largest excess " << run["qp"]["max_torque_excess_nm"] << " N·m";
}

// Simulates `scenario` for `count` steps into a fresh scratch directory `name` and checks
// the criteria above; with `run_json`, also gives back run.json.
inline void ExpectEveryStepOnItsStone(Scenario scenario, const std::string& name, int count,
                                      nlohmann::json* run_json = nullptr) {
  scenario.walk.steps = count;
  RunSettings settings;
  settings.robot_xml = DefaultModelPath();
  const std::filesystem::path dir = FreshScratchDir("stones-" + name);
  const RunOutcome outcome =
      SimulateRun(scenario, settings, WalkingControllerFactory(scenario), dir.string());
  EXPECT_EQ(outcome.status, RunStatus::kCompleted) << outcome.summary["failure"].dump();

  const std::vector<run_files::StepRow> steps =
      run_files::ReadStepsCsv(run_files::RunFilePath(dir.string(), run_files::kStepsCsv));
  EXPECT_EQ(steps.size(), static_cast<size_t>(count));
  for (size_t i = 0; i < steps.size(); ++i) {
    EXPECT_LE(std::abs(steps[i].length_error), 0.025) << "step " << i;
    EXPECT_LE(std::abs(steps[i].width_error), 0.025) << "step " << i;
    EXPECT_TRUE(steps[i].on_stone) << "step " << i;
  }
  const std::string run_path = run_files::RunFilePath(dir.string(), run_files::kRunJson);
  const nlohmann::json run = ReadJson(run_path);
  const run_files::RunJson summary(run, run_path);
  EXPECT_EQ(summary.qp_failures(), 0);
  ExpectNoClampedTorque(run);
  ExpectNoNonFiniteTorque(run);
  const std::array<double, 4> barrier_min = summary.barrier_min();
  for (size_t i = 0; i < barrier_min.size(); ++i) {
    ASSERT_FALSE(std::isnan(barrier_min[i])) << "h" << i + 1 << " never active";
    EXPECT_GE(barrier_min[i], -1e-3) << "h" << i + 1;
  }
  std::filesystem::remove_all(dir);
  if (run_json != nullptr) *run_json = run;
}

}  // namespace stonewalk::test
