// The closed-loop simulation of one scenario: builds the course and the scene,
// simulates the robot under a controller at 1 kHz (physics at the model's timestep),
// applies the scenario's pushes and injections, tracks domains and touchdowns from the
// simulated contact, detects falls and missed stones, and writes scene.xml, stones.json,
// course.glb, trace.csv, timing.csv, steps.csv and run.json into a directory (through
// run_files/). Video and report are made from these files (or, for the video, beside the
// simulation by a RunObserver that sees the same values).
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "core/scenario.h"
#include "run_files/steps_csv.h"
#include "sim/controller.h"
#include "terrain/course.h"

namespace stonewalk {

// How a run ended (run.json "status"; the CLI's exit status follows from it).
enum class RunStatus { kCompleted, kFell, kMissedStone, kTimeout };
const char* ToString(RunStatus status);

// Sees a run while it is simulated (the run command renders its video meanwhile). Every
// call comes from the simulating thread, in simulated-time order.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // scene.xml and stones.json are in the run directory; `m` is the simulated model.
  virtual void OnStart(const mjModel* m) = 0;
  // A touchdown, as steps.csv will hold it; before the trace row of its tick.
  virtual void OnTouchdown(const run_files::StepRow& row) = 0;
  // A tick, right after its trace.csv row was written.
  virtual void OnTick(const mjData* d, const StepContext& context, const TickRecord& record) = 0;
};

struct RunSettings {
  std::string robot_xml;             // the robot's MJCF (models/durus/durus.xml)
  double control_period = 0.001;     // controller period [s] (1 kHz)
  double settle_time = 0.5;          // simulated time after the last touchdown [s]
  double time_per_step = 1.0;        // time budget per step before a timeout [s]
  double initial_time_budget = 2.0;  // extra budget for getting into the first step [s]
  double fall_height = 0.55;         // pelvis height below which the robot has fallen [m]
  // Called about every simulated 0.25 s with (time, steps done, steps planned).
  std::function<void(double, int, int)> progress;
  // Polled every tick; returning true stops the run (SIGINT/SIGTERM).
  std::function<bool()> interrupted;
  // When set (by `stonewalk bench`), called before and after every controller tick: the
  // number of heap allocations made so far (core/allocation_counter.h). The run then reports the
  // allocations per tick in run.json "control_tick".
  std::function<long()> allocation_count;
  // When set, sees the run as it is simulated; it must outlive SimulateRun.
  RunObserver* observer = nullptr;
};

// Builds the controller for a loaded scene model. The run loop owns the result.
using ControllerFactory =
    std::function<std::unique_ptr<Controller>(const mjModel* m, const terrain::Course& course)>;

struct RunOutcome {
  RunStatus status = RunStatus::kTimeout;
  nlohmann::json summary;  // the content written to run.json
};

// The course a scenario describes (start poses from the `stand` keyframe).
terrain::CourseSpec CourseSpecFor(const Scenario& scenario);

// Simulates `scenario` and writes the run files into `dir` (which must exist).
// Throws InputError for bad input (missing model file) before writing anything.
RunOutcome SimulateRun(const Scenario& scenario, const RunSettings& settings,
                       const ControllerFactory& make_controller, const std::string& dir);

}  // namespace stonewalk
