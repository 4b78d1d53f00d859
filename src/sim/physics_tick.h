// Advancing MuJoCo through one control tick without computing a stage twice. A tick
// first reads the state (Forward: contacts, contact forces, M and the Jacobians of the
// current qpos/qvel under the previous ctrl), the controller then sets ctrl and the
// applied forces, and Step runs the tick's physics steps. The first step keeps the
// position and velocity stages Forward computed, which depend on neither ctrl nor the
// applied forces, and redoes actuation, acceleration, the constraint solve and the
// integration, so the state it reaches is bit-identical to mj_step's.
//
// One catch: MuJoCo's position stage renormalises the quaternions in qpos in place, and
// doing that twice (as Forward then mj_step did) can move the last bit. Step checks
// whether a second renormalisation would change qpos and, when it would (about one
// tick in ten), runs plain mj_step for that step.
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

namespace stonewalk {

class PhysicsTick {
 public:
  explicit PhysicsTick(const mjModel* m);

  // mj_step's state checks, then mj_forward.
  void Forward(mjData* d) const;

  // `substeps` physics steps after Forward and a change of ctrl / xfrc_applied. The
  // Euler and RK4 integrators take the shortcut; others run plain mj_step.
  void Step(mjData* d, int substeps);

  // Steps that took the shortcut so far.
  long shortcut_steps() const { return shortcut_steps_; }

 private:
  // True when renormalising qpos's quaternions again would leave every bit as it is.
  bool QuaternionsSettled(const mjData* d);

  const mjModel* m_;
  std::vector<mjtNum> qpos_;  // scratch for QuaternionsSettled
  long shortcut_steps_ = 0;
};

}  // namespace stonewalk
