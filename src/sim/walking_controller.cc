#include "sim/walking_controller.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "model/joint_map.h"

namespace stonewalk {
namespace {

Side ToSide(Foot foot) { return foot == Foot::kLeft ? Side::kLeft : Side::kRight; }

using Outputs = Eigen::Matrix<double, kOutputRowCount, 1>;
using RowMajor3 = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>;

Eigen::Matrix3d SiteRotation(const mjData* d, int site) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * site);
}

// World angular error taking `current` to `target` (small-angle, Σ cᵢ × tᵢ / 2).
Eigen::Vector3d RotationError(const Eigen::Matrix3d& current, const Eigen::Matrix3d& target) {
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) e += current.col(i).cross(target.col(i));
  return 0.5 * e;
}

// Bézier coefficients (8 columns) holding `a` for the first `first` columns, then `b`.
Eigen::MatrixXd TwoPoint(const Eigen::VectorXd& a, const Eigen::VectorXd& b, int first) {
  Eigen::MatrixXd alpha(a.size(), 8);
  for (int k = 0; k < 8; ++k) alpha.col(k) = k < first ? a : b;
  return alpha;
}

// The swing-foot orientation and waist outputs of a provisional pose: desired 0 (flat,
// parallel sole; straight waist).
void ZeroFreeOutputs(Outputs* y) {
  for (int row : {kWaistRollOutput, kWaistPitchOutput, kWaistYawOutput, kSwingFootRoll,
                  kSwingFootPitch, kSwingFootYaw}) {
    (*y)(row) = 0.0;
  }
}

}  // namespace

WalkingControllerSettings DefaultWalkingControllerSettings() {
  WalkingControllerSettings settings;
  settings.start.shift_time = 1.5;
  return settings;
}

WalkingController::WalkingController(const mjModel* m, const WalkingControllerSettings& settings)
    : model_(m),
      settings_(settings),
      // The QP controller is sized from a reference; this all-zero one is replaced on the
      // first tick by the start reference built from the measured state (StartReference).
      controller_(m, [] {
        GaitReference r;
        r.phase = PhaseSource::kTime;
        r.domains[0].alpha = Eigen::MatrixXd::Zero(OutputCount(SupportDomain::kDouble), 8);
        r.domains[1].alpha = Eigen::MatrixXd::Zero(OutputCount(SupportDomain::kSingle), 8);
        return r;
      }(), settings.controller),
      adapter_(m),
      state_(adapter_.MakeState()),
      constraints_(MakeJointMap(m), settings.controller.legs),
      actual_(constraints_.MakeOutputs()),
      scratch_(MakeData(m)),
      scratch_state_(adapter_.MakeState()) {
  const int spring = mj_name2id(m, mjOBJ_JOINT, kJointNames[kLeftSpring]);
  full_load_compression_ = mj_getTotalmass(m) * -m->opt.gravity[2] / m->jnt_stiffness[spring];
}

