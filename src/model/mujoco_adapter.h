// The one place where MuJoCo's data becomes the controller's Eigen quantities: the
// dynamics M, H, B of M q̈ + H = B u + Jᵀλ, the pose, Jacobian and J̇q̇ of
// the soles, pelvis and hips, and the contact wrench under each sole. J̇q̇ is exact: it
// is the frame's acceleration at q̈ = 0 without gravity, propagated from MuJoCo's
// cdof_dot along the kinematic tree. All buffers are sized in the constructor; Update
// never allocates.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <vector>

#include "core/robot_state.h"

namespace stonewalk {

class MujocoAdapter {
 public:
  // Looks up the sites left_sole/right_sole, the body pelvis and the joints
  // left_hip_pitch/right_hip_pitch; throws InputError naming the first one missing.
  explicit MujocoAdapter(const mjModel* model);

  // A state sized for this model (allocates; call once, then reuse it with Update).
  RobotState MakeState() const;

  // Fills every field of *state from data. Requires the position and velocity stages
  // (mj_step1, or mj_fwdPosition and mj_fwdVelocity) to have run.
  void Update(const mjData* data, RobotState* state);

  // The parts of Update, for callers that need only some of it.
  void ComputeDynamics(const mjData* data, RobotDynamics* dynamics) const;
  void ComputeKinematics(const mjData* data, RobotState* state);
  // The world's wrench on the body carrying the site, in the site frame about its origin,
  // from data's last constraint solve (after mj_forward or mj_step2; after mj_step1 the
  // contacts are new and their forces not yet solved).
  void ComputeContactWrench(const mjData* data, int site, ContactWrench* wrench) const;

  int left_sole_site() const { return left_sole_site_; }
  int right_sole_site() const { return right_sole_site_; }

 private:
  // Fills *frame for the frame at world point `point` with world rotation `rotation`
  // (row-major 3×3, MuJoCo's layout) attached to `body`.
  void ComputeFrame(const mjData* data, int body, const mjtNum* point, const mjtNum* rotation,
                    FrameKinematics* frame);
  // Fills velocity_product_acc_: each body's spatial acceleration at q̈ = 0, g = 0.
  void ComputeVelocityProductAccelerations(const mjData* data);

  const mjModel* model_;
  int left_sole_site_ = -1;
  int right_sole_site_ = -1;
  int pelvis_body_ = -1;
  int left_hip_joint_ = -1;
  int right_hip_joint_ = -1;
  // mj_jac writes 3 × nv row-major blocks.
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> linear_jacobian_;
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> angular_jacobian_;
  // Per body, MuJoCo's com-based layout [angular; linear] (nbody × 6).
  std::vector<mjtNum> velocity_product_acc_;
};

}  // namespace stonewalk
