#include "sim/pose_solver.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "model/joint_map.h"

namespace stonewalk {
namespace {

Eigen::Matrix3d SiteRotation(const mjData* d, int site) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * site);
}

// World angular error taking `current` to `target` (small-angle, Σ cᵢ × tᵢ / 2).
Eigen::Vector3d RotationError(const Eigen::Matrix3d& current, const Eigen::Matrix3d& target) {
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) e += current.col(i).cross(target.col(i));
  return 0.5 * e;
}

}  // namespace

PoseSolver::PoseSolver(const mjModel* m, const VirtualConstraints& constraints, int max_iterations,
                       double joint_limit_margin)
    : model_(m),
      constraints_(constraints),
      adapter_(m),
      data_(MakeData(m)),
      state_(adapter_.MakeState()),
      outputs_(constraints_.MakeOutputs()),
      max_iterations_(max_iterations),
      joint_limit_margin_(joint_limit_margin),
      position_jacobian_(RowMajor3::Zero(3, m->nv)),
      rotation_jacobian_(RowMajor3::Zero(3, m->nv)),
      task_jacobian_(Eigen::MatrixXd::Zero(kTaskRows, kVariables)),
      jjt_(Eigen::MatrixXd::Zero(kTaskRows, kTaskRows)),
      task_error_(Eigen::VectorXd::Zero(kTaskRows)),
      dls_solution_(Eigen::VectorXd::Zero(kTaskRows)),
      step_(Eigen::VectorXd::Zero(kVariables)),
      dq_(Eigen::VectorXd::Zero(m->nv)),
      ldlt_(kTaskRows) {
  const JointMap& map = constraints_.joint_map();
  size_t i = 0;
  for (int k = 0; k < 6; ++k) dofs_[i++] = map.root_dof + k;
  for (Foot side : {Foot::kLeft, Foot::kRight}) {
    for (LegJoint j : {kHipYaw, kHipRoll, kHipPitch, kKneePitch, kAnklePitch, kAnkleRoll}) {
      dofs_[i++] = map.dof[LegJointOf(side, j)];
    }
  }
}

void PoseSolver::StartFrom(const double* qpos) { mju_copy(data_->qpos, qpos, model_->nq); }

void PoseSolver::Begin(Foot stance, const SoleKinematics& stance_sole, const PoseTarget& target) {
  stance_ = stance;
  stance_position_ = stance_sole.position;
  stance_rotation_ = stance_sole.rotation;
  const double yaw = std::atan2(stance_rotation_(1, 0), stance_rotation_(0, 0));
  upright_ = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  target_ = target;
  iterations_ = 0;
  last_error_ = 0.0;
  stalled_iterations_ = 0;
  done_ = max_iterations_ <= 0;
  // The waist and the springs are set, not solved for.
  const JointMap& map = constraints_.joint_map();
  for (Joint j : {kWaistYaw, kWaistRoll}) data_->qpos[map.qpos[j]] = 0.0;
  data_->qpos[map.qpos[kWaistPitch]] = target.waist_pitch;
  for (Foot side : {Foot::kLeft, Foot::kRight}) {
    data_->qpos[map.qpos[LegJointOf(side, kSpring)]] = target.spring[static_cast<size_t>(side)];
  }
}

int PoseSolver::Iterate(int budget) {
  int ran = 0;
  while (!done_ && ran < budget) {
    ++ran;
    ++iterations_;
    if (!Step() || iterations_ >= max_iterations_) done_ = true;
  }
  return ran;
}

