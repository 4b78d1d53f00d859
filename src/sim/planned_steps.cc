#include "sim/planned_steps.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/walking_terms.h"
#include "model/joint_map.h"

namespace stonewalk {
namespace {

constexpr int kOrder = PlannedSteps::kBezierOrder;

// The phases of the reference samples, i/(n−1).
Eigen::VectorXd SamplePhases(int n) {
  Eigen::VectorXd phase(n);
  for (int i = 0; i < n; ++i) phase(i) = static_cast<double>(i) / (n - 1);
  return phase;
}

// The quintic minimum-jerk blend σ(s) from 0 to 1.
double MinimumJerk(double s) { return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s); }

// The waist outputs of a pose: desired roll and yaw 0 and the poses' pitch (the IK holds
// the waist there; this removes its residual). The swing sole's orientation outputs keep
// the pose's values: with the knee bent mid-swing the swing ankle reaches its pitch limit,
// and a flat-sole demand there could not be tracked.
void SetWaistOutputs(double pitch, Eigen::Matrix<double, kOutputRowCount, 1>* y) {
  (*y)(kWaistRollOutput) = 0.0;
  (*y)(kWaistPitchOutput) = pitch;
  (*y)(kWaistYawOutput) = 0.0;
}

}  // namespace

GaitReference ZeroPlannedReference() {
  GaitReference r;
  r.phase = PhaseSource::kTime;
  for (Domain domain : {Domain::kDoubleSupport, Domain::kSingleSupport}) {
    DomainReference& ref = r.domains[static_cast<size_t>(domain)];
    ref.alpha = Eigen::MatrixXd::Zero(OutputCount(domain), kOrder + 1);
    ref.hip_path = Eigen::RowVectorXd::Zero(kOrder + 1);
  }
  return r;
}

PlannedSteps::PlannedSteps(const mjModel* m, const WalkingControllerSettings& settings,
                           const VirtualConstraints& constraints)
    : model_(m),
      settings_(settings),
      steps_posture_{settings.pelvis_height, settings.waist_pitch},
      stop_posture_(steps_posture_),
      constraints_(constraints),
      solver_(m, constraints, settings.ik_iterations, settings.joint_limit_margin),
      com_(m, constraints.joint_map().pelvis_body),
      state_(m->nq, m->nv, m->nu),
      fitters_{BezierFitter(SamplePhases(settings.samples), kOrder,
                            OutputCount(Domain::kDoubleSupport) + 1),
               BezierFitter(SamplePhases(settings.samples), kOrder,
                            OutputCount(Domain::kSingleSupport) + 1)},
      values_{Eigen::MatrixXd::Zero(OutputCount(Domain::kDoubleSupport) + 1, settings.samples),
              Eigen::MatrixXd::Zero(OutputCount(Domain::kSingleSupport) + 1, settings.samples)},
      fits_{Eigen::MatrixXd::Zero(OutputCount(Domain::kDoubleSupport) + 1, kOrder + 1),
            Eigen::MatrixXd::Zero(OutputCount(Domain::kSingleSupport) + 1, kOrder + 1)},
      poses_(Eigen::MatrixXd::Zero(m->nq, settings.samples)),
      momentum_(static_cast<size_t>(settings.samples), Eigen::Vector3d::Zero()),
      zmp_shift_(static_cast<size_t>(settings.samples), Eigen::Vector2d::Zero()),
      zmp_(static_cast<size_t>(settings.samples), Eigen::Vector2d::Zero()),
      no_shift_(static_cast<size_t>(settings.samples), Eigen::Vector2d::Zero()),
      com_path_(static_cast<size_t>(settings.samples)),
      other_path_(static_cast<size_t>(settings.samples)),
      hold_outputs_(constraints.MakeOutputs()),
      reference_(ZeroPlannedReference()),
      tail_(ZeroPlannedReference()),
      hold_(ZeroPlannedReference()) {
  const int spring = mj_name2id(m, mjOBJ_JOINT, kJointNames[kLeftSpring]);
  full_load_compression_ = mj_getTotalmass(m) * -m->opt.gravity[2] / m->jnt_stiffness[spring];
}

void PlannedSteps::SetPosture(const Posture& steps, const Posture& stop) {
  steps_posture_ = steps;
  stop_posture_ = stop;
}

