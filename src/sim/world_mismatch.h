// The simulated world apart from the controller's model (scenario [model] and
// [sensing]): ApplyModelMismatch changes the world's mjModel only, so the controller
// keeps planning with the nominal robot; SensedState gives the controller the state it
// would read through delayed, noisy sensors, as mjData of its own nominal model.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <random>
#include <vector>

#include "core/scenario.h"
#include "model/model.h"

namespace stonewalk {

// Scales the torso's mass and inertia, the springs' stiffness and every motor's torque
// limit (ctrlrange and forcerange), and sets the soles' sliding friction (the foot geoms
// have contact priority, so theirs is the contact's). Throws InputError naming `source`
// and the [model] key when the model lacks what the key changes.
void ApplyModelMismatch(const ModelMismatch& mismatch, const std::string& source, mjModel* world);

class SensedState {
 public:
  // `nominal`: the controller's model (the same scene). The noise is drawn from a
  // generator seeded with `seed`, so a run is repeatable.
  SensedState(const mjModel* nominal, const SensingSettings& settings, std::uint64_t seed);

  // Records the world's state of this control tick and returns the one the controller
  // reads: the state `latency_ticks` ticks ago (the oldest recorded until then), the
  // hinge angles and the pelvis orientation perturbed, with every derived quantity
  // (mj_forward) of the nominal model. No heap allocation after the constructor.
  const mjData* Sense(const mjData* world);

 private:
  const mjModel* model_;
  SensingSettings settings_;
  DataPtr data_;
  // Ring buffer of (time, qpos, qvel), latency_ticks + 1 deep.
  std::vector<double> times_;
  std::vector<std::vector<mjtNum>> qpos_, qvel_;
  int next_ = 0, recorded_ = 0;
  std::vector<int> hinge_qpos_;  // qpos addresses of the hinge joints
  int free_qpos_ = -1;           // the free joint's (the pelvis)
  std::mt19937_64 random_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace stonewalk
