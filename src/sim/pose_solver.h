// Whole-body poses by inverse kinematics on the model, for the planned references: the
// stance sole where it is, the swing sole, the centre of mass (xy) and the pelvis height
// as asked, the pelvis upright, the waist and the springs set. Damped least squares on a
// scratch mjData of its own, each pose starting from the last one.
//
// The solve can stop after any number of iterations and go on later (Iterate), so that
// a controller can spread a reference's poses over several control ticks; the result
// does not depend on how the iterations were split.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>

#include "control/virtual_constraints.h"
#include "core/robot_state.h"
#include "model/model.h"
#include "model/mujoco_adapter.h"

namespace stonewalk {

// The planned motion at one sample of a reference.
struct PoseTarget {
  Eigen::Vector3d swing_position;
  Eigen::Matrix3d swing_rotation;
  Eigen::Vector2d com;             // centre of mass, world xy [m]
  double pelvis_height = 0.0;      // pelvis origin above the stance sole [m]
  double waist_pitch = 0.0;        // [rad]
  std::array<double, 2> spring{};  // each spring's compression, by Foot [m]
};

// The outputs of a solved pose: the single-support outputs and δp_hip.
struct PoseOutputs {
  Eigen::Matrix<double, kOutputRowCount, 1> value;
  double hip = 0.0;
};

class PoseSolver {
 public:
  // max_iterations per pose; joint_limit_margin [rad] keeps every limited hinge that far
  // inside its range.
  PoseSolver(const mjModel* m, const VirtualConstraints& constraints, int max_iterations,
             double joint_limit_margin);

  // The next pose starts from this configuration (nq values).
  void StartFrom(const double* qpos);
  // Begins a pose: `stance` stays at stance_sole's position and rotation.
  void Begin(Foot stance, const SoleKinematics& stance_sole, const PoseTarget& target);
  // Runs at most `budget` iterations of the pose begun last; returns how many it ran.
  // done() once the error is below 1e-7, has not fallen for kStallIterations iterations
  // (a target out of the joints' reach), or max_iterations have run.
  int Iterate(int budget);
  bool done() const { return done_; }
  // The outputs of the finished pose (forward dynamics at rest on the scratch data).
  PoseOutputs Finish();
  // The scratch configuration (nq values): the last pose.
  const double* qpos() const { return data_->qpos; }

  static constexpr int kVariables = 18;  // the free base and the 12 actuated leg joints
  // Task rows: stance sole pose, swing sole pose, pelvis orientation, centre of mass xy,
  // pelvis height.
  static constexpr int kTaskRows = 18;

 private:
  using RowMajor3 = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>;
  // One damped-least-squares iteration; false once converged (nothing changed).
  bool Step();

  const mjModel* model_;
  VirtualConstraints constraints_;
  MujocoAdapter adapter_;
  DataPtr data_;
  RobotState state_;
  ActualOutputs outputs_;
  int max_iterations_;
  double joint_limit_margin_;
  std::array<int, kVariables> dofs_;
  // The pose in progress.
  Foot stance_ = Foot::kLeft;
  Eigen::Vector3d stance_position_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d stance_rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d upright_ = Eigen::Matrix3d::Identity();
  PoseTarget target_;
  int iterations_ = 0;
  double last_error_ = 0.0;     // the task error's norm at the last iteration
  int stalled_iterations_ = 0;  // iterations in a row that did not lower it
  static constexpr int kStallIterations = 3;
  bool done_ = true;
  // Site/body Jacobians (3 × nv), the task Jacobian and error, J Jᵀ + λ²I and its
  // factorisation, the step and its qvel-sized form.
  RowMajor3 position_jacobian_, rotation_jacobian_;
  Eigen::MatrixXd task_jacobian_, jjt_;
  Eigen::VectorXd task_error_, dls_solution_, step_, dq_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
};

}  // namespace stonewalk