void PlannedSteps::BeginPlan(const RobotState& state, Foot stance, const StepContext& context,
                             Motion motion) {
  state_ = state;
  context_ = context;
  work_ = 0;
  stance_ = stance;
  motion_ = motion;
  const Posture& posture = context.course_done ? stop_posture_ : steps_posture_;
  pelvis_height_ = posture[0];
  waist_pitch_ = posture[1];
}

void PlannedSteps::BeginStart(const RobotState& state, Foot stance, const StepContext& context) {
  BeginPlan(state, stance, context, Motion::kStart);
  StartMotion& s = start_;
  const SoleKinematics& stance_sole = Sole(stance);
  const SoleKinematics& swing_sole = Sole(Other(stance));
  s.p = stance_sole.position.head<2>();
  s.q = swing_sole.position.head<2>();
  s.first = settings_.initiation_shift;
  s.second = settings_.initiation_settle;
  double height = 0.0;
  s.start = MeasureCom(&height);
  s.gait = PlanningGait(height);
  s.start.position -= s.p;
  s.via = PlanInitiationZmp(s.gait, s.start, s.first, s.second,
                            LiftoffDcmOffset(s.gait, context.target - s.p));
  s.after_first = PropagateLip(s.gait, s.start, s.start.position,
                               (s.via - s.start.position) / s.first, s.first);
  s.swing_position = swing_sole.position;
  s.swing_rotation = swing_sole.rotation;
  s.start_height = state_.qpos(constraints_.joint_map().root_qpos + 2) - stance_sole.position.z();
  BeginPoses(Domain::kDoubleSupport, s.first + s.second, false);
}

PoseTarget PlannedSteps::StartTarget(double t) const {
  const StartMotion& s = start_;
  const double first = s.first, second = s.second;
  const ComState com =
      t < first
          ? PropagateLip(s.gait, s.start, s.start.position, (s.via - s.start.position) / first, t)
          : PropagateLip(s.gait, s.after_first, s.via, -s.via / second, t - first);
  const Eigen::Vector2d zmp =
      t < first ? Eigen::Vector2d(s.start.position + (s.via - s.start.position) * (t / first))
                : Eigen::Vector2d(s.via * (1.0 - (t - first) / second));
  // Each spring carries the share of the weight the lever rule gives for this ZMP.
  const Eigen::Vector2d across = (s.p - s.q);
  const double share = std::clamp((zmp + s.p - s.q).dot(across) / across.squaredNorm(), 0.0, 1.0);
  PoseTarget target;
  target.swing_position = s.swing_position;
  target.swing_rotation = s.swing_rotation;
  target.com = com.position + s.p;
  target.pelvis_height =
      s.start_height + MinimumJerk(t / (first + second)) * (pelvis_height_ - s.start_height);
  target.spring[static_cast<size_t>(stance_)] = share * full_load_compression_;
  target.spring[static_cast<size_t>(Other(stance_))] = (1.0 - share) * full_load_compression_;
  return target;
}

void PlannedSteps::BeginSwing(const RobotState& state, Foot stance, const StepContext& context) {
  BeginPlan(state, stance, context, Motion::kSwing);
  swing_plan_.valid = false;
  SwingMotion& s = swing_;
  const SoleKinematics& stance_sole = Sole(stance);
  s.p = stance_sole.position.head<2>();
  s.lift = Sole(Other(stance)).position;
  s.target = context.course_done ? Eigen::Vector2d(s.lift.head<2>()) : context.target;
  s.aim = s.target - UpdateLandingCorrection(stance, s.p, s.target, context);
  s.land =
      Eigen::Vector3d(s.aim.x(), s.aim.y(), stance_sole.position.z() - settings_.landing_depth);
  s.rotation = stance_sole.rotation;
  double height = 0.0;
  s.start = MeasureCom(&height);
  s.gait = PlanningGait(height);
  s.dt = s.gait.single_support / (settings_.samples - 1);
  s.correction =
      UpdateDcmCorrection(stance, s.start.position + s.start.velocity / s.gait.omega(), s.gait);
  // The centre of mass relative to p, at the sample times, for ZMP offset u and the
  // angular-momentum ZMP shifts (zero in the first pass).
  s.start.position -= s.p;
  std::fill(zmp_shift_.begin(), zmp_shift_.end(), Eigen::Vector2d::Zero());
  // Pass 1: the LIP alone. Its poses give the swing's angular momentum, whose ZMP shift
  // pass 2 plans around (the ZMP the ground sees stays at p + u).
  zmp_offset_ = PlanZmpOffset(s.gait, s.start, s.target - s.p);
  for (size_t i = 0; i < zmp_shift_.size(); ++i) zmp_[i] = zmp_offset_ - zmp_shift_[i];
  PropagateLipThrough(s.gait, s.start, zmp_, s.dt, &com_path_);
  BeginPoses(Domain::kSingleSupport, s.gait.single_support, true);
}

