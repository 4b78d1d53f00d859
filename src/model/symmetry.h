// Left/right relabelling of the robot's state through the sagittal plane y = 0.
// The HZD controller and the gait optimiser design one step (say, left stance) and
// obtain the other by mirroring: the legs swap, every roll and yaw angle changes
// sign, pitch angles and spring compressions keep theirs, and the floating base is
// reflected (y -> -y, quaternion (w, x, y, z) -> (w, -x, y, -z), angular velocity
// (x, y, z) -> (-x, y, -z), which holds in both the world and the body frame).
// Mirroring twice is the identity. This header does not include mujoco.h.
#pragma once

#include <Eigen/Core>

#include "model/joint_map.h"

namespace stonewalk {

// Mirrored generalised positions (size map.nq).
Eigen::VectorXd MirrorQpos(const JointMap& map, const Eigen::VectorXd& qpos);

// Mirrored generalised velocities (size map.nv); also valid for accelerations and
// generalised forces.
Eigen::VectorXd MirrorQvel(const JointMap& map, const Eigen::VectorXd& qvel);

// Mirrored actuator commands (size kActuatorCount, actuator order).
Eigen::VectorXd MirrorCtrl(const Eigen::VectorXd& ctrl);

// The joint that `joint` becomes under mirroring (left <-> right, waist unchanged).
Joint MirrorJoint(Joint joint);

// +1 for pitch and spring joints, -1 for roll and yaw joints.
double MirrorSign(Joint joint);

}  // namespace stonewalk
