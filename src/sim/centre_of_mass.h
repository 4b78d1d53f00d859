// The whole robot's centre of mass and centroidal angular momentum for a configuration,
// on a scratch mjData of its own (the planners' measurements; no heap allocation).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include "control/lip_step_planner.h"
#include "model/model.h"

namespace stonewalk {

class CentreOfMass {
 public:
  // body: the root of the subtree measured (the pelvis: the whole robot).
  CentreOfMass(const mjModel* m, int body);

  // The centre of mass (world xy) and its velocity for qpos, qvel; *height its world z.
  // Leaves the configuration's kinematics in data().
  ComState Measure(const double* qpos, const double* qvel, double* height);
  // The angular momentum about the centre of mass of the configuration qpos moving at the
  // velocity that takes `from` to `to` in `dt` seconds.
  Eigen::Vector3d AngularMomentum(const double* qpos, const double* from, const double* to,
                                  double dt);
  const mjData* data() const { return data_.get(); }

 private:
  const mjModel* model_;
  int body_;
  DataPtr data_;
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacobian_;
};

}  // namespace stonewalk