PoseTarget PlannedSteps::SwingTarget(double t) const {
  const SwingMotion& m = swing_;
  const double s = t / m.gait.single_support;
  // Horizontally minimum jerk; vertically a bump of height `clearance`, the descent to
  // `land` in the last part, and v·T·s²(1 − s), whose slope at s = 1 makes the sole
  // meet the ground moving down at v = touchdown_speed.
  const double sigma = MinimumJerk(s);
  PoseTarget pose;
  pose.swing_position.head<2>() = m.lift.head<2>() + sigma * (m.land - m.lift).head<2>();
  pose.swing_position.z() = m.lift.z() + std::pow(s, 6) * (m.land.z() - m.lift.z()) +
                            settings_.swing_clearance * 16.0 * s * s * (1.0 - s) * (1.0 - s) +
                            settings_.touchdown_speed * m.gait.single_support * s * s * (1.0 - s);
  const double toe_down =
      s < settings_.swing_pitch_end
          ? settings_.swing_pitch * std::pow(std::sin(kPi * s / settings_.swing_pitch_end), 2)
          : 0.0;
  pose.swing_rotation =
      m.rotation * Eigen::AngleAxisd(toe_down, Eigen::Vector3d::UnitY()).toRotationMatrix();
  pose.com = m.p + com_path_[static_cast<size_t>(std::lround(t / m.dt))].position;
  pose.pelvis_height = pelvis_height_;
  pose.spring[static_cast<size_t>(stance_)] = full_load_compression_;
  pose.spring[static_cast<size_t>(Other(stance_))] = 0.0;
  return pose;
}

void PlannedSteps::PlanSwingTiming() {
  SwingMotion& s = swing_;
  AngularMomentumShifts(s.gait.single_support / (settings_.samples - 1));
  const auto com_path = [&](const Eigen::Vector2d& u, std::vector<ComState>* path) {
    for (size_t i = 0; i < zmp_shift_.size(); ++i) zmp_[i] = u - zmp_shift_[i];
    PropagateLipThrough(s.gait, s.start, zmp_, s.dt, path);
    return path;
  };
  const auto dcm_at_end = [&](const std::vector<ComState>* states) {
    return Eigen::Vector2d(states->back().position + states->back().velocity / s.gait.omega());
  };
  const Eigen::Vector2d dcm_with_shift =
      dcm_at_end(com_path(Eigen::Vector2d::Zero(), &other_path_));
  PropagateLipThrough(s.gait, s.start, no_shift_, s.dt, &other_path_);
  const Eigen::Vector2d bias = dcm_with_shift - dcm_at_end(&other_path_);
  // Pass 2: u and the single-support duration for the bias. The poses are resampled over
  // the new duration; the shifts, at the same phases, scale with 1/T² (the same swing
  // made faster or slower).
  const double height = s.gait.com_height;
  const Eigen::Vector2d next_step = context_.has_next_target && !context_.course_done
                                        ? Eigen::Vector2d(context_.next_target - s.target)
                                        : NominalNextStep(s.gait, s.target - s.p);
  const StepPlan plan = PlanStep(s.gait, s.start, s.target - s.p, bias + s.correction,
                                 settings_.timing, next_step, Eigen::Vector2d(bias.x(), -bias.y()));
  zmp_offset_ = plan.zmp_offset;
  const double time_scale = s.gait.single_support / plan.single_support;
  for (Eigen::Vector2d& shift : zmp_shift_) shift *= time_scale * time_scale;
  s.gait.single_support = plan.single_support;
  s.dt = s.gait.single_support / (settings_.samples - 1);
  if (!context_.course_done) {
    // What u could not steer: move the foothold inside the window to take it up
    // (ξ_end − f falls by k(E_d − 1) per metre the foothold moves forward).
    const Eigen::Vector2d base = s.target - s.p;
    const Eigen::Vector2d end =
        PredictStepEndDcm(s.gait, s.start, base, zmp_offset_, bias + s.correction);
    const Eigen::Vector2d miss = end - NominalDcmOffset(PlanningGait(height), next_step,
                                                        Eigen::Vector2d(bias.x(), -bias.y()));
    // The prediction is affine in the foothold with the same slope on both axes.
    const double gain =
        end.x() - PredictStepEndDcm(s.gait, s.start, base + Eigen::Vector2d(1.0, 0.0), zmp_offset_,
                                    bias + s.correction)
                      .x();
    const double range = settings_.placement_range;
    const Eigen::Vector2d placed =
        (s.aim + (miss / gain).cwiseMax(-range).cwiseMin(range) - s.target)
            .cwiseMax(-settings_.placement_limit)
            .cwiseMin(settings_.placement_limit) +
        s.target;
    s.land.head<2>() = placed;
    predicted_dcm_ =
        placed + PredictStepEndDcm(s.gait, s.start, placed - s.p, zmp_offset_, bias + s.correction);
  }
  com_path(zmp_offset_, &com_path_);
  swing_plan_ = {s.p, s.dt, s.gait.omega(), false};
  BeginPoses(Domain::kSingleSupport, s.gait.single_support, false);
}

