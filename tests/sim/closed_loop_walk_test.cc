// The walking controller (sim/walking_controller.h) with its default, planned reference
// in the run loop on the built-in `flat` course (whose own [controller] picks the gait:
// tests/sim/gait_walk_test.cc), from the run's own files: gait initiation from standing on the
// platform under the CLF-ECBF-QP lifts the left foot and lands it inside the window of stone 0; a
// two-step walk completes inside its windows with no QP failure; a 20-step walk keeps the
// nominal gait's speed, step length and width and settles into a limit cycle;
// a controller whose
// torque limit cannot hold the robot up reports infeasible QPs and never exceeds it; a
// three-step walk makes no heap allocation in any tick after the first (the control-tick budget),
// nor does the hand-over to the optimised gait and its ticks (reference = kGait).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>

#include "core/allocation_counter.h"
#include "core/json_file.h"
#include "core/scenario.h"
#include "model/model.h"
#include "run_checks.h"
#include "run_files/steps_csv.h"
#include "run_files/trace_csv.h"
#include "sim/run_loop.h"
#include "sim/walking_controller.h"
#include "support/scratch.h"

namespace stonewalk {
namespace {

std::string FreshDir(const std::string& name) { return test::FreshScratchDir(name).string(); }

// Simulates the built-in `flat` course for `steps` steps into the fresh directory `name`
// under `make` (the walking controller when empty).
struct FlatRun {
  RunOutcome outcome;
  std::string dir;
};
FlatRun RunFlat(int steps, const std::string& name, ControllerFactory make = {}) {
  Scenario scenario = LoadScenario("flat");
  scenario.walk.steps = steps;
  RunSettings settings;
  settings.robot_xml = DefaultModelPath();
  if (!make) make = WalkingControllerFactory(scenario);
  FlatRun run;
  run.dir = FreshDir(name);
  run.outcome = SimulateRun(scenario, settings, make, run.dir);
  return run;
}

TEST(WalkingController, StartsFromStandingAndLandsStepZeroInsideItsWindow) {
  const FlatRun run = RunFlat(1, "walk_start");
  const RunOutcome& outcome = run.outcome;
  const std::string& dir = run.dir;
  const RunSettings settings;
  const Scenario scenario = LoadScenario("flat");
  const run_files::TraceData trace = run_files::ReadTraceCsv(dir + "/trace.csv");
  const WalkingControllerSettings defaults = DefaultWalkingControllerSettings();
  const double shift_time = defaults.initiation_shift + defaults.initiation_settle;

  const std::vector<run_files::StepRow> steps = run_files::ReadStepsCsv(dir + "/steps.csv");
  ASSERT_EQ(steps.size(), 1u) << outcome.summary.dump();
  const double t_touchdown = steps[0].t;

  // Up to the touchdown of step 0: stance right, every QP solved, the robot up.
  size_t liftoff = trace.rows();
  int failures = 0;
  double min_pelvis = 1e9, v_max = 0.0;
  for (size_t i = 0; i < trace.rows(); ++i) {
    if (trace.t[i] >= t_touchdown) break;
    if (trace.domain[i] == "ss" && liftoff == trace.rows()) liftoff = i;
    EXPECT_EQ(trace.stance[i], "right") << "row " << i;
    failures += trace.qp_status[i] != "ok";
    EXPECT_TRUE(std::isfinite(trace.V[i]) && std::isfinite(trace.delta[i]));
    v_max = std::max(v_max, trace.V[i]);
    min_pelvis = std::min(min_pelvis, trace.qpos_row(i)[2]);
  }
  ASSERT_LT(liftoff, trace.rows())
      << "the left foot never unloaded; run " << outcome.summary.dump();
  const double t_liftoff = trace.t[liftoff];
  const double length_error = steps[0].length_error;
  const double width_error = steps[0].width_error;
  std::printf(
      "start sequence: lift-off of the left foot at %.3f s, touchdown at %.3f s with"
      " length error %+.1f mm, width error %+.1f mm; before it V max %.3g, QP failures"
      " %d, min pelvis height %.3f m\n",
      t_liftoff, t_touchdown, 1e3 * length_error, 1e3 * width_error, v_max, failures, min_pelvis);
  EXPECT_EQ(failures, 0);
  // The guard fires during the shift, not at once (the robot stood first).
  EXPECT_GT(t_liftoff, 0.3 * shift_time);
  EXPECT_LT(t_liftoff, shift_time + 0.2);
  EXPECT_GT(min_pelvis, settings.fall_height + 0.2);
  // Step 0: the left sole, on stone 0, inside its ±tolerance window (the run loop's score).
  EXPECT_EQ(steps[0].foot, Foot::kLeft);
  EXPECT_TRUE(steps[0].on_stone);
  EXPECT_TRUE(steps[0].within_tolerance);
  EXPECT_LE(std::abs(length_error), scenario.terrain.tolerance);
  EXPECT_LE(std::abs(width_error), scenario.terrain.tolerance);
}

TEST(WalkingController, WalksTwoStepsInsideTheirWindowsWithoutQpFailure) {
  const FlatRun run = RunFlat(2, "walk_two");
  const RunOutcome& outcome = run.outcome;
  const std::string& dir = run.dir;
  EXPECT_EQ(outcome.status, RunStatus::kCompleted) << outcome.summary.dump();
  const std::vector<run_files::StepRow> steps = run_files::ReadStepsCsv(dir + "/steps.csv");
  ASSERT_EQ(steps.size(), 2u);
  for (size_t i = 0; i < steps.size(); ++i) {
    EXPECT_TRUE(steps[i].within_tolerance) << "step " << i;
    EXPECT_TRUE(steps[i].on_stone) << "step " << i;
  }
  // Single support lasts about the planned 0.55 s (the sole lands on time).
  const double swing = steps[1].t - steps[0].t;
  EXPECT_GT(swing, 0.45);
  EXPECT_LT(swing, 0.75);
  const run_files::TraceData trace = run_files::ReadTraceCsv(dir + "/trace.csv");
  for (size_t i = 0; i < trace.rows(); ++i) {
    ASSERT_EQ(trace.qp_status[i], "ok") << "row " << i;
  }
}

TEST(WalkingController, WalksTwentyStepsAtTheNominalSpeedLengthAndWidth) {
  const FlatRun run = RunFlat(20, "walk_twenty");
  ASSERT_EQ(run.outcome.status, RunStatus::kCompleted) << run.outcome.summary.dump();
  const std::vector<run_files::StepRow> steps = run_files::ReadStepsCsv(run.dir + "/steps.csv");
  ASSERT_EQ(steps.size(), 20u);
  // Measured from the simulated touchdowns: sole-to-sole length and width per step, and
  // the speed as the distance the landing soles advanced over the time between them.
  double length = 0.0, width = 0.0, advance = 0.0;
  for (size_t i = 0; i < steps.size(); ++i) {
    length += steps[i].length;
    width += steps[i].width;
    if (i > 0) advance += steps[i].length;
    EXPECT_TRUE(steps[i].on_stone) << "step " << i;
  }
  const double n = static_cast<double>(steps.size());
  const double elapsed = steps.back().t - steps.front().t;
  EXPECT_NEAR(length / n, 0.366, 0.015);
  EXPECT_NEAR(width / n, 0.233, 0.015);
  EXPECT_NEAR(advance / elapsed, 0.6, 0.03);

  const nlohmann::json summary = ReadJson(run.dir + "/run.json");
  EXPECT_EQ(summary["qp"]["failures"].get<int>(), 0);
  test::ExpectNoClampedTorque(summary);
  test::ExpectNoNonFiniteTorque(summary);
  // Settled: the touchdown pose changes by less than 3 cm / 0.03 rad from the same
  // foot's last touchdown over the last five steps, well below the first change.
  const std::vector<double> change =
      summary["limit_cycle"]["touchdown_pose_change"].get<std::vector<double>>();
  ASSERT_EQ(change.size(), 18u);
  const double recent = *std::max_element(change.end() - 5, change.end());
  EXPECT_LT(recent, 0.03);
  EXPECT_LT(recent, change.front());
}

TEST(WalkingController, AnInadmissibleContactGivesInfeasibleQpsAndBoundedTorques) {
  // A centre-of-pressure region of negative width admits no wrench with a positive normal
  // force, so every QP with a loaded sole is infeasible; the fallback QP must still give
  // finite torques within their limit before the clamp, and the run must report the fault.
  const WalkingControllerSettings defaults = DefaultWalkingControllerSettings();
  const ControllerFactory broken = [defaults](const mjModel* m, const terrain::Course&) {
    WalkingControllerSettings s = defaults;
    s.controller.qp.contact.cop_half_width = -0.01;
    return std::unique_ptr<Controller>(std::make_unique<WalkingController>(m, s));
  };
  const FlatRun run = RunFlat(1, "walk_inadmissible", broken);
  const RunOutcome& outcome = run.outcome;
  const std::string& dir = run.dir;
  EXPECT_GT(outcome.summary["qp"]["failures"].get<int>(), 0);
  bool reported = false;
  for (const auto& e : outcome.summary["faults"]["events"]) {
    if (e["kind"] == "qp_failure") {
      reported = true;
      EXPECT_EQ(e["detail"], "infeasible");
    }
  }
  EXPECT_TRUE(reported) << outcome.summary["faults"].dump();
  const nlohmann::json written = ReadJson(dir + "/run.json");
  test::ExpectNoClampedTorque(written);
  test::ExpectNoNonFiniteTorque(written);
}

// Heap allocations of a controller's ticks, counted around each Tick as the run loop
// counts them for `stonewalk bench` (allocations_per_tick).
struct TickAllocations {
  long ticks = 0;
  long first_tick = 0;   // construction-time sizing may happen here
  long later_ticks = 0;  // every tick after the first
  long allocating_ticks = 0;
  double first_allocating_time = -1.0;  // of the earliest later tick that allocated [s]
};

class AllocationCountingController : public Controller {
 public:
  AllocationCountingController(std::unique_ptr<Controller> inner, TickAllocations* counts)
      : inner_(std::move(inner)), counts_(counts) {}
  std::string name() const override { return inner_->name(); }
  void Tick(const mjData* d, const StepContext& context, TickRecord& record) override {
    const long before = HeapAllocations();
    inner_->Tick(d, context, record);
    const long made = HeapAllocations() - before;
    if (counts_->ticks++ == 0) {
      counts_->first_tick = made;
      return;
    }
    counts_->later_ticks += made;
    if (made > 0 && counts_->allocating_ticks++ == 0) counts_->first_allocating_time = d->time;
  }

