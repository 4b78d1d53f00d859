#include "model/mujoco_adapter.h"

#include <Eigen/Geometry>
#include <string>

#include "core/error.h"

namespace stonewalk {
namespace {

int RequireId(const mjModel* model, mjtObj type, const char* name) {
  const int id = mj_name2id(model, type, name);
  if (id < 0) throw InputError("", 0, name, "not found in the MuJoCo model");
  return id;
}

using Vec3Map = Eigen::Map<const Eigen::Vector3d>;
using RowMajorMat3Map = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>;

}  // namespace

MujocoAdapter::MujocoAdapter(const mjModel* model)
    : model_(model),
      left_sole_site_(RequireId(model, mjOBJ_SITE, "left_sole")),
      right_sole_site_(RequireId(model, mjOBJ_SITE, "right_sole")),
      pelvis_body_(RequireId(model, mjOBJ_BODY, "pelvis")),
      left_hip_joint_(RequireId(model, mjOBJ_JOINT, "left_hip_pitch")),
      right_hip_joint_(RequireId(model, mjOBJ_JOINT, "right_hip_pitch")),
      linear_jacobian_(3, model->nv),
      angular_jacobian_(3, model->nv),
      velocity_product_acc_(static_cast<size_t>(6 * model->nbody), 0.0) {}

RobotState MujocoAdapter::MakeState() const {
  return RobotState(model_->nq, model_->nv, model_->nu);
}

void MujocoAdapter::Update(const mjData* data, RobotState* state) {
  const int nq = model_->nq;
  const int nv = model_->nv;
  state->time = data->time;
  state->qpos = Eigen::Map<const Eigen::VectorXd>(data->qpos, nq);
  state->qvel = Eigen::Map<const Eigen::VectorXd>(data->qvel, nv);
  ComputeDynamics(data, &state->dynamics);
  ComputeKinematics(data, state);
}

void MujocoAdapter::ComputeDynamics(const mjData* data, RobotDynamics* dynamics) const {
  const int nv = model_->nv;
  const int nu = model_->nu;
  // mj_fullM writes row-major; M is symmetric, so Eigen's column-major storage is the same.
  mj_fullM(model_, dynamics->M.data(), data->qM);
  // qfrc_bias = C q̇ + G; qfrc_passive = joint/tendon springs, dampers and fluid forces.
  dynamics->bias = Eigen::Map<const Eigen::VectorXd>(data->qfrc_bias, nv) -
                   Eigen::Map<const Eigen::VectorXd>(data->qfrc_passive, nv);
  // qfrc_actuator = actuator_momentᵀ actuator_force; actuator_moment is nu × nv row-major,
  // which read column-major is the nv × nu matrix B.
  dynamics->B = Eigen::Map<const Eigen::MatrixXd>(data->actuator_moment, nv, nu);
}

void MujocoAdapter::ComputeKinematics(const mjData* data, RobotState* state) {
  ComputeVelocityProductAccelerations(data);
  const mjtNum* site_xpos = data->site_xpos;
  const mjtNum* site_xmat = data->site_xmat;
  const int left_sole_body = model_->site_bodyid[left_sole_site_];
  const int right_sole_body = model_->site_bodyid[right_sole_site_];
  ComputeFrame(data, left_sole_body, site_xpos + 3 * left_sole_site_,
               site_xmat + 9 * left_sole_site_, &state->left_sole);
  ComputeFrame(data, right_sole_body, site_xpos + 3 * right_sole_site_,
               site_xmat + 9 * right_sole_site_, &state->right_sole);
  ComputeFrame(data, pelvis_body_, data->xpos + 3 * pelvis_body_, data->xmat + 9 * pelvis_body_,
               &state->pelvis);
  const int left_thigh = model_->jnt_bodyid[left_hip_joint_];
  const int right_thigh = model_->jnt_bodyid[right_hip_joint_];
  ComputeFrame(data, left_thigh, data->xanchor + 3 * left_hip_joint_, data->xmat + 9 * left_thigh,
               &state->left_hip);
  ComputeFrame(data, right_thigh, data->xanchor + 3 * right_hip_joint_,
               data->xmat + 9 * right_thigh, &state->right_hip);
}

void MujocoAdapter::ComputeVelocityProductAccelerations(const mjData* data) {
  // The forward pass of MuJoCo's cacc (mj_rnePostConstraint) with q̈ = 0 and no gravity:
  // acc_body = acc_parent + Σ cdof_dot q̇ over the body's dofs (Featherstone's c_i = v×s q̇).
  for (int body = 1; body < model_->nbody; ++body) {
    mjtNum* acc = velocity_product_acc_.data() + 6 * body;
    const mjtNum* parent_acc = velocity_product_acc_.data() + 6 * model_->body_parentid[body];
    for (int k = 0; k < 6; ++k) acc[k] = parent_acc[k];
    const int first_dof = model_->body_dofadr[body];
    for (int j = 0; j < model_->body_dofnum[body]; ++j) {
      const int dof = first_dof + j;
      const mjtNum* cdof_dot = data->cdof_dot + 6 * dof;
      for (int k = 0; k < 6; ++k) acc[k] += cdof_dot[k] * data->qvel[dof];
    }
  }
}

void MujocoAdapter::ComputeFrame(const mjData* data, int body, const mjtNum* point,
                                 const mjtNum* rotation, FrameKinematics* frame) {
  frame->position = Vec3Map(point);
  frame->rotation = RowMajorMat3Map(rotation);
  mj_jac(model_, data, linear_jacobian_.data(), angular_jacobian_.data(), point, body);
  frame->jacobian.topRows<3>() = linear_jacobian_;
  frame->jacobian.bottomRows<3>() = angular_jacobian_;

  // MuJoCo's com-based vectors are taken at the subtree com c of the body's tree root.
  const Eigen::Vector3d offset =
      frame->position - Vec3Map(data->subtree_com + 3 * model_->body_rootid[body]);
  const mjtNum* velocity = data->cvel + 6 * body;
  const mjtNum* acc = velocity_product_acc_.data() + 6 * body;
  const Eigen::Vector3d angular_velocity = Vec3Map(velocity);
  const Eigen::Vector3d point_velocity = Vec3Map(velocity + 3) + angular_velocity.cross(offset);
  const Eigen::Vector3d angular_acc = Vec3Map(acc);
  // Spatial acceleration moved to the point, plus ω × v to make it the point's classical
  // acceleration d/dt (J q̇) at q̈ = 0.
  frame->jdot_qdot.head<3>() =
      Vec3Map(acc + 3) + angular_acc.cross(offset) + angular_velocity.cross(point_velocity);
  frame->jdot_qdot.tail<3>() = angular_acc;
}

void MujocoAdapter::ComputeContactWrench(const mjData* data, int site,
                                         ContactWrench* wrench) const {
  const int foot_body = model_->site_bodyid[site];
  const Vec3Map sole_position(data->site_xpos + 3 * site);
  const RowMajorMat3Map sole_rotation(data->site_xmat + 9 * site);
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  int contacts = 0;
  mjtNum local[6];
  for (int i = 0; i < data->ncon; ++i) {
    const mjContact& contact = data->contact[i];
    const bool foot_is_first = model_->geom_bodyid[contact.geom1] == foot_body;
    const bool foot_is_second = model_->geom_bodyid[contact.geom2] == foot_body;
    if (foot_is_first == foot_is_second || contact.efc_address < 0) continue;
    // mj_contactForce: the force on geom2 in the contact frame (rows of frame are the
    // normal, pointing from geom1 to geom2, and the two tangents); geom1 gets the opposite.
    mj_contactForce(model_, data, i, local);
    const RowMajorMat3Map contact_frame(contact.frame);
    const double sign = foot_is_second ? 1.0 : -1.0;
    const Eigen::Vector3d contact_force = sign * contact_frame.transpose() * Vec3Map(local);
    const Eigen::Vector3d contact_torque = sign * contact_frame.transpose() * Vec3Map(local + 3);
    force += contact_force;
    moment += contact_torque + (Vec3Map(contact.pos) - sole_position).cross(contact_force);
    ++contacts;
  }
  wrench->force = sole_rotation.transpose() * force;
  wrench->moment = sole_rotation.transpose() * moment;
  wrench->contacts = contacts;
}

}  // namespace stonewalk