void PlannedSteps::BeginLoad(const RobotState& state, Foot front, const StepContext& context) {
  BeginPlan(state, front, context, context.course_done ? Motion::kStop : Motion::kLoad);
  const Foot rear = Other(front);
  const SoleKinematics& front_sole = Sole(front);
  const SoleKinematics& rear_sole = Sole(rear);
  const JointMap& map = constraints_.joint_map();
  LoadMotion& l = load_;
  l.front_spring = state_.qpos(map.qpos[LegJointOf(front, kSpring)]);
  l.rear_spring = state_.qpos(map.qpos[LegJointOf(rear, kSpring)]);
  double height = 0.0;
  l.start = MeasureCom(&height);
  l.rear_position = rear_sole.position;
  l.rear_rotation = rear_sole.rotation;
  load_plan_.valid = false;
  if (context.course_done) {  // come to rest with the centre of mass between the feet
    l.middle = 0.5 * (front_sole.position + rear_sole.position).head<2>();
    BeginPoses(Domain::kDoubleSupport, settings_.stop_time, false);
    return;
  }
  // The centre of pressure runs from the last single support's (rear sole + u) to the
  // front sole centre.
  l.gait = PlanningGait(height);
  l.zmp_start = rear_sole.position.head<2>() + zmp_offset_;
  l.gait.double_support = LoadDuration(l.gait, l.start, l.zmp_start, front_sole.position.head<2>());
  load_duration_ = l.gait.double_support;
  l.zmp_rate = (front_sole.position.head<2>() - l.zmp_start) / l.gait.double_support;
  load_plan_ = {l.gait, l.start, l.zmp_start, l.zmp_rate, front_sole.position.head<2>(), false};
  BeginPoses(Domain::kDoubleSupport, l.gait.double_support, false);
}

PoseTarget PlannedSteps::LoadTarget(double t) const {
  const LoadMotion& l = load_;
  const double s = t / l.gait.double_support;
  PoseTarget target;
  target.swing_position = l.rear_position;
  target.swing_rotation = l.rear_rotation;
  target.com = PropagateLip(l.gait, l.start, l.zmp_start, l.zmp_rate, t).position;
  target.pelvis_height = pelvis_height_;
  target.spring[static_cast<size_t>(stance_)] =
      l.front_spring + s * (full_load_compression_ - l.front_spring);
  target.spring[static_cast<size_t>(Other(stance_))] = (1.0 - s) * l.rear_spring;
  return target;
}

PoseTarget PlannedSteps::StopTarget(double t) const {
  const LoadMotion& l = load_;
  const double sigma = MinimumJerk(t / settings_.stop_time);
  const double half = 0.5 * full_load_compression_;
  PoseTarget target;
  target.swing_position = l.rear_position;
  target.swing_rotation = l.rear_rotation;
  target.com = l.start.position + sigma * (l.middle - l.start.position);
  target.pelvis_height = pelvis_height_;
  target.spring[static_cast<size_t>(stance_)] = l.front_spring + sigma * (half - l.front_spring);
  target.spring[static_cast<size_t>(Other(stance_))] =
      l.rear_spring + sigma * (half - l.rear_spring);
  return target;
}

