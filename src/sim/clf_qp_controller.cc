#include "sim/clf_qp_controller.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace stonewalk {
ClfQpController::ClfQpController(const mjModel* m, const GaitReference& reference,
                                 const ClfQpControllerSettings& settings)
    : settings_(settings),
      adapter_(m),
      state_(adapter_.MakeState()),
      constraints_(MakeJointMap(m), settings.legs),
      actual_(constraints_.MakeOutputs()),
      tracker_(reference, m->nv, m->nu, settings.blend_time),
      double_support_(m->nv, m->nu, 12),
      single_support_(m->nv, m->nu, 7),
      single_support_jacobian_(Eigen::MatrixXd::Zero(7, m->nv)),
      single_support_jdot_qdot_(Eigen::VectorXd::Zero(7)),
      double_support_jacobian_(Eigen::MatrixXd::Zero(12, m->nv)),
      double_support_jdot_qdot_(Eigen::VectorXd::Zero(12)),
      qp_(m->nu, settings.qp),
      swing_(m->nu),
      free_com_outputs_{OutputDynamics(OutputCount(Domain::kDoubleSupport), m->nu),
                        OutputDynamics(OutputCount(Domain::kSingleSupport), m->nu)} {
  for (int j = 0; j < kJointCount; ++j) {
    const int id = mj_name2id(m, mjOBJ_JOINT, kJointNames[static_cast<size_t>(j)]);
    joint_range_[static_cast<size_t>(j)] = {m->jnt_range[2 * id] + settings.joint_limit_inset,
                                            m->jnt_range[2 * id + 1] - settings.joint_limit_inset};
  }
}

void ClfQpController::Tick(const mjData* d, const StepContext& context, TickRecord& record) {
  adapter_.Update(d, &state_);
  const Foot stance = context.stance;
  const bool single = context.domain == Domain::kSingleSupport;
  const Domain domain = single ? Domain::kSingleSupport : Domain::kDoubleSupport;
  const bool entering = NoteDomainEntry(context);
  const SoleKinematics& stance_sole = stance == Foot::kLeft ? state_.left_sole : state_.right_sole;
  const SoleKinematics& swing_sole = stance == Foot::kLeft ? state_.right_sole : state_.left_sole;
  const ConstrainedDynamicsResult& dynamics =
      SolveConstrainedDynamics(single, stance, stance_sole, swing_sole);
  constrained_dynamics_ = &dynamics;
  const OutputDynamics* outputs = TrackOutputs(domain, stance, entering, context, dynamics);
  record.tau = outputs->tau;

  const StepBarriers* barriers = nullptr;
  const SwingKinematics* swing = nullptr;
  if (single) {
    UpdateSwingAndBarriers(context, entering, stance, stance_sole, swing_sole, dynamics);
    if (barriers_ && barrier_rows_) {
      barriers = &*barriers_;
      swing = &swing_;
    }
  } else {
    barriers_.reset();
  }
  QpContacts contacts;
  SetContacts(single, stance_sole, swing_sole, &contacts);

  if (!dynamics.ok) {
    // Singular mass matrix or non-finite state: hold the previous command.
    record.ctrl = qp_.result().u;
    record.qp_status = ToString(QpStatus::kInvalidInput);
    return;
  }
  SetSwingJointLimits(single, stance);
  const auto start = std::chrono::steady_clock::now();
  const ClfEcbfQpResult& result =
      qp_.Solve(domain, *outputs, dynamics, contacts, barriers, swing, &joint_limits_);
  record.qp_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  RecordQpResult(result, single, barriers != nullptr, record);
}

bool ClfQpController::NoteDomainEntry(const StepContext& context) {
  const bool entering = !started_ || context.domain != last_domain_ ||
                        context.stance != last_stance_ ||
                        context.domain_start_time != last_domain_start_;
  started_ = true;
  last_domain_ = context.domain;
  last_stance_ = context.stance;
  last_domain_start_ = context.domain_start_time;
  return entering;
}

void ClfQpController::AddStanceDamping(const SoleKinematics& sole,
                                       Eigen::Ref<Eigen::Matrix<double, 6, 1>> jdot_qdot) const {
  // J q̈ + J̇q̇ = −k [v; ω]: the constraint's J̇q̇ term carries k J q̇.
  jdot_qdot.noalias() += settings_.stance_damping * (sole.jacobian * state_.qvel);
}

const ConstrainedDynamicsResult& ClfQpController::SolveConstrainedDynamics(
    bool single, Foot stance, const SoleKinematics& stance_sole, const SoleKinematics& swing_sole) {
  const bool damped = settings_.stance_damping > 0.0;
  // Single support holds the stance sole and the swing spring on its stop (7 rows).
  if (single) {
    single_support_jacobian_.topRows<6>() = stance_sole.jacobian;
    single_support_jacobian_.row(6).setZero();
    single_support_jacobian_(6, constraints_.joint_map().dof[LegJointOf(Other(stance), kSpring)]) =
        1.0;
    single_support_jdot_qdot_.head<6>() = stance_sole.jdot_qdot;
    if (damped) AddStanceDamping(stance_sole, single_support_jdot_qdot_.head<6>());
    return single_support_.Solve(state_.dynamics, single_support_jacobian_,
                                 single_support_jdot_qdot_);
  }
  if (!damped) return double_support_.Solve(state_.dynamics, stance_sole, swing_sole);
  // Both soles held (12 rows), each with its damping term.
  double_support_jacobian_.topRows<6>() = stance_sole.jacobian;
  double_support_jacobian_.bottomRows<6>() = swing_sole.jacobian;
  double_support_jdot_qdot_.head<6>() = stance_sole.jdot_qdot;
  double_support_jdot_qdot_.tail<6>() = swing_sole.jdot_qdot;
  AddStanceDamping(stance_sole, double_support_jdot_qdot_.head<6>());
  AddStanceDamping(swing_sole, double_support_jdot_qdot_.tail<6>());
  return double_support_.Solve(state_.dynamics, double_support_jacobian_,
                               double_support_jdot_qdot_);
}

