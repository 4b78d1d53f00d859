// Value types that carry the robot's measured state from the simulator to the
// controller: the joint-space dynamics M q̈ + H = B u + Jᵀλ (paper §II-B), the pose,
// Jacobian and J̇q̇ of the frames the outputs and barriers use (soles, pelvis, hips), and
// the contact wrench under each sole. Eigen only, so the controller never sees MuJoCo.
// Every dynamic-size member is sized once by the constructors below; refilling a sized
// object never allocates, which keeps the 1 kHz loop allocation-free.
#pragma once

#include <Eigen/Core>

namespace stonewalk {

// Joint-space dynamics at one instant: M q̈ + bias = B u + Jᵀλ.
struct RobotDynamics {
  RobotDynamics() = default;
  RobotDynamics(int nv, int nu)
      : M(Eigen::MatrixXd::Zero(nv, nv)),
        bias(Eigen::VectorXd::Zero(nv)),
        B(Eigen::MatrixXd::Zero(nv, nu)) {}

  Eigen::MatrixXd M;     // nv × nv mass matrix, joint armature included
  Eigen::VectorXd bias;  // H = C q̇ + G − (spring and damper forces), nv
  Eigen::MatrixXd B;     // nv × nu actuation: generalised force = B u, u = actuator forces
};

// A frame rigidly attached to one body: its world pose, its geometric Jacobian and J̇q̇.
// Velocities stack as [linear velocity of the frame origin; angular velocity], both in
// world coordinates, so [v; ω] = jacobian q̇ and [a; α] = jacobian q̈ + jdot_qdot.
struct FrameKinematics {
  FrameKinematics() = default;
  explicit FrameKinematics(int nv)
      : position(Eigen::Vector3d::Zero()),
        rotation(Eigen::Matrix3d::Identity()),
        jacobian(Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, nv)),
        jdot_qdot(Eigen::Matrix<double, 6, 1>::Zero()) {}

  Eigen::Vector3d position;                           // frame origin in world [m]
  Eigen::Matrix3d rotation;                           // columns: the frame's x, y, z axes in world
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian;  // 6 × nv, [linear; angular]
  Eigen::Matrix<double, 6, 1> jdot_qdot;              // J̇ q̇, [linear; angular]
};

// A sole site: origin at the sole centre, z along the sole normal, x toward the toe.
using SoleKinematics = FrameKinematics;

// The wrench the world exerts on one foot through its contacts, expressed in the sole
// frame about the sole centre. force.z() is the normal force (> 0 when pressed down).
struct ContactWrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // [N]
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // [N·m]
  int contacts = 0;                                  // contact points on the foot
};

// Everything the controller reads from the simulator at one control tick.
struct RobotState {
  RobotState() = default;
  RobotState(int nq, int nv, int nu)
      : qpos(Eigen::VectorXd::Zero(nq)),
        qvel(Eigen::VectorXd::Zero(nv)),
        dynamics(nv, nu),
        left_sole(nv),
        right_sole(nv),
        pelvis(nv),
        left_hip(nv),
        right_hip(nv) {}

  double time = 0.0;     // simulation time [s]
  Eigen::VectorXd qpos;  // nq: free base (position, quaternion w x y z), then joints
  Eigen::VectorXd qvel;  // nv: base linear (world), base angular (pelvis frame), joints
  RobotDynamics dynamics;
  SoleKinematics left_sole;
  SoleKinematics right_sole;
  FrameKinematics pelvis;     // pelvis body frame (the free joint's frame)
  FrameKinematics left_hip;   // origin: hip pitch joint anchor; axes: the thigh's
  FrameKinematics right_hip;  // origin: hip pitch joint anchor; axes: the thigh's
};

}  // namespace stonewalk
