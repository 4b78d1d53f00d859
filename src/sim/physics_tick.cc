#include "sim/physics_tick.h"

#include <algorithm>

namespace stonewalk {

PhysicsTick::PhysicsTick(const mjModel* m) : m_(m), qpos_(static_cast<size_t>(m->nq)) {}

void PhysicsTick::Forward(mjData* d) const {
  mj_checkPos(m_, d);
  mj_checkVel(m_, d);
  mj_forward(m_, d);
}

bool PhysicsTick::QuaternionsSettled(const mjData* d) {
  std::copy_n(d->qpos, m_->nq, qpos_.data());
  mj_normalizeQuat(m_, qpos_.data());
  return std::equal(qpos_.begin(), qpos_.end(), d->qpos);
}

void PhysicsTick::Step(mjData* d, int substeps) {
  if (substeps < 1) return;
  const int integrator = m_->opt.integrator;
  const bool shortcut =
      (integrator == mjINT_EULER || integrator == mjINT_RK4) && QuaternionsSettled(d);
  if (shortcut) {
    // mj_step without the position and velocity stages Forward computed for this very
    // qpos and qvel.
    ++shortcut_steps_;
    mj_forwardSkip(m_, d, mjSTAGE_VEL, 0);
    mj_checkAcc(m_, d);
    if (integrator == mjINT_EULER) {
      mj_Euler(m_, d);
    } else {
      mj_RungeKutta(m_, d, 4);
    }
  } else {
    mj_step(m_, d);
  }
  for (int s = 1; s < substeps; ++s) mj_step(m_, d);
}

}  // namespace stonewalk