const OutputDynamics* ClfQpController::TrackOutputs(Domain domain, Foot stance, bool entering,
                                                    const StepContext& context,
                                                    const ConstrainedDynamicsResult& dynamics) {
  constraints_.Evaluate(state_, domain, stance, &actual_);
  const OutputDynamics* outputs = &tracker_.Update(
      domain, entering, state_.time, context.domain_start_time, actual_, state_.qvel, dynamics);
  output_dynamics_ = outputs;
  if (cop_target_.has_value()) {
    OutputDynamics& released = free_com_outputs_[static_cast<size_t>(domain)];
    ReleaseCentreOfMassOutputs(*outputs, &released);
    outputs = &released;
  }
  return outputs;
}

void ClfQpController::UpdateSwingAndBarriers(const StepContext& context, bool entering, Foot stance,
                                             const SoleKinematics& stance_sole,
                                             const SoleKinematics& swing_sole,
                                             const ConstrainedDynamicsResult& dynamics) {
  // Swing coordinates and, once per step, the barriers of eqs. (31), (36).
  const double stance_yaw = std::atan2(stance_sole.rotation(1, 0), stance_sole.rotation(0, 0));
  if (entering || !settings_.barrier_frame_at_entry) {
    barrier_origin_ = stance_sole.position;
    barrier_yaw_ = stance_yaw;
  }
  const Eigen::Matrix3d to_swing = SwingCoordinateMatrix(barrier_yaw_, stance == Foot::kRight);
  ComputeSwingKinematics(barrier_origin_, swing_sole, to_swing, state_.qvel, dynamics, &swing_);
  if (entering) BuildStepBarriers(context, stance_sole, to_swing);
}

void ClfQpController::BuildStepBarriers(const StepContext& context,
                                        const SoleKinematics& stance_sole,
                                        const Eigen::Matrix3d& to_swing) {
  barriers_.reset();
  barrier_rows_ = settings_.step_barriers;
  if (!(barrier_rows_ || settings_.barrier_values_without_rows) || context.course_done) return;
  const Eigen::Vector3d target =
      to_swing * Eigen::Vector3d(context.target.x() - stance_sole.position.x(),
                                 context.target.y() - stance_sole.position.y(), 0.0);
  const double half = context.tolerance - settings_.window_margin;
  StepWindow window;
  window.length_min = target.x() - half;
  window.length_max = target.x() + half;
  window.width_min = target.y() - half;
  window.width_max = target.y() + half;
  try {
    barriers_.emplace(window, SwingStart{swing_.p.x(), swing_.p.y()}, settings_.barrier_params);
  } catch (const std::invalid_argument&) {
    barriers_.reset();  // no window ahead of the foot: this step has no barriers
  }
}

void ClfQpController::SetContacts(bool single, const SoleKinematics& stance_sole,
                                  const SoleKinematics& swing_sole, QpContacts* contacts) const {
  contacts->feet = single ? 1 : 2;
  contacts->rotation[0] = stance_sole.rotation;
  contacts->rotation[1] = swing_sole.rotation;
  contacts->position[0] = stance_sole.position;
  contacts->position[1] = swing_sole.position;
  contacts->min_normal_force[0] = single ? settings_.stance_min_normal_force : 0.0;
  contacts->min_normal_force[1] = 0.0;
  if (cop_target_.has_value()) {
    contacts->track_cop = true;
    contacts->cop = (stance_sole.rotation.transpose() *
                     Eigen::Vector3d(cop_target_->x(), cop_target_->y(), 0.0))
                        .head<2>();
    contacts->cop_weight = settings_.cop_weight;
  }
}

void ClfQpController::SetSwingJointLimits(bool single, Foot stance) {
  joint_limits_.count = 0;
  if (single && settings_.joint_limit_inset >= 0.0) {
    const JointMap& map = constraints_.joint_map();
    for (LegJoint leg : {kHipYaw, kHipRoll, kHipPitch, kKneePitch, kAnklePitch, kAnkleRoll}) {
      const Joint joint = LegJointOf(Other(stance), leg);
      const std::array<double, 2>& range = joint_range_[static_cast<size_t>(joint)];
      joint_limits_.joints[static_cast<size_t>(joint_limits_.count++)] = {
          map.dof[joint], state_.qpos(map.qpos[joint]), state_.qvel(map.dof[joint]), range[0],
          range[1]};
    }
  }
}

void ClfQpController::RecordQpResult(const ClfEcbfQpResult& result, bool single, bool with_barriers,
                                     TickRecord& record) const {
  record.ctrl = result.u;
  record.V = result.V;
  record.delta = result.delta;
  record.delta_gamma = with_barriers ? result.delta_gamma : kNotApplicable;
  record.h = result.h;
  record.barriers_active = with_barriers ? result.barriers_active : 0;
  record.B = result.B;
  record.torque_excess = result.torque_excess;
  // Barriers built without ECBF rows: their values are recorded all the same.
  if (single && barriers_ && !barrier_rows_) {
    const StepBarrierValues values = barriers_->Evaluate(swing_.p);
    for (size_t i = 0; i < values.size(); ++i) record.h[i] = values[i].value;
  }
  record.qp_status = ToString(result.status);
}

}  // namespace stonewalk
