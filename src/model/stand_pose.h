// Numerical solution of the `stand` keyframe: both soles flat
// on z = 0 at (0, +-stance_width/2), torso and pelvis upright, knees bent by
// `knee_bend` with the thigh and shin symmetric about the vertical (hip pitch =
// ankle pitch = -knee_bend / 2), each spring at the compression that carries half the
// weight above it. Newton's method on the pelvis position and hip roll matches the
// left sole to its target; the right leg is the mirror image.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>

namespace stonewalk {

struct StandPoseOptions {
  double knee_bend = 0.4;       // knee pitch (rad); hips and ankles take -knee_bend / 2
  double stance_width = 0.233;  // lateral distance between the sole centres (m)
  double tolerance = 1e-10;     // sole position error at convergence (m)
};

// Returns qpos (size nq). Throws std::runtime_error if Newton's method does not converge.
Eigen::VectorXd SolveStandPose(const mjModel* model, const StandPoseOptions& options = {});

// Static spring compression (m) when each spring carries half the weight above it.
double StaticSpringCompression(const mjModel* model);

}  // namespace stonewalk