void WalkingController::Tick(const mjData* d, const StepContext& context, TickRecord& record) {
  const bool entering = !started_ || context.domain != last_domain_ ||
                        context.stance != last_stance_ ||
                        context.domain_start_time != last_domain_start_;
  const Side stance = ToSide(context.stance);
  if (entering && !(phase_ == Phase::kUnload && context.domain == Domain::kSingleSupport)) {
    adapter_.Update(d, &state_);
    phase_start_ = d->time;
    if (!started_) {
      phase_ = Phase::kStart;
      controller_.SetReference(StartReference(stance));
    } else if (context.domain == Domain::kSingleSupport) {
      phase_ = Phase::kSwing;
      controller_.SetReference(SwingReference(stance, context));
    } else {
      phase_ = Phase::kLoad;
      controller_.SetReference(LoadReference(Opposite(stance), context));
    }
  } else if (phase_ == Phase::kLoad && !context.course_done) {
    // The load part ends when the front sole carries load_fraction of the weight (after a
    // third of the part, past the touchdown bounce) or at its end.
    const JointMap& map = constraints_.joint_map();
    adapter_.ComputeContactWrench(d, map.sole_site[static_cast<size_t>(stance)], &front_wrench_);
    adapter_.ComputeContactWrench(d, map.sole_site[static_cast<size_t>(Opposite(stance))],
                                  &rear_wrench_);
    const double front = std::max(0.0, front_wrench_.force.z());
    const double rear = std::max(0.0, rear_wrench_.force.z());
    const double elapsed = d->time - phase_start_;
    if ((elapsed > settings_.transfer_time / 3 &&
         front > settings_.load_fraction * (front + rear)) ||
        elapsed >= settings_.transfer_time) {
      adapter_.Update(d, &state_);
      phase_ = Phase::kUnload;
      phase_start_ = d->time;
      controller_.SetReference(SwingReference(stance, context));
    }
  }
  started_ = true;
  last_domain_ = context.domain;
  last_stance_ = context.stance;
  last_domain_start_ = context.domain_start_time;

  // The controller sees each part as a domain of its own (its τ and entry blend restart).
  StepContext inner = context;
  inner.domain_start_time = phase_start_;
  if (phase_ == Phase::kLoad) {
    inner.stance = Other(context.stance);
    inner.domain = Domain::kSingleSupport;
    inner.course_done = true;  // no step barriers
  } else if (phase_ == Phase::kUnload) {
    inner.domain = Domain::kSingleSupport;
  }
  controller_.Tick(d, inner, record);
}

GaitReference WalkingController::StartReference(Side stance) {
  constraints_.Evaluate(state_, SupportDomain::kSingle, stance, &actual_);
  return WeightShiftReference(actual_.value, actual_.hip_position, settings_.start);
}

GaitReference WalkingController::SwingReference(Side stance, const StepContext& context) {
  constraints_.Evaluate(state_, SupportDomain::kSingle, stance, &actual_);
  const Outputs start = actual_.value;
  const double hip_start = actual_.hip_position;
  const SoleKinematics& stance_sole = stance == Side::kLeft ? state_.left_sole : state_.right_sole;
  const SoleKinematics& swing_sole = stance == Side::kLeft ? state_.right_sole : state_.left_sole;
  const Eigen::Vector2d target =
      context.course_done ? Eigen::Vector2d(swing_sole.position.head<2>()) : context.target;
  const Eigen::Vector2d com = stance_sole.position.head<2>();
  const Eigen::Vector3d end(target.x(), target.y(),
                            stance_sole.position.z() - settings_.landing_depth);
  const Eigen::Vector3d mid(0.5 * (swing_sole.position.x() + target.x()),
                            0.5 * (swing_sole.position.y() + target.y()),
                            stance_sole.position.z() + settings_.swing_clearance);

  mju_copy(scratch_->qpos, state_.qpos.data(), model_->nq);
  Outputs y_mid, y_end;
  double hip_mid = 0.0, hip_end = 0.0;
  SolvePose(stance, stance, mid, com, &y_mid, &hip_mid);
  SolvePose(stance, stance, end, com, &y_end, &hip_end);
  ZeroFreeOutputs(&y_mid);
  ZeroFreeOutputs(&y_end);

  GaitReference r;
  r.vd = 0.0;
  r.phase = PhaseSource::kTime;
  DomainReference& ss = r.domains[static_cast<int>(SupportDomain::kSingle)];
  ss.alpha.resize(kOutputRowCount, 8);
  for (int k = 0; k < 8; ++k) ss.alpha.col(k) = k < 2 ? start : k < 5 ? y_mid : y_end;
  ss.hip_start = hip_start;
  ss.hip_end = hip_end;
  ss.duration = settings_.swing_time;
  // Not tracked in this domain; valid so the reference validates.
  DomainReference& ds = r.domains[static_cast<int>(SupportDomain::kDouble)];
  const int n_ds = OutputCount(SupportDomain::kDouble);
  ds.alpha = TwoPoint(y_end.head(n_ds), y_end.head(n_ds), 8);
  ds.hip_start = ds.hip_end = hip_end;
  ds.duration = settings_.transfer_time;
  return r;
}