 private:
  std::unique_ptr<Controller> inner_;
  TickAllocations* counts_;
};

TEST(WalkingController, TicksAfterTheFirstDoNotAllocate) {
  // Three steps plan every kind of reference at its domain switch: the start, swings
  // after the start and after a load, loads, and the stop after the last stone.
  // Construction allocates (it sizes every buffer) and is not counted; the first tick
  // may allocate too (lazily sized state; today it makes none). Every later tick, those
  // switches included, must not.
  TickAllocations counts;
  const ControllerFactory counted = [&counts](const mjModel* m, const terrain::Course&) {
    return std::unique_ptr<Controller>(std::make_unique<AllocationCountingController>(
        std::make_unique<WalkingController>(m), &counts));
  };
  const FlatRun run = RunFlat(3, "walk_allocations", counted);
  ASSERT_EQ(run.outcome.status, RunStatus::kCompleted) << run.outcome.summary.dump();
  std::printf("%ld ticks: %ld allocations in the first, %ld in %ld later ticks\n", counts.ticks,
              counts.first_tick, counts.later_ticks, counts.allocating_ticks);
  EXPECT_GT(counts.ticks, 2000);
  EXPECT_EQ(counts.later_ticks, 0)
      << counts.allocating_ticks
      << " ticks allocated, the first at t = " << counts.first_allocating_time << " s";
}

TEST(WalkingController, GaitModeTicksAfterTheFirstDoNotAllocate) {
  // The hand-over to the optimised gait (reference = kGait), its domains and the planned
  // stop after the last stone (the switch from the gait back to planned references).
  WalkingControllerSettings settings = DefaultWalkingControllerSettings();
  settings.reference = ReferenceKind::kGait;
  TickAllocations counts;
  const ControllerFactory counted = [&counts, settings](const mjModel* m, const terrain::Course&) {
    return std::unique_ptr<Controller>(std::make_unique<AllocationCountingController>(
        std::make_unique<WalkingController>(m, settings), &counts));
  };
  const FlatRun run = RunFlat(3, "walk_gait_allocations", counted);
  const std::vector<run_files::StepRow> steps = run_files::ReadStepsCsv(run.dir + "/steps.csv");
  ASSERT_GE(steps.size(), 2u) << run.outcome.summary.dump();  // the gait tracked a step
  EXPECT_GT(counts.ticks, 2000);
  EXPECT_EQ(counts.later_ticks, 0)
      << counts.allocating_ticks
      << " ticks allocated, the first at t = " << counts.first_allocating_time << " s";
}

TEST(WalkingController, LibraryModeTicksAfterTheFirstDoNotAllocate) {
  // reference = kLibrary: at every gait step's touchdown the gait and its balance tables
  // are interpolated from the library into buffers sized at construction.
  WalkingControllerSettings settings = DefaultWalkingControllerSettings();
  settings.reference = ReferenceKind::kLibrary;
  settings.controller.step_barriers = false;
  TickAllocations counts;
  const ControllerFactory counted = [&counts, settings](const mjModel* m, const terrain::Course&) {
    return std::unique_ptr<Controller>(std::make_unique<AllocationCountingController>(
        std::make_unique<WalkingController>(m, settings), &counts));
  };
  const FlatRun run = RunFlat(5, "walk_library_allocations", counted);
  const std::vector<run_files::StepRow> steps = run_files::ReadStepsCsv(run.dir + "/steps.csv");
  ASSERT_GE(steps.size(), 4u) << run.outcome.summary.dump();  // two library steps landed
  EXPECT_GT(counts.ticks, 3000);
  EXPECT_EQ(counts.later_ticks, 0)
      << counts.allocating_ticks
      << " ticks allocated, the first at t = " << counts.first_allocating_time << " s";
}

}  // namespace
}  // namespace stonewalk