PoseTarget PlannedSteps::Target(double t) const {
  PoseTarget target;
  switch (motion_) {
    case Motion::kStart:
      target = StartTarget(t);
      break;
    case Motion::kSwing:
      target = SwingTarget(t);
      break;
    case Motion::kLoad:
      target = LoadTarget(t);
      break;
    case Motion::kStop:
      target = StopTarget(t);
      break;
  }
  target.waist_pitch = waist_pitch_;
  return target;
}

void PlannedSteps::BeginPoses(Domain domain, double duration, bool with_shift) {
  domain_ = domain;
  duration_ = duration;
  with_shift_ = with_shift;
  sample_ = 0;
  pose_open_ = false;
  stage_ = Stage::kPoses;
  solver_.StartFrom(state_.qpos.data());
}

bool PlannedSteps::Advance(int budget) {
  const int n = settings_.samples;
  int left = budget > 0 ? budget : std::numeric_limits<int>::max();
  const auto spend = [&](int units) {
    left -= units;
    work_ += units;
  };
  while (stage_ == Stage::kPoses || stage_ == Stage::kSwingTiming) {
    if (left <= 0) return false;
    if (stage_ == Stage::kSwingTiming) {
      // It cannot be split: it waits for a call with its units left (or a whole budget
      // smaller than them).
      if (budget > 0 && left < std::min(budget, kSwingTimingUnits)) return false;
      PlanSwingTiming();
      spend(kSwingTimingUnits);
      continue;
    }
    if (!pose_open_) {
      const double phase = static_cast<double>(sample_) / (n - 1);
      solver_.Begin(stance_, Sole(stance_), Target(phase * duration_));
      pose_open_ = true;
    }
    spend(solver_.Iterate(left));
    if (!solver_.done()) return false;
    PoseOutputs pose = solver_.Finish();
    spend(kPoseEndUnits);
    pose_open_ = false;
    if (with_shift_)
      poses_.col(sample_) = Eigen::Map<const Eigen::VectorXd>(solver_.qpos(), model_->nq);
    SetWaistOutputs(waist_pitch_, &pose.value);
    const int rows = OutputCount(domain_);
    values_[static_cast<size_t>(domain_)].col(sample_).head(rows) = pose.value.head(rows);
    values_[static_cast<size_t>(domain_)](rows, sample_) = pose.hip;
    if (++sample_ < n) continue;
    if (with_shift_) {
      stage_ = Stage::kSwingTiming;
    } else {
      FitReference();
      stage_ = Stage::kReady;
    }
  }
  return stage_ == Stage::kReady;
}

void PlannedSteps::FitReference() {
  const int rows = OutputCount(domain_);
  const size_t index = static_cast<size_t>(domain_);
  Eigen::MatrixXd& fit = fits_[index];
  fitters_[index].Fit(values_[index], &fit);
  GaitReference& r = reference_;
  r.vd = 0.0;
  r.phase = PhaseSource::kTime;
  for (Domain each : {Domain::kDoubleSupport, Domain::kSingleSupport}) {
    // The other domain is not tracked before the next plan; it holds the end pose.
    DomainReference& ref = r.domains[static_cast<size_t>(each)];
    const int m = OutputCount(each);
    if (each == domain_) {
      ref.alpha = fit.topRows(rows);
      ref.hip_path = fit.row(rows);
    } else {
      const int shared = std::min(m, rows);
      ref.alpha.setZero();
      ref.alpha.topRows(shared).colwise() = fit.col(kOrder).head(shared);
      ref.hip_path.setConstant(fit(rows, kOrder));
    }
    ref.hip_start = fit(rows, 0);
    ref.hip_end = fit(rows, kOrder);
    ref.duration = duration_;
    ref.overrun = each == Domain::kSingleSupport ? settings_.swing_overrun : 0.0;
  }
  if (motion_ == Motion::kSwing) swing_plan_.valid = true;
  if (motion_ == Motion::kLoad) load_plan_.valid = true;
}

