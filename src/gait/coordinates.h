// Minimal coordinates for the gait optimiser. MuJoCo's free joint carries a quaternion
// (nq = 24) and a body-frame angular velocity; collocation wants one coordinate per
// degree of freedom whose time derivative is its velocity. The optimiser therefore
// uses c = [x, y, z, roll, pitch, yaw, 17 joints] (23 numbers, the base orientation
// R = Rz(yaw) Ry(pitch) Rx(roll)) with rates ċ and c̈, and converts them to MuJoCo's
// qpos, qvel, qacc for every model evaluation. Also the left/right relabelling of the
// gait (docs/method.md §2): model/symmetry.h's mirror plus the shift to the new stance foot.
#pragma once

#include <Eigen/Core>

#include "model/joint_map.h"

namespace stonewalk::gait {

constexpr int kCoordinates = 23;  // base position (3), roll-pitch-yaw (3), 17 joints
constexpr int kBaseRoll = 3;
constexpr int kBasePitch = 4;
constexpr int kBaseYaw = 5;
constexpr int kFirstJoint = 6;

// Index of `joint` in the coordinate vector.
constexpr int CoordinateOf(Joint joint) { return kFirstJoint + static_cast<int>(joint); }

using Coordinates = Eigen::Matrix<double, kCoordinates, 1>;

// ω_body = E(roll, pitch) · [roll, pitch, yaw]˙ for R = Rz Ry Rx.
Eigen::Matrix3d BodyRateMatrix(double roll, double pitch);

Eigen::VectorXd ToQpos(const JointMap& map, const Coordinates& c);
Eigen::VectorXd ToQvel(const JointMap& map, const Coordinates& c, const Coordinates& rate);
Eigen::VectorXd ToQacc(const JointMap& map, const Coordinates& c, const Coordinates& rate,
                       const Coordinates& acceleration);
// Inverses of ToQpos and ToQvel (pitch must stay away from ±π/2).
Coordinates FromQpos(const JointMap& map, const Eigen::VectorXd& qpos);
Coordinates FromQvel(const JointMap& map, const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel);

// The state after touchdown seen from the new stance foot: mirror through y = 0
// (model/symmetry.h), then shift by the step so that a swing sole landed at
// (step_length, −step_width) lands on the old stance sole's place (0, 0).
Coordinates RelabelPosition(const JointMap& map, const Coordinates& c, double step_length,
                            double step_width);
// Rates transform without the shift; `c` is the configuration before relabelling.
Coordinates RelabelRate(const JointMap& map, const Coordinates& c, const Coordinates& rate);

}  // namespace stonewalk::gait