GaitReference WalkingController::LoadReference(Side rear, const StepContext& context) {
  constraints_.Evaluate(state_, SupportDomain::kSingle, rear, &actual_);
  const Outputs start = actual_.value;
  const double hip_start = actual_.hip_position;
  const SoleKinematics& rear_sole = rear == Side::kLeft ? state_.left_sole : state_.right_sole;
  const SoleKinematics& front_sole = rear == Side::kLeft ? state_.right_sole : state_.left_sole;
  // After the last stone the weight goes to the middle and stays on both feet.
  const Eigen::Vector2d com =
      context.course_done
          ? Eigen::Vector2d(0.5 * (rear_sole.position + front_sole.position).head<2>())
          : Eigen::Vector2d(front_sole.position.head<2>());
  // The pose's front spring carries the weight, but the controller's model holds the
  // spring where it is now (unloaded): the sole is pressed by that compression more.
  const Eigen::Vector3d pressed =
      front_sole.position -
      Eigen::Vector3d(0.0, 0.0, settings_.landing_depth + full_load_compression_);

  mju_copy(scratch_->qpos, state_.qpos.data(), model_->nq);
  Outputs y_end;
  double hip_end = 0.0;
  SolvePose(rear, context.course_done ? rear : Opposite(rear), pressed, com, &y_end, &hip_end);
  ZeroFreeOutputs(&y_end);
  GaitReference r;
  r.vd = 0.0;
  r.phase = PhaseSource::kTime;
  DomainReference& ss = r.domains[static_cast<int>(SupportDomain::kSingle)];
  ss.alpha = TwoPoint(start, y_end, 3);
  ss.hip_start = hip_start;
  ss.hip_end = hip_end;
  ss.duration = settings_.transfer_time;
  const int n_ds = OutputCount(SupportDomain::kDouble);
  DomainReference& ds = r.domains[static_cast<int>(SupportDomain::kDouble)];
  ds.alpha = TwoPoint(y_end.head(n_ds), y_end.head(n_ds), 8);
  ds.hip_start = ds.hip_end = hip_end;
  ds.duration = settings_.transfer_time;
  return r;
}

