#include "gait/robot_evaluator.h"

namespace stonewalk::gait {

ModelPtr LoadGaitModel(const std::string& xml_path) {
  ModelPtr model = LoadModel(xml_path);
  model->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_LIMIT | mjDSBL_EQUALITY;
  return model;
}

RobotEvaluator::RobotEvaluator(const mjModel* model)
    : model_(model),
      map_(MakeJointMap(model)),
      data_(MakeData(model)),
      adapter_(model),
      state_(adapter_.MakeState()) {}

const RobotState& RobotEvaluator::Evaluate(const double* q, const double* qdot) {
  const Eigen::Map<const Coordinates> qmap(q), qdotmap(qdot);
  const bool same_position = cached_ && qmap == cached_q_;
  if (same_position && qdotmap == cached_qdot_) return state_;
  cached_qdot_ = qdotmap;
  if (!same_position) {
    cached_q_ = qmap;
    state_.qpos = ToQpos(map_, cached_q_);
    Eigen::Map<Eigen::VectorXd>(data_->qpos, model_->nq) = state_.qpos;
    mj_fwdPosition(model_, data_.get());
  }
  // A velocity change leaves M, B and the Jacobians; only the bias and J̇q̇ are recomputed.
  state_.qvel = ToQvel(map_, cached_q_, cached_qdot_);
  Eigen::Map<Eigen::VectorXd>(data_->qvel, model_->nv) = state_.qvel;
  mj_fwdVelocity(model_, data_.get());
  adapter_.ComputeDynamics(data_.get(), &state_.dynamics);
  adapter_.ComputeKinematics(data_.get(), &state_);
  cached_ = true;
  return state_;
}

}  // namespace stonewalk::gait