const GaitReference& PlannedSteps::ReferenceFrom(double elapsed) {
  if (!(elapsed > 0.0)) return reference_;
  tail_ = reference_;
  // At most 90 % in: a plan that late still gets a tenth of its curves.
  const double s0 = std::min(elapsed / duration_, 0.9);
  DomainReference& ref = tail_.domains[static_cast<size_t>(domain_)];
  BezierTail(s0, &ref.alpha);
  BezierTail(s0, &ref.hip_path);
  ref.hip_start = ref.hip_path(0);
  ref.duration = duration_ * (1.0 - s0);
  ref.overrun /= 1.0 - s0;
  return tail_;
}

const GaitReference& PlannedSteps::HoldReference(const RobotState& state, Domain domain,
                                                 Foot stance) {
  constexpr double kHorizon = 0.05;  // the curves' duration [s]; they hold after it
  constraints_.Evaluate(state, domain, stance, &hold_outputs_);
  const ActualOutputs& y = hold_outputs_;
  const int rows = OutputCount(domain);
  hold_rates_.noalias() = y.jacobian * state.qvel;
  const double hip_rate = y.hip_jacobian.dot(state.qvel);
  for (Domain each : {Domain::kDoubleSupport, Domain::kSingleSupport}) {
    DomainReference& ref = hold_.domains[static_cast<size_t>(each)];
    const int shared = std::min(OutputCount(each), rows);
    ref.alpha.setZero();
    for (int j = 0; j <= kOrder; ++j) {
      const double share = kHorizon * j / kOrder;  // a straight line in the Bernstein basis
      ref.alpha.col(j).head(shared) = y.value.head(shared) + share * hold_rates_.head(shared);
      ref.hip_path(j) = y.hip_position + share * hip_rate;
    }
    ref.hip_start = ref.hip_path(0);
    ref.hip_end = ref.hip_path(kOrder);
    ref.duration = kHorizon;
    ref.overrun = 0.0;
    ref.underrun = 0.0;
  }
  hold_.vd = 0.0;
  hold_.phase = PhaseSource::kTime;
  return hold_;
}

void PlannedSteps::AngularMomentumShifts(double dt) {
  const int n = static_cast<int>(poses_.cols());
  // Velocities by central differences of the poses, then the angular momentum about the
  // centre of mass at each pose, then its rate by central differences again.
  for (int i = 0; i < n; ++i) {
    const int lo = std::max(0, i - 1), hi = std::min(n - 1, i + 1);
    momentum_[static_cast<size_t>(i)] = com_.AngularMomentum(
        poses_.col(i).data(), poses_.col(lo).data(), poses_.col(hi).data(), (hi - lo) * dt);
  }
  const double mass = mj_getTotalmass(model_);
  for (int i = 0; i < n; ++i) {
    const int lo = std::max(0, i - 1), hi = std::min(n - 1, i + 1);
    const Eigen::Vector3d rate =
        (momentum_[static_cast<size_t>(hi)] - momentum_[static_cast<size_t>(lo)]) /
        ((hi - lo) * dt);
    zmp_shift_[static_cast<size_t>(i)] =
        AngularMomentumZmpShift(rate, mass, -model_->opt.gravity[2]);
  }
}

ComState PlannedSteps::MeasureCom(double* height) {
  const ComState com = com_.Measure(state_.qpos.data(), state_.qvel.data(), height);
  *height -= Sole(stance_).position.z();
  return com;
}

LipGait PlannedSteps::PlanningGait(double com_height) const {
  LipGait gait = settings_.gait;
  gait.com_height = com_height;
  return gait;
}

double PlannedSteps::LoadDuration(const LipGait& gait, const ComState& start,
                                  const Eigen::Vector2d& zmp_start,
                                  const Eigen::Vector2d& zmp_end) const {
  const StepTiming& timing = settings_.load_timing;
  if (!predicted_dcm_ || timing.candidates < 2) return gait.double_support;
  double best = gait.double_support, best_cost = std::numeric_limits<double>::infinity();
  for (int i = 0; i < timing.candidates; ++i) {
    const double t = CandidateDuration(timing.shortest, timing.longest, timing.candidates, i);
    const ComState end = PropagateLip(gait, start, zmp_start, (zmp_end - zmp_start) / t, t);
    const Eigen::Vector2d dcm = end.position + end.velocity / gait.omega();
    const double change = t - gait.double_support;
    const double cost = (dcm - *predicted_dcm_).squaredNorm() + timing.weight * change * change;
    if (cost < best_cost) {
      best_cost = cost;
      best = t;
    }
  }
  return best;
}