void WalkingController::SolvePose(Side stance, Side loaded, const Eigen::Vector3d& swing_position,
                                  const Eigen::Vector2d& com_xy, Outputs* outputs, double* hip) {
  const mjModel* m = model_;
  mjData* s = scratch_.get();
  const JointMap& map = constraints_.joint_map();
  const int stance_site = map.sole_site[static_cast<size_t>(stance)];
  const int swing_site = map.sole_site[static_cast<size_t>(Opposite(stance))];
  const SoleKinematics& stance_sole = stance == Side::kLeft ? state_.left_sole : state_.right_sole;
  const Eigen::Vector3d stance_position = stance_sole.position;
  const Eigen::Matrix3d stance_rotation = stance_sole.rotation;
  const double yaw = std::atan2(stance_rotation(1, 0), stance_rotation(0, 0));
  const Eigen::Matrix3d upright = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();

  // Variables: the free base and the 12 actuated leg joints; waist straight, springs kept.
  std::vector<int> dofs;
  for (int i = 0; i < 6; ++i) dofs.push_back(map.root_dof + i);
  for (Side side : {Side::kLeft, Side::kRight}) {
    for (LegJoint j : {kHipYaw, kHipRoll, kHipPitch, kKneePitch, kAnklePitch, kAnkleRoll}) {
      dofs.push_back(map.dof[LegJointOf(side, j)]);
    }
  }
  for (Joint j : {kWaistYaw, kWaistRoll, kWaistPitch}) s->qpos[map.qpos[j]] = 0.0;
  // The loaded sole's spring carries the whole weight, the other is unloaded (at 0).
  for (Side side : {Side::kLeft, Side::kRight}) {
    s->qpos[map.qpos[LegJointOf(side, kSpring)]] = side == loaded ? full_load_compression_ : 0.0;
  }
  const int n = static_cast<int>(dofs.size());
  constexpr int kRows = 18;
  RowMajor3 jp(3, m->nv), jr(3, m->nv);
  Eigen::MatrixXd jac(kRows, n);
  Eigen::VectorXd err(kRows), dq = Eigen::VectorXd::Zero(m->nv);
  const auto put = [&](int row, const RowMajor3& block) {
    for (int c = 0; c < n; ++c) jac.block<3, 1>(row, c) = block.col(dofs[static_cast<size_t>(c)]);
  };
  for (int it = 0; it < settings_.ik_iterations; ++it) {
    mj_kinematics(m, s);
    mj_comPos(m, s);
    // Stance sole pose, swing sole pose, pelvis orientation, centre of mass xy, pelvis height.
    mj_jacSite(m, s, jp.data(), jr.data(), stance_site);
    put(0, jp);
    put(3, jr);
    err.segment<3>(0) = stance_position - Eigen::Map<const Eigen::Vector3d>(s->site_xpos + 3 * stance_site);
    err.segment<3>(3) = RotationError(SiteRotation(s, stance_site), stance_rotation);
    mj_jacSite(m, s, jp.data(), jr.data(), swing_site);
    put(6, jp);
    put(9, jr);
    err.segment<3>(6) = swing_position - Eigen::Map<const Eigen::Vector3d>(s->site_xpos + 3 * swing_site);
    err.segment<3>(9) = RotationError(SiteRotation(s, swing_site), stance_rotation);
    mj_jacBody(m, s, nullptr, jr.data(), map.pelvis_body);
    put(12, jr);
    err.segment<3>(12) = RotationError(
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(s->xmat + 9 * map.pelvis_body),
        upright);
    mj_jacSubtreeCom(m, s, jp.data(), map.pelvis_body);
    for (int c = 0; c < n; ++c) {
      jac.block<2, 1>(15, c) = jp.block<2, 1>(0, dofs[static_cast<size_t>(c)]);
    }
    err.segment<2>(15) = com_xy - Eigen::Map<const Eigen::Vector2d>(s->subtree_com + 3 * map.pelvis_body);
    mj_jacBody(m, s, jp.data(), nullptr, map.pelvis_body);
    for (int c = 0; c < n; ++c) jac(17, c) = jp(2, dofs[static_cast<size_t>(c)]);
    err(17) = stance_position.z() + settings_.pelvis_height - s->xpos[3 * map.pelvis_body + 2];
    if (err.norm() < 1e-7) break;
    // Damped least squares, Δ = Jᵀ (J Jᵀ + λ² I)⁻¹ e, with the step capped at 0.1.
    const Eigen::MatrixXd jjt = jac * jac.transpose() + 1e-4 * Eigen::MatrixXd::Identity(kRows, kRows);
    Eigen::VectorXd step = jac.transpose() * jjt.ldlt().solve(err);
    if (step.norm() > 0.1) step *= 0.1 / step.norm();
    dq.setZero();
    for (int c = 0; c < n; ++c) dq(dofs[static_cast<size_t>(c)]) = step(c);
    mj_integratePos(m, s->qpos, dq.data(), 1.0);
    for (int j = 0; j < m->njnt; ++j) {
      if (m->jnt_type[j] != mjJNT_HINGE || !m->jnt_limited[j]) continue;
      mjtNum& q = s->qpos[m->jnt_qposadr[j]];
      q = std::clamp(q, m->jnt_range[2 * j], m->jnt_range[2 * j + 1]);
    }
  }
  mju_zero(s->qvel, m->nv);
  mj_forward(m, s);
  adapter_.Update(s, &scratch_state_);
  ActualOutputs pose = constraints_.MakeOutputs();
  constraints_.Evaluate(scratch_state_, SupportDomain::kSingle, stance, &pose);
  *outputs = pose.value;
  *hip = pose.hip_position;
}

ControllerFactory WalkingControllerFactory(const Scenario&) {
  return [](const mjModel* m, const terrain::Course&) -> std::unique_ptr<Controller> {
    return std::make_unique<WalkingController>(m);
  };
}

}  // namespace stonewalk
