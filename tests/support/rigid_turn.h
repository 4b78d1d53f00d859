// Turns the whole robot rigidly: its free body (qpos[0..6]) rotated by `rotation` about the
// world point `pivot`, as a sole tipping or twisting on its stone turns everything on it.
// The joints keep their angles; call mj_forward afterwards.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace stonewalk::test {

inline void TurnFreeBodyAbout(mjData* d, const Eigen::Vector3d& pivot,
                              const Eigen::Quaterniond& rotation) {
  Eigen::Map<Eigen::Vector3d> root(d->qpos);
  root = pivot + rotation * (Eigen::Vector3d(root) - pivot);
  const Eigen::Quaterniond q =
      rotation * Eigen::Quaterniond(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6]);
  d->qpos[3] = q.w(), d->qpos[4] = q.x(), d->qpos[5] = q.y(), d->qpos[6] = q.z();
}

}  // namespace stonewalk::test
