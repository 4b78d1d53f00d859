// Scenario-level fault injection ([[inject]] in the scenario, core/scenario.h): writes
// each scripted value (NaN, an infinity or a number) into one qpos or qvel entry at
// its time, once, so the non-finite-state handling is exercised through the real run
// loop, with the real model and controller.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "core/scenario.h"

namespace stonewalk {

class FaultInjector {
 public:
  // Throws InputError (naming `source`) when an index lies outside the model's qpos or
  // qvel.
  FaultInjector(const mjModel* m, std::vector<Injection> injections, const std::string& source);

  // Writes every injection due at d->time that was not written yet; returns a
  // description of each ("qvel[6] = nan").
  std::vector<std::string> Apply(mjData* d);

 private:
  std::vector<Injection> injections_;  // in time order
  size_t next_ = 0;
};

}  // namespace stonewalk