bool PoseSolver::Step() {
  const mjModel* m = model_;
  mjData* s = data_.get();
  const JointMap& map = constraints_.joint_map();
  const int stance_site = map.sole_site[static_cast<size_t>(stance_)];
  const int swing_site = map.sole_site[static_cast<size_t>(Other(stance_))];
  constexpr int n = kVariables;
  RowMajor3& jp = position_jacobian_;
  RowMajor3& jr = rotation_jacobian_;
  Eigen::MatrixXd& jac = task_jacobian_;
  Eigen::VectorXd& err = task_error_;
  const auto put = [&](int row, const RowMajor3& block) {
    for (int c = 0; c < n; ++c) jac.block<3, 1>(row, c) = block.col(dofs_[static_cast<size_t>(c)]);
  };
  mj_kinematics(m, s);
  mj_comPos(m, s);
  mj_jacSite(m, s, jp.data(), jr.data(), stance_site);
  put(0, jp);
  put(3, jr);
  err.segment<3>(0) =
      stance_position_ - Eigen::Map<const Eigen::Vector3d>(s->site_xpos + 3 * stance_site);
  err.segment<3>(3) = RotationError(SiteRotation(s, stance_site), stance_rotation_);
  mj_jacSite(m, s, jp.data(), jr.data(), swing_site);
  put(6, jp);
  put(9, jr);
  err.segment<3>(6) =
      target_.swing_position - Eigen::Map<const Eigen::Vector3d>(s->site_xpos + 3 * swing_site);
  err.segment<3>(9) = RotationError(SiteRotation(s, swing_site), target_.swing_rotation);
  mj_jacBody(m, s, nullptr, jr.data(), map.pelvis_body);
  put(12, jr);
  err.segment<3>(12) = RotationError(
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(s->xmat + 9 * map.pelvis_body),
      upright_);
  mj_jacSubtreeCom(m, s, jp.data(), map.pelvis_body);
  for (int c = 0; c < n; ++c)
    jac.block<2, 1>(15, c) = jp.block<2, 1>(0, dofs_[static_cast<size_t>(c)]);
  err.segment<2>(15) =
      target_.com - Eigen::Map<const Eigen::Vector2d>(s->subtree_com + 3 * map.pelvis_body);
  mj_jacBody(m, s, jp.data(), nullptr, map.pelvis_body);
  for (int c = 0; c < n; ++c) jac(17, c) = jp(2, dofs_[static_cast<size_t>(c)]);
  err(17) = stance_position_.z() + target_.pelvis_height - s->xpos[3 * map.pelvis_body + 2];
  // Converged, or stalled: a target the joint ranges keep out of reach leaves the error
  // where it was (the clamps undo the step), and more iterations change nothing.
  const double error = err.norm();
  stalled_iterations_ =
      iterations_ > 1 && error >= last_error_ * (1.0 - 1e-9) ? stalled_iterations_ + 1 : 0;
  last_error_ = error;
  if (error < 1e-7 || stalled_iterations_ >= kStallIterations) return false;
  // Damped least squares, Δ = Jᵀ (J Jᵀ + λ² I)⁻¹ e, with the step capped at 0.1.
  jjt_.noalias() = jac * jac.transpose();
  jjt_ += 1e-4 * Eigen::MatrixXd::Identity(kTaskRows, kTaskRows);
  ldlt_.compute(jjt_);
  dls_solution_ = ldlt_.solve(err);
  step_.noalias() = jac.transpose() * dls_solution_;
  if (step_.norm() > 0.1) step_ *= 0.1 / step_.norm();
  dq_.setZero();
  for (int c = 0; c < n; ++c) dq_(dofs_[static_cast<size_t>(c)]) = step_(c);
  mj_integratePos(m, s->qpos, dq_.data(), 1.0);
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_HINGE || !m->jnt_limited[j]) continue;
    mjtNum& q = s->qpos[m->jnt_qposadr[j]];
    q = std::clamp(q, m->jnt_range[2 * j] + joint_limit_margin_,
                   m->jnt_range[2 * j + 1] - joint_limit_margin_);
  }
  return true;
}

PoseOutputs PoseSolver::Finish() {
  // The outputs at rest need the joint angles and the swing sole's frame only.
  mjData* s = data_.get();
  mju_zero(s->qvel, model_->nv);
  mj_kinematics(model_, s);
  mj_comPos(model_, s);
  mj_comVel(model_, s);
  adapter_.ComputeKinematics(s, &state_);
  mju_copy(state_.qpos.data(), s->qpos, model_->nq);
  state_.qvel.setZero();
  constraints_.Evaluate(state_, Domain::kSingleSupport, stance_, &outputs_);
  return {outputs_.value, outputs_.hip_position};
}

}  // namespace stonewalk
