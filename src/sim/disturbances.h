// The disturbances a scenario scripts on a run, applied through one place: pushes
// ([[push]]: a world-frame force on the pelvis for a while) and fault injections
// ([[inject]]: a value, NaN and infinities too, written into one qpos or qvel entry once, so
// the fault handling is exercised through the real run loop). Each one applied is recorded
// as a fault event ("push", "injection") in run.json.
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

#include "core/scenario.h"
#include "sim/fault_monitor.h"

namespace stonewalk {

class Disturbances {
 public:
  // Throws InputError (naming the scenario's file) when an injection's index lies outside
  // the model's qpos or qvel.
  Disturbances(const mjModel* m, const Scenario& scenario);

  // At the start of a tick: writes every injection due at d->time that was not written yet.
  void InjectDue(mjData* d, FaultMonitor& faults, int step);

  // Before the tick's physics steps: the pelvis force of the pushes active at d->time (zero
  // when none is).
  void ApplyPushes(mjData* d, FaultMonitor& faults, int step) const;

 private:
  int pelvis_ = -1;
  std::vector<Push> pushes_;
  std::vector<Injection> injections_;  // in time order
  size_t next_injection_ = 0;
};

}  // namespace stonewalk