Eigen::Vector2d PlannedSteps::UpdateLandingCorrection(Foot stance, const Eigen::Vector2d& landed,
                                                      const Eigen::Vector2d& target,
                                                      const StepContext& context) {
  // Errors are kept for a left foot being placed (y mirrored for a right one).
  const double landed_mirror = stance == Foot::kLeft ? 1.0 : -1.0;
  if (aimed_target_) {
    const Eigen::Vector2d error = landed - *aimed_target_;
    landing_correction_ +=
        settings_.landing_correction_gain * Eigen::Vector2d(error.x(), landed_mirror * error.y());
    aimed_target_.reset();
  }
  if (context.course_done) return Eigen::Vector2d::Zero();
  aimed_target_ = target;
  return {landing_correction_.x(), -landed_mirror * landing_correction_.y()};
}

Eigen::Vector2d PlannedSteps::UpdateDcmCorrection(Foot stance, const Eigen::Vector2d& dcm,
                                                  const LipGait& gait) {
  // The error of the last prediction is in the frame of the step that made it, whose
  // stance was the other foot; a shift b at the end of single support arrives as E_d·b.
  const double mirror = stance == Foot::kLeft ? 1.0 : -1.0;
  if (predicted_dcm_) {
    const Eigen::Vector2d error = dcm - *predicted_dcm_;
    dcm_correction_ += settings_.dcm_correction_gain /
                       std::exp(gait.omega() * gait.double_support) *
                       Eigen::Vector2d(error.x(), -mirror * error.y());
    predicted_dcm_.reset();
  }
  return {dcm_correction_.x(), mirror * dcm_correction_.y()};
}

std::optional<Eigen::Vector2d> PlannedSteps::SwingBalanceCop(const mjData* d, double elapsed) {
  if (!swing_plan_.valid || !ready() || motion_ != Motion::kSwing) return std::nullopt;
  double height = 0.0;
  const ComState com = com_.Measure(d->qpos, d->qvel, &height);
  const double omega = swing_plan_.omega;
  const std::vector<ComState>& path = com_path_;
  // The planned ξ at this time, between the samples of the plan; past its end (a late
  // touchdown) ξ keeps diverging from the planned ZMP.
  const auto dcm = [&](const ComState& c) {
    return Eigen::Vector2d(c.position + c.velocity / omega);
  };
  const double last = static_cast<double>(path.size() - 1);
  const double phase = std::max(elapsed / swing_plan_.dt, 0.0);
  Eigen::Vector2d planned;
  if (phase >= last) {
    planned = swing_plan_.origin + zmp_offset_ +
              (dcm(path.back()) - zmp_offset_) * std::exp(omega * (phase - last) * swing_plan_.dt);
  } else {
    const size_t i = static_cast<size_t>(phase);
    const double w = phase - static_cast<double>(i);
    planned = swing_plan_.origin + (1.0 - w) * dcm(path[i]) + w * dcm(path[i + 1]);
  }
  const Eigen::Vector2d measured = com.position + com.velocity / omega;
  return DcmFeedbackZmp(zmp_offset_, measured, planned, settings_.dcm_feedback_rate, omega);
}

std::optional<Eigen::Vector2d> PlannedSteps::LoadBalanceCop(const mjData* d, double elapsed) {
  if (!load_plan_.valid) return std::nullopt;
  double height = 0.0;
  const ComState com = com_.Measure(d->qpos, d->qvel, &height);
  const LoadPlan& plan = load_plan_;
  const double omega = plan.gait.omega();
  const double duration = plan.gait.double_support;
  // The planned ξ now; past the ramp's end ξ keeps diverging from the front sole centre.
  const double t = std::max(elapsed, 0.0);
  const ComState at =
      PropagateLip(plan.gait, plan.start, plan.zmp_start, plan.zmp_rate, std::min(t, duration));
  Eigen::Vector2d planned = at.position + at.velocity / omega;
  Eigen::Vector2d zmp = plan.zmp_start + plan.zmp_rate * std::min(t, duration);
  if (t > duration)
    planned = plan.front + (planned - plan.front) * std::exp(omega * (t - duration));
  const Eigen::Vector2d measured = com.position + com.velocity / omega;
  return DcmFeedbackZmp(zmp - plan.front, measured, planned, settings_.load_feedback_rate, omega);
}

}  // namespace stonewalk
