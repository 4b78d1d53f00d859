// The interface between the run loop and a walking controller. A controller reads
// the simulated state through mjData (its adapter turns that into the quantities its
// maths needs), receives the step context, and fills one TickRecord per tick.
#pragma once

#include <mujoco/mujoco.h>

#include <nlohmann/json.hpp>
#include <string>

#include "sim/walk_types.h"

namespace stonewalk {

class Controller {
 public:
  virtual ~Controller() = default;
  // Name written to run.json.
  virtual std::string name() const = 0;
  // Its settings, written to run.json as controller_settings (null: none to report).
  virtual nlohmann::json settings() const { return nullptr; }
  // Computes the motor command for the current state; must never leave a
  // non-finite value in record.ctrl.
  virtual void Tick(const mjData* d, const StepContext& context, TickRecord& record) = 0;
};

}  // namespace stonewalk
