#include "sim/walking_controller.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <cmath>
#include <memory>
#include <vector>

#include "control/bezier.h"
#include "core/error.h"
#include "model/joint_map.h"

namespace stonewalk {
namespace {

constexpr double kPi = 3.14159265358979323846;

Side ToSide(Foot foot) { return foot == Foot::kLeft ? Side::kLeft : Side::kRight; }

using Outputs = Eigen::Matrix<double, kOutputRowCount, 1>;
constexpr int kBezierOrder = 7;

// A reference of the QP controller's sizes, all zero, with hip paths: the reference the
// controllers start from (the first tick replaces it) and the planning buffer.
GaitReference ZeroReference() {
  GaitReference r;
  r.phase = PhaseSource::kTime;
  for (SupportDomain domain : {SupportDomain::kDouble, SupportDomain::kSingle}) {
    DomainReference& ref = r.domains[static_cast<size_t>(domain)];
    ref.alpha = Eigen::MatrixXd::Zero(OutputCount(domain), kBezierOrder + 1);
    ref.hip_path = Eigen::RowVectorXd::Zero(kBezierOrder + 1);
  }
  return r;
}

// The phases of the reference samples, i/(n−1).
Eigen::VectorXd SamplePhases(int n) {
  Eigen::VectorXd phase(n);
  for (int i = 0; i < n; ++i) phase(i) = static_cast<double>(i) / (n - 1);
  return phase;
}

Eigen::Matrix3d SiteRotation(const mjData* d, int site) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * site);
}

// World angular error taking `current` to `target` (small-angle, Σ cᵢ × tᵢ / 2).
Eigen::Vector3d RotationError(const Eigen::Matrix3d& current, const Eigen::Matrix3d& target) {
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) e += current.col(i).cross(target.col(i));
  return 0.5 * e;
}

// The waist outputs of a pose: desired roll and yaw 0 and the poses' pitch (the IK holds
// the waist there; this removes its residual). The swing sole's orientation outputs keep
// the pose's values: with the knee bent mid-swing the swing ankle reaches its pitch limit,
// and a flat-sole demand there could not be tracked (measured: output errors of 0.06 rad
// and V ≈ 2 each step).
void SetWaistOutputs(double pitch, Outputs* y) {
  (*y)(kWaistRollOutput) = 0.0;
  (*y)(kWaistPitchOutput) = pitch;
  (*y)(kWaistYawOutput) = 0.0;
}

// ξ̇ = ω(ξ − z): z = z_plan + (1 + k/ω)(ξ − ξ_plan) makes the error decay at rate k.
Eigen::Vector2d DcmFeedbackCop(const Eigen::Vector2d& planned_zmp, const Eigen::Vector2d& measured,
                               const Eigen::Vector2d& planned, double rate, double omega) {
  return planned_zmp + (1.0 + rate / omega) * (measured - planned);
}

// The gait file's centre of pressure at its nodes zig-zags between each Hermite–Simpson
// interval's end and middle nodes (±4 cm across the sole in the shipped gait's single
// support: the defects do not see that mode of the wrenches, as they do not see the
// accelerations', gait/collocation.h). Tracked as it is, the target rocked the stance sole
// onto its edge (0.2 rad of roll, before the underrun); 50 flat steps, seeds 1–50: 50
// complete with the trend, 49 without. Replaces `cop` by its least-squares cubic in τ.
void FitCopTrend(const std::vector<double>& tau, std::vector<Eigen::Vector2d>* cop) {
  const Eigen::Index n = static_cast<Eigen::Index>(tau.size());
  Eigen::VectorXd phase(n);
  Eigen::MatrixXd values(2, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    phase(k) = tau[static_cast<size_t>(k)];
    values.col(k) = (*cop)[static_cast<size_t>(k)];
  }
  const Bezier trend(FitBezier(phase, values, 3));
  for (Eigen::Index k = 0; k < n; ++k) (*cop)[static_cast<size_t>(k)] = trend.Evaluate(phase(k)).value;
}

// The Bernstein polynomial C(n, j) t^j (1 − t)^(n − j).
double BernsteinBasis(int n, int j, double t) {
  double binomial = 1.0;
  for (int i = 1; i <= j; ++i) binomial = binomial * (n - j + i) / i;
  return binomial * std::pow(t, j) * std::pow(1.0 - t, n - j);
}

}  // namespace

WalkingControllerSettings DefaultWalkingControllerSettings() {
  WalkingControllerSettings settings;
  // Measured on the built-in courses (docs/status.md): a faster output convergence than the
  // QP controller's default (ε 0.1), and a lower O2 dome (d2 0.6 m, top ≈ 2.5 cm) that the
  // planned swing clears by a margin instead of pressing against its barrier. With ε 0.07
  // the torso pitched 3–6° off its reference in the swing after a 50 cm step and no
  // course alternating 22 ↔ 50 cm passed; with 0.045 they do (0.03 loses random courses).
  settings.controller.qp.epsilon = 0.045;
  settings.controller.barrier_params.length_dome_depth = 0.6;
  // Nominal single support 0.55 s (the pendulum's nominal gait, 0.51 s, would walk at
  // 0.6 m/s): the load durations come out shorter than 0.10 s on average, and with 0.55 s
  // the measured speed over 50 flat steps was 0.604 m/s (0.632 with 0.51 s); with the
  // toe-down swing sole below it is 0.580 (0.53 s gives 0.602 but loses 3 of the 80 runs).
  settings.gait.single_support = 0.55;
  settings.timing = {0.40, 0.65, 26, 0.04};
  settings.dcm_feedback_rate = 4.0;
  settings.landing_correction_gain = 0.5;
  settings.placement_range = 0.01;
  settings.placement_limit = 0.015;
  settings.load_timing = {0.04, 0.16, 13, 0.04};
  // A late touchdown (measured: 50-120 ms late before most missed stones) left ξ far
  // ahead of its plan; the sole now meets the ground moving down at 0.2 m/s and keeps
  // descending past the planned end. The window margin takes up the O2 dome's few
  // millimetres at the height where a slightly tilted sole first touches.
  settings.touchdown_speed = 0.2;
  settings.swing_overrun = 0.2;
  settings.controller.window_margin = 0.005;
  // The ξ feedback goes on through the load part of double support, on both soles'
  // centre of pressure; and the poses stay 0.05 rad inside the joint ranges (the swing
  // ankle's pitch had reached its −0.8 rad stop mid-swing every step, and the sole then
  // landed tilted, its centre a few millimetres up).
  settings.load_feedback_rate = 4.0;
  settings.joint_limit_margin = 0.05;
  // The QP itself keeps the swing leg's joints inside their ranges (ClfEcbfQp's joint-limit
  // rows): mid-swing the torso pitches a few degrees off its reference and the world-flat
  // sole then asks the ankle for more than its −0.8 rad stop, whose impulse the QP's
  // dynamics do not predict. Measured: docs/status.md.
  settings.controller.joint_limit_inset = 0.0;
  // Those rows cannot keep the ankle off its stop when the pose itself needs it there:
  // early in the swing, knee bent and hip still back, a world-flat sole asks the ankle
  // for −0.8 rad. A toe-down swing sole (0.1 rad at 35 % of single support, flat from
  // 70 %) took the stops during 80 runs of 30 steps from 77 to 3. Measured: docs/status.md.
  settings.swing_pitch = 0.1;
  return settings;
}

WalkingController::PlanBuffers::PlanBuffers(const mjModel* m, const JointMap& map, int samples)
    : fitters{BezierFitter(SamplePhases(samples), kBezierOrder,
                           OutputCount(SupportDomain::kDouble) + 1),
              BezierFitter(SamplePhases(samples), kBezierOrder,
                           OutputCount(SupportDomain::kSingle) + 1)},
      values{Eigen::MatrixXd::Zero(OutputCount(SupportDomain::kDouble) + 1, samples),
             Eigen::MatrixXd::Zero(OutputCount(SupportDomain::kSingle) + 1, samples)},
      fits{Eigen::MatrixXd::Zero(OutputCount(SupportDomain::kDouble) + 1, kBezierOrder + 1),
           Eigen::MatrixXd::Zero(OutputCount(SupportDomain::kSingle) + 1, kBezierOrder + 1)},
      poses(Eigen::MatrixXd::Zero(m->nq, samples)),
      momentum(static_cast<size_t>(samples), Eigen::Vector3d::Zero()),
      zmp_shift(static_cast<size_t>(samples), Eigen::Vector2d::Zero()),
      zmp(static_cast<size_t>(samples), Eigen::Vector2d::Zero()),
      no_shift(static_cast<size_t>(samples), Eigen::Vector2d::Zero()),
      com_path(static_cast<size_t>(samples)),
      other_path(static_cast<size_t>(samples)),
      position_jacobian(RowMajor3::Zero(3, m->nv)),
      rotation_jacobian(RowMajor3::Zero(3, m->nv)),
      task_jacobian(Eigen::MatrixXd::Zero(kPoseTaskRows, kPoseVariables)),
      jjt(Eigen::MatrixXd::Zero(kPoseTaskRows, kPoseTaskRows)),
      task_error(Eigen::VectorXd::Zero(kPoseTaskRows)),
      dls_solution(Eigen::VectorXd::Zero(kPoseTaskRows)),
      step(Eigen::VectorXd::Zero(kPoseVariables)),
      dq(Eigen::VectorXd::Zero(m->nv)),
      ldlt(kPoseTaskRows),
      pose_outputs(m->nv),
      com_jacobian(RowMajor3::Zero(3, m->nv)) {
  size_t i = 0;
  for (int k = 0; k < 6; ++k) dofs[i++] = map.root_dof + k;
  for (Side side : {Side::kLeft, Side::kRight}) {
    for (LegJoint j : {kHipYaw, kHipRoll, kHipPitch, kKneePitch, kAnklePitch, kAnkleRoll}) {
      dofs[i++] = map.dof[LegJointOf(side, j)];
    }
  }
}

WalkingController::WalkingController(const mjModel* m, const WalkingControllerSettings& settings)
    : model_(m),
      settings_(settings),
      // The QP controller is sized from a reference; this all-zero one is replaced on the
      // first tick by the start reference built from the measured state (StartReference).
      controller_(m, ZeroReference(), settings.controller),
      adapter_(m),
      state_(adapter_.MakeState()),
      constraints_(MakeJointMap(m), settings.controller.legs),
      actual_(constraints_.MakeOutputs()),
      scratch_(MakeData(m)),
      scratch_state_(adapter_.MakeState()),
      plan_(m, constraints_.joint_map(), settings.samples),
      reference_(ZeroReference()) {
  const int spring = mj_name2id(m, mjOBJ_JOINT, kJointNames[kLeftSpring]);
  full_load_compression_ = mj_getTotalmass(m) * -m->opt.gravity[2] / m->jnt_stiffness[spring];
  if (settings.reference == ReferenceSource::kGait || settings.reference == ReferenceSource::kLibrary) LoadGait();
}

void WalkingController::LoadGait() {
  if (settings_.gait_entry_steps < 1) {
    throw std::invalid_argument("WalkingController: gait_entry_steps must be >= 1");
  }
  const mjModel* m = model_;
  const int foot = mj_name2id(m, mjOBJ_GEOM, "left_foot");
  if (foot < 0) throw InputError("", 0, "left_foot", "the model has no left_foot geom");
  const SoleSize sole{m->geom_size[3 * foot], m->geom_size[3 * foot + 1]};
  GaitBalance balance;
  double mean_height = 0.0;
  if (settings_.reference == ReferenceSource::kLibrary) {
    library_ = ReadGaitLibrary(settings_.library_path.empty() ? DefaultGaitLibraryPath() : settings_.library_path,
                               sole, m->nq, m->nv);
    for (GaitFile& gait : library_->gaits) {
      for (DomainReference& domain : gait.reference.domains) domain.underrun = settings_.gait_underrun;
      gait.reference.domains[static_cast<size_t>(SupportDomain::kSingle)].overrun = settings_.swing_overrun;
      library_balance_.emplace_back();
      MeasureGaitBalance(gait, &library_balance_.back(), &mean_height);
    }
    // Until the first gait step: the library's gait for the paper's nominal step.
    library_step_ = {0.366, 0.233};
    const GaitBlend blend = BlendFor(*library_, library_step_.x(), library_step_.y());
    gait_ = library_->gaits.front();
    InterpolateGait(*library_, blend, &*gait_);
    gait_last_ = gait_;
  } else {
    gait_ = ReadGaitFile(settings_.gait_path.empty() ? DefaultGaitPath() : settings_.gait_path, sole, m->nq, m->nv);
    if (settings_.gait_hip_velocity) FitHipVelocity(constraints_.joint_map(), &*gait_);
    DomainReference& ss = gait_->reference.domains[static_cast<size_t>(SupportDomain::kSingle)];
    ss.overrun = settings_.swing_overrun;  // a late touchdown finds the sole still descending
    for (DomainReference& domain : gait_->reference.domains) domain.underrun = settings_.gait_underrun;
  }
  MeasureGaitBalance(*gait_, &balance, &mean_height);
  gait_balance_ = balance.domains;
  balance_last_ = balance.domains;
  gait_step_ = balance.step;
  gait_omega_ = std::sqrt(-m->opt.gravity[2] / mean_height);
  gait_placed_ = gait_->reference;
  // kGait: the planned steps before the handover carry the pelvis at the gait's
  // post-impact height and lean the torso on the waist as it does, so that the gait's
  // first domain starts near its own orbit. kLibrary keeps the planned posture: the
  // library's gaits carry the pelvis 5.5 cm higher (1.005 m above the sole against
  // 0.95), and planned steps in that posture missed the first stones (case1, seeds 1-10:
  // 3 of 10 runs missed step 0 or 1; docs/gait_library.md).
  if (settings_.reference == ReferenceSource::kLibrary) return;
  const JointMap& map = constraints_.joint_map();
  const mjData* s = scratch_.get();
  const GaitNodes& ds = gait_->nodes[static_cast<size_t>(SupportDomain::kDouble)];
  double unused = 0.0;
  MeasureCom(ds.qpos.front().data(), ds.qvel.front().data(), &unused);
  settings_.pelvis_height = s->xpos[3 * map.pelvis_body + 2] -
                            s->site_xpos[3 * map.sole_site[static_cast<size_t>(Side::kLeft)] + 2];
  settings_.waist_pitch = ds.qpos.front()(map.qpos[kWaistPitch]);
}

void WalkingController::MeasureGaitBalance(const GaitFile& gait, GaitBalance* balance, double* mean_height) {
  // The centre of mass and the centre of pressure (from the contact wrenches) at every
  // node, relative to the stance (left, front) sole centre; then ξ = c + ċ/ω.
  const mjModel* m = model_;
  const JointMap& map = constraints_.joint_map();
  const mjData* s = scratch_.get();
  std::array<std::vector<ComState>, 2> com;
  double height_sum = 0.0;
  int count = 0;
  const auto sole_at = [&](Side side) {
    return Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(s->site_xpos + 3 * map.sole_site[static_cast<size_t>(side)]));
  };
  for (SupportDomain domain : {SupportDomain::kDouble, SupportDomain::kSingle}) {
    const size_t i = static_cast<size_t>(domain);
    const GaitNodes& nodes = gait.nodes[i];
    const DomainReference& ref = gait.reference.domains[i];
    NominalBalance& b = balance->domains[i];
    b = NominalBalance{};
    for (size_t k = 0; k < nodes.t.size(); ++k) {
      double height = 0.0;
      com[i].push_back(MeasureCom(nodes.qpos[k].data(), nodes.qvel[k].data(), &height));
      // MeasureCom left the node's kinematics in scratch_.
      const Eigen::Vector3d stance = sole_at(Side::kLeft);
      com[i].back().position -= stance.head<2>();
      height_sum += height - stance.z();
      ++count;
      b.tau.push_back((HipPosition(nodes.qpos[k].data(), Side::kLeft) - ref.hip_start) /
                      (ref.hip_end - ref.hip_start));
      Eigen::Vector2d moment = Eigen::Vector2d::Zero();
      double force = 0.0;
      const Eigen::VectorXd& w = nodes.wrench[k];
      for (int f = 0; 6 * f < w.size(); ++f) {
        const Eigen::Vector3d p = sole_at(f == 0 ? Side::kLeft : Side::kRight) - stance;
        const double fz = w(6 * f + 2);
        moment += fz * p.head<2>() + Eigen::Vector2d(-w(6 * f + 4), w(6 * f + 3));  // p + (−m_y, m_x)/f_z
        force += fz;
      }
      b.cop.push_back(moment / std::max(force, 1.0));
    }
    FitCopTrend(b.tau, &b.cop);
  }
  *mean_height = height_sum / count;
  const double omega = std::sqrt(-m->opt.gravity[2] / *mean_height);
  for (size_t i = 0; i < 2; ++i) {
    for (const ComState& c : com[i]) balance->domains[i].dcm.push_back(c.position + c.velocity / omega);
  }
  // The gait's own step: the swing (right) sole from the stance one at ss τ = 1.
  const GaitNodes& swing = gait.nodes[static_cast<size_t>(SupportDomain::kSingle)];
  double unused = 0.0;
  MeasureCom(swing.qpos.back().data(), swing.qvel.back().data(), &unused);
  balance->step = (sole_at(Side::kRight) - sole_at(Side::kLeft)).head<2>();
}

Eigen::Vector2d WalkingController::BlendBalance(const GaitBlend& blend,
                                                std::array<NominalBalance, 2>* balance) const {
  Eigen::Vector2d step = Eigen::Vector2d::Zero();
  for (size_t d = 0; d < 2; ++d) {
    NominalBalance& b = (*balance)[d];
    for (size_t k = 0; k < b.tau.size(); ++k) {
      b.tau[k] = 0.0;
      b.dcm[k].setZero();
      b.cop[k].setZero();
      for (size_t c = 0; c < 4; ++c) {
        const NominalBalance& corner = library_balance_[blend.gait[c]].domains[d];
        b.tau[k] += blend.weight[c] * corner.tau[k];
        b.dcm[k] += blend.weight[c] * corner.dcm[k];
        b.cop[k] += blend.weight[c] * corner.cop[k];
      }
    }
  }
  for (size_t c = 0; c < 4; ++c) step += blend.weight[c] * library_balance_[blend.gait[c]].step;
  return step;
}

void WalkingController::SelectStepGait(Side stance, const StepContext& context) {
  const double mirror = stance == Side::kLeft ? 1.0 : -1.0;
  const auto clamped = [&](const Eigen::Vector2d& step) {
    return Eigen::Vector2d(
        std::clamp(step.x(), library_->step_lengths.front(), library_->step_lengths.back()),
        std::clamp(-mirror * step.y(), library_->step_widths.front(), library_->step_widths.back()));
  };
  // The step just made, from the rear sole to the new stance sole (its width is toward the
  // new stance side: the y mirror of a step from this stance).
  const SoleKinematics& sole = stance == Side::kLeft ? state_.left_sole : state_.right_sole;
  const SoleKinematics& rear = stance == Side::kLeft ? state_.right_sole : state_.left_sole;
  const Eigen::Vector2d made_step = sole.position.head<2>() - rear.position.head<2>();
  const Eigen::Vector2d made = clamped(Eigen::Vector2d(made_step.x(), -made_step.y()));
  const Eigen::Vector2d ahead = clamped(context.target - gait_origin_);
  library_step_ = ahead;
  const GaitBlend blend = BlendFor(*library_, ahead.x(), ahead.y());
  InterpolateGait(*library_, blend, &*gait_);
  gait_step_ = BlendBalance(blend, &gait_balance_);
  if (settings_.gait_transition_blend) {
    const GaitBlend last = BlendFor(*library_, made.x(), made.y());
    InterpolateGait(*library_, last, &*gait_last_);
    BlendBalance(last, &balance_last_);
    // Double support: the last step's gait. Single support: coefficient j from the step
    // ahead's by w_j, the hip's range from the last step's start to the next one's end.
    constexpr std::array<double, 8> kShare{0.0, 0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.0};
    const size_t ds = static_cast<size_t>(SupportDomain::kDouble);
    const size_t ss = static_cast<size_t>(SupportDomain::kSingle);
    std::array<DomainReference, 2>& domains = gait_->reference.domains;
    const std::array<DomainReference, 2>& from = gait_last_->reference.domains;
    domains[ds] = from[ds];
    for (int j = 0; j < static_cast<int>(kShare.size()); ++j) {
      const double w = kShare[static_cast<size_t>(j)];
      domains[ss].alpha.col(j) = (1.0 - w) * from[ss].alpha.col(j) + w * domains[ss].alpha.col(j);
    }
    domains[ss].hip_start = from[ss].hip_start;
    gait_balance_[ds] = balance_last_[ds];
    // The nominal balance of single support moves from the last step's to the next one's
    // the way the curves do (the share's Bernstein sum at each node's τ).
    NominalBalance& b = gait_balance_[ss];
    const NominalBalance& a = balance_last_[ss];
    for (size_t k = 0; k < b.tau.size(); ++k) {
      const double t = std::clamp(b.tau[k], 0.0, 1.0);
      double w = 0.0;
      for (int j = 0; j < 8; ++j) {
        w += kShare[static_cast<size_t>(j)] * BernsteinBasis(7, j, t);
      }
      b.dcm[k] = (1.0 - w) * a.dcm[k] + w * b.dcm[k];
      b.cop[k] = (1.0 - w) * a.cop[k] + w * b.cop[k];
    }
  }
  gait_placed_.domains = gait_->reference.domains;
  gait_placed_.vd = gait_->reference.vd;
}

double WalkingController::HipPosition(const double* qpos, Side stance) const {
  const LegLengths& legs = settings_.controller.legs;
  const JointMap& map = constraints_.joint_map();
  const auto angle = [&](LegJoint j) { return qpos[map.qpos[LegJointOf(stance, j)]]; };
  return LinearHipPosition(legs, angle(kAnklePitch), angle(kKneePitch), angle(kHipPitch));
}

bool WalkingController::GaitTakesOver(const StepContext& context) const {
  return gait_.has_value() && !context.course_done && context.step >= settings_.gait_entry_steps;
}

Eigen::Vector2d WalkingController::GaitBalanceCop(const mjData* d, SupportDomain domain, Side stance) {
  const NominalBalance& b = gait_balance_[static_cast<size_t>(domain)];
  const DomainReference& ref = gait_->reference.domains[static_cast<size_t>(domain)];
  const double tau = std::clamp((HipPosition(d->qpos, stance) - ref.hip_start) /
                                    (ref.hip_end - ref.hip_start),
                                b.tau.front(), b.tau.back());
  // Linear between the nodes (their τ increase along the domain).
  size_t k = 0;
  while (k + 2 < b.tau.size() && b.tau[k + 1] < tau) ++k;
  const double w = std::clamp((tau - b.tau[k]) / std::max(b.tau[k + 1] - b.tau[k], 1e-9), 0.0, 1.0);
  const double mirror = stance == Side::kLeft ? 1.0 : -1.0;  // the nodes are left stance
  const Eigen::Vector2d flip(1.0, mirror);
  const Eigen::Vector2d dcm = flip.cwiseProduct((1.0 - w) * b.dcm[k] + w * b.dcm[k + 1]);
  const Eigen::Vector2d cop = flip.cwiseProduct((1.0 - w) * b.cop[k] + w * b.cop[k + 1]);
  double height = 0.0;
  const ComState com = MeasureCom(d->qpos, d->qvel, &height);
  const Eigen::Vector2d measured = com.position - gait_origin_ + com.velocity / gait_omega_;
  gait_dcm_error_ = measured - dcm;
  return DcmFeedbackCop(cop, measured, dcm, settings_.gait_dcm_feedback_rate, gait_omega_);
}

void WalkingController::StartGaitDomain(SupportDomain domain, Side stance) {
  const size_t i = static_cast<size_t>(domain);
  const DomainReference& gait = gait_->reference.domains[i];
  DomainReference& placed = gait_placed_.domains[i];
  placed = gait;
  if (library_ && settings_.gait_phase_from_entry) {
    // τ from where the hip is, keeping at least a quarter of the gait's own span (a hip
    // already that near the end keeps the gait's start: the domain is almost over).
    const double span = gait.hip_end - gait.hip_start;
    const double hip = HipPosition(state_.qpos.data(), stance);
    placed.hip_start = std::min(hip, gait.hip_end - 0.25 * span);
  }
  controller_.SetReference(gait_placed_);
}

void WalkingController::PlaceGaitSwing(Side stance, const StepContext& context) {
  // The landing's move (world): the stone's miss and the ξ share; then in the left-stance
  // frame of the curves.
  const double mirror = stance == Side::kLeft ? 1.0 : -1.0;
  const Eigen::Vector2d gait_landing = gait_origin_ + Eigen::Vector2d(gait_step_.x(), mirror * gait_step_.y());
  const Eigen::Vector2d move =
      context.target - gait_landing + settings_.gait_placement_gain.cwiseProduct(gait_dcm_error_);
  // Linearised about a vertical swing leg, the sole lands −(Lc + Lt)·Δslope forward and
  // −(Lc + Lt)·Δroll to the left (virtual_constraints.h: the slope is the swing thigh's
  // absolute pitch plus the knee's share, the roll the hips' difference). The move comes
  // in over the first part of the swing: s(τ) with Bézier coefficients 0, 0, ½, 1, …, 1
  // (at rest at τ = 0, 0.86 of the move at τ = 0.5, all of it at rest at τ = 1).
  constexpr std::array<double, 8> kRamp{0.0, 0.0, 0.5, 1.0, 1.0, 1.0, 1.0, 1.0};
  const LegLengths& legs = settings_.controller.legs;
  const double leg = legs.calf + legs.thigh;
  const size_t ss = static_cast<size_t>(SupportDomain::kSingle);
  const Eigen::MatrixXd& nominal = gait_->reference.domains[ss].alpha;
  Eigen::MatrixXd& placed = gait_placed_.domains[ss].alpha;
  for (int j = 0; j < static_cast<int>(kRamp.size()); ++j) {
    placed(kSwingSlope, j) = nominal(kSwingSlope, j) - kRamp[static_cast<size_t>(j)] * move.x() / leg;
    placed(kSwingLegRoll, j) =
        nominal(kSwingLegRoll, j) - kRamp[static_cast<size_t>(j)] * mirror * move.y() / leg;
  }
  controller_.SetReference(gait_placed_);
}

void WalkingController::Tick(const mjData* d, const StepContext& context, TickRecord& record) {
  const bool entering = !started_ || context.domain != last_domain_ ||
                        context.stance != last_stance_ ||
                        context.domain_start_time != last_domain_start_;
  const Side stance = ToSide(context.stance);
  const bool unloaded = (phase_ == Phase::kUnload || (phase_ == Phase::kGait && gait_unloading_)) &&
                        context.domain == Domain::kSingleSupport;
  if (entering && !unloaded) {
    adapter_.Update(d, &state_);
    phase_start_ = d->time;
    if (!started_) {
      phase_ = Phase::kStart;
      controller_.SetReference(StartReference(stance, context));
    } else if (GaitTakesOver(context)) {
      phase_ = Phase::kGait;
      const SoleKinematics& sole = stance == Side::kLeft ? state_.left_sole : state_.right_sole;
      gait_origin_ = sole.position.head<2>();
      gait_settled_ = context.domain == Domain::kSingleSupport || settings_.gait_impact_settle <= 0.0;
      gait_unloading_ = false;
      if (library_ && context.domain == Domain::kDoubleSupport) SelectStepGait(stance, context);
      StartGaitDomain(context.domain == Domain::kSingleSupport ? SupportDomain::kSingle : SupportDomain::kDouble,
                      stance);
    } else if (context.domain == Domain::kSingleSupport) {
      phase_ = Phase::kSwing;
      controller_.SetReference(SwingReference(stance, context));
    } else {
      phase_ = Phase::kLoad;
      controller_.SetReference(LoadReference(stance, context));
    }
  } else if ((phase_ == Phase::kStart || phase_ == Phase::kLoad) && !context.course_done &&
             d->time - phase_start_ >=
                 (phase_ == Phase::kStart ? settings_.initiation_shift + settings_.initiation_settle
                                          : load_duration_)) {
    adapter_.Update(d, &state_);
    phase_ = Phase::kUnload;
    phase_start_ = d->time;
    controller_.SetReference(SwingReference(stance, context));
  } else if (phase_ == Phase::kGait && library_ && settings_.gait_early_unload && !gait_unloading_ &&
             context.domain == Domain::kDoubleSupport && !context.course_done &&
             HipPosition(d->qpos, stance) >=
                 gait_->reference.domains[static_cast<size_t>(SupportDomain::kDouble)].hip_end) {
    // The hip has passed the double support's end: the swing begins (its τ from here).
    adapter_.Update(d, &state_);
    gait_unloading_ = true;
    gait_settled_ = true;
    phase_start_ = d->time;
    StartGaitDomain(SupportDomain::kSingle, stance);
  } else if (phase_ == Phase::kGait && !gait_settled_ &&
             d->time - phase_start_ >= settings_.gait_impact_settle - 1e-9) {
    // The impact has settled: a new domain start for the QP controller re-takes the entry
    // blend's offsets (τ is state-based, so it does not restart).
    gait_settled_ = true;
    phase_start_ = d->time;
  }
  controller_.SetStepBarriers(settings_.controller.step_barriers &&
                              (phase_ != Phase::kGait || settings_.gait_step_barriers));
  // The gait steps' barrier tuning, set only when a tick moves into or out of them.
  if ((phase_ == Phase::kGait) != gait_barrier_tuning_) {
    gait_barrier_tuning_ = phase_ == Phase::kGait;
    if (gait_barrier_tuning_) {
      StepBarrierParams geometry = settings_.controller.barrier_params;
      geometry.start_margin = settings_.gait_barrier_start_margin;
      controller_.SetBarrierTuning(settings_.gait_ecbf, geometry);
    } else {
      controller_.SetBarrierTuning(settings_.controller.qp.ecbf, settings_.controller.barrier_params);
    }
  }
  started_ = true;
  last_domain_ = context.domain;
  last_stance_ = context.stance;
  last_domain_start_ = context.domain_start_time;

  // The controller sees each part as a domain of its own (its τ and entry blend restart).
  StepContext inner = context;
  inner.domain_start_time = phase_start_;
  if (phase_ == Phase::kUnload || (phase_ == Phase::kGait && gait_unloading_)) {
    inner.domain = Domain::kSingleSupport;
  }
  const bool balancing = settings_.dcm_feedback_rate > 0.0 && swing_plan_.valid &&
                         (phase_ == Phase::kSwing || phase_ == Phase::kUnload) &&
                         inner.domain == Domain::kSingleSupport;
  const bool loading = settings_.load_feedback_rate > 0.0 && load_plan_.valid &&
                       phase_ == Phase::kLoad;
  const bool gait_balancing = phase_ == Phase::kGait && settings_.gait_dcm_feedback_rate > 0.0;
  const SupportDomain support =
      inner.domain == Domain::kSingleSupport ? SupportDomain::kSingle : SupportDomain::kDouble;
  controller_.SetCopTarget(
      gait_balancing ? std::optional<Eigen::Vector2d>(GaitBalanceCop(d, support, stance))
      : balancing    ? std::optional<Eigen::Vector2d>(BalanceCop(d))
      : loading      ? std::optional<Eigen::Vector2d>(LoadBalanceCop(d))
                     : std::nullopt);
  if (phase_ == Phase::kGait && settings_.gait_swing_placement && support == SupportDomain::kSingle) {
    PlaceGaitSwing(stance, context);
  }
  controller_.Tick(d, inner, record);
}

const GaitReference& WalkingController::StartReference(Side stance, const StepContext& context) {
  // Gait initiation: the ZMP moves away from the stance foot, then onto it, so that at the
  // end the divergent component is where step 0 needs it (lip_step_planner.h).
  const SoleKinematics& stance_sole = stance == Side::kLeft ? state_.left_sole : state_.right_sole;
  const SoleKinematics& swing_sole = stance == Side::kLeft ? state_.right_sole : state_.left_sole;
  const Eigen::Vector2d p = stance_sole.position.head<2>();
  const Eigen::Vector2d q = swing_sole.position.head<2>();
  const double first = settings_.initiation_shift, second = settings_.initiation_settle;
  double height = 0.0;
  ComState start = MeasureCom(stance, &height);
  const LipGait gait = PlanningGait(height);
  start.position -= p;
  const Eigen::Vector2d via =
      PlanInitiationZmp(gait, start, first, second, LiftoffDcmOffset(gait, context.target - p));
  const ComState after_first =
      PropagateLip(gait, start, start.position, (via - start.position) / first, first);
  const Eigen::Vector3d swing_position = swing_sole.position;
  const Eigen::Matrix3d swing_rotation = swing_sole.rotation;
  const double full = full_load_compression_;
  const double start_height =
      state_.qpos(constraints_.joint_map().root_qpos + 2) - stance_sole.position.z();
  FitReference(SupportDomain::kDouble, stance, first + second, [&](double t) {
    const ComState com =
        t < first ? PropagateLip(gait, start, start.position, (via - start.position) / first, t)
                  : PropagateLip(gait, after_first, via, -via / second, t - first);
    const Eigen::Vector2d zmp = t < first ? Eigen::Vector2d(start.position + (via - start.position) * (t / first))
                                          : Eigen::Vector2d(via * (1.0 - (t - first) / second));
    // Each spring carries the share of the weight the lever rule gives for this ZMP.
    const Eigen::Vector2d across = (p - q);
    const double share = std::clamp((zmp + p - q).dot(across) / across.squaredNorm(), 0.0, 1.0);
    PoseTarget target;
    target.swing_position = swing_position;
    target.swing_rotation = swing_rotation;
    target.com = com.position + p;
    const double s = t / (first + second);
    target.pelvis_height =
        start_height + s * s * s * (10.0 - 15.0 * s + 6.0 * s * s) * (settings_.pelvis_height - start_height);
    target.spring[static_cast<size_t>(stance)] = share * full;
    target.spring[static_cast<size_t>(Opposite(stance))] = (1.0 - share) * full;
    return target;
  });
  return reference_;
}

const GaitReference& WalkingController::SwingReference(Side stance, const StepContext& context) {
  const SoleKinematics& stance_sole = stance == Side::kLeft ? state_.left_sole : state_.right_sole;
  const SoleKinematics& swing_sole = stance == Side::kLeft ? state_.right_sole : state_.left_sole;
  const Eigen::Vector2d p = stance_sole.position.head<2>();
  const Eigen::Vector3d lift = swing_sole.position;
  const Eigen::Vector2d target =
      context.course_done ? Eigen::Vector2d(lift.head<2>()) : context.target;
  const Eigen::Vector2d aim = target - UpdateLandingCorrection(stance, p, target, context);
  Eigen::Vector3d land(aim.x(), aim.y(), stance_sole.position.z() - settings_.landing_depth);
  double height = 0.0;
  ComState start = MeasureCom(stance, &height);
  LipGait gait = PlanningGait(height);
  const int n = settings_.samples;
  double dt = gait.single_support / (n - 1);
  const Eigen::Vector2d correction =
      UpdateDcmCorrection(stance, start.position + start.velocity / gait.omega(), gait);

  // The centre of mass relative to p, at the sample times, for ZMP offset u and the
  // angular-momentum ZMP shifts (zero in the first pass).
  start.position -= p;
  std::vector<Eigen::Vector2d>& shift = plan_.zmp_shift;
  std::fill(shift.begin(), shift.end(), Eigen::Vector2d::Zero());
  const auto com_path = [&](const Eigen::Vector2d& u, std::vector<ComState>* path) {
    for (size_t i = 0; i < shift.size(); ++i) plan_.zmp[i] = u - shift[i];
    PropagateLipThrough(gait, start, plan_.zmp, dt, path);
    return path;
  };
  const std::vector<ComState>& path = plan_.com_path;
  const Eigen::Matrix3d rotation = stance_sole.rotation;
  const double compression = full_load_compression_;
  const double clearance = settings_.swing_clearance;
  const auto targets = [&](double t) {
    const double s = t / gait.single_support;
    // Horizontally minimum jerk; vertically a bump of height `clearance`, the descent to
    // `land` in the last part, and v·T·s²(1 − s), whose slope at s = 1 makes the sole
    // meet the ground moving down at v = touchdown_speed.
    const double sigma = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
    PoseTarget pose;
    pose.swing_position.head<2>() = lift.head<2>() + sigma * (land - lift).head<2>();
    pose.swing_position.z() = lift.z() + std::pow(s, 6) * (land.z() - lift.z()) +
                              clearance * 16.0 * s * s * (1.0 - s) * (1.0 - s) +
                              settings_.touchdown_speed * gait.single_support * s * s * (1.0 - s);
    const double toe_down =
        s < settings_.swing_pitch_end
            ? settings_.swing_pitch * std::pow(std::sin(kPi * s / settings_.swing_pitch_end), 2)
            : 0.0;
    pose.swing_rotation = rotation * Eigen::AngleAxisd(toe_down, Eigen::Vector3d::UnitY()).toRotationMatrix();
    pose.com = p + path[static_cast<size_t>(std::lround(t / dt))].position;
    pose.pelvis_height = settings_.pelvis_height;
    pose.spring[static_cast<size_t>(stance)] = compression;
    pose.spring[static_cast<size_t>(Opposite(stance))] = 0.0;
    return pose;
  };
  // Pass 1: the LIP alone. Its poses give the swing's angular momentum, whose ZMP shift
  // pass 2 plans around (the ZMP the ground sees stays at p + u).
  zmp_offset_ = PlanZmpOffset(gait, start, target - p);
  com_path(zmp_offset_, &plan_.com_path);
  FitReference(SupportDomain::kSingle, stance, gait.single_support, targets, &shift);
  const auto dcm_at_end = [&](const std::vector<ComState>* states) {
    return Eigen::Vector2d(states->back().position + states->back().velocity / gait.omega());
  };
  const Eigen::Vector2d dcm_with_shift =
      dcm_at_end(com_path(Eigen::Vector2d::Zero(), &plan_.other_path));
  PropagateLipThrough(gait, start, plan_.no_shift, dt, &plan_.other_path);
  const Eigen::Vector2d bias = dcm_with_shift - dcm_at_end(&plan_.other_path);
  // Pass 2: u and the single-support duration for the bias. The poses are resampled over
  // the new duration; the shifts, at the same phases, scale with 1/T² (the same swing
  // made faster or slower).
  const Eigen::Vector2d next_step = context.has_next_target && !context.course_done
                                        ? Eigen::Vector2d(context.next_target - target)
                                        : NominalNextStep(gait, target - p);
  const StepPlan plan = PlanStep(gait, start, target - p, bias + correction, settings_.timing,
                                 next_step, Eigen::Vector2d(bias.x(), -bias.y()));
  zmp_offset_ = plan.zmp_offset;
  const double time_scale = gait.single_support / plan.single_support;
  for (Eigen::Vector2d& s : shift) s *= time_scale * time_scale;
  gait.single_support = plan.single_support;
  dt = gait.single_support / (n - 1);
  if (!context.course_done) {
    // What u could not steer: move the foothold inside the window to take it up
    // (ξ_end − f falls by k(E_d − 1) per metre the foothold moves forward).
    const Eigen::Vector2d base = target - p;
    const Eigen::Vector2d end = PredictStepEndDcm(gait, start, base, zmp_offset_, bias + correction);
    const Eigen::Vector2d miss =
        end - NominalDcmOffset(PlanningGait(height), next_step, Eigen::Vector2d(bias.x(), -bias.y()));
    // The prediction is affine in the foothold with the same slope on both axes.
    const double gain = end.x() - PredictStepEndDcm(gait, start, base + Eigen::Vector2d(1.0, 0.0),
                                                    zmp_offset_, bias + correction).x();
    const double range = settings_.placement_range;
    const Eigen::Vector2d placed =
        (aim + (miss / gain).cwiseMax(-range).cwiseMin(range) - target)
            .cwiseMax(-settings_.placement_limit)
            .cwiseMin(settings_.placement_limit) +
        target;
    land.head<2>() = placed;
    predicted_dcm_ =
        placed + PredictStepEndDcm(gait, start, placed - p, zmp_offset_, bias + correction);
  }
  com_path(zmp_offset_, &plan_.com_path);
  swing_plan_ = {p, dt, gait.omega(), true};
  FitReference(SupportDomain::kSingle, stance, gait.single_support, targets);
  return reference_;
}

const GaitReference& WalkingController::LoadReference(Side front, const StepContext& context) {
  const Side rear = Opposite(front);
  const SoleKinematics& front_sole = front == Side::kLeft ? state_.left_sole : state_.right_sole;
  const SoleKinematics& rear_sole = front == Side::kLeft ? state_.right_sole : state_.left_sole;
  const JointMap& map = constraints_.joint_map();
  const double front_spring = state_.qpos(map.qpos[LegJointOf(front, kSpring)]);
  const double rear_spring = state_.qpos(map.qpos[LegJointOf(rear, kSpring)]);
  const double full = full_load_compression_;
  double height = 0.0;
  const ComState start = MeasureCom(front, &height);
  const Eigen::Vector3d rear_position = rear_sole.position;
  const Eigen::Matrix3d rear_rotation = rear_sole.rotation;

  load_plan_.valid = false;
  if (context.course_done) {  // come to rest with the centre of mass between the feet
    const Eigen::Vector2d middle = 0.5 * (front_sole.position + rear_sole.position).head<2>();
    const double duration = settings_.stop_time;
    FitReference(SupportDomain::kDouble, front, duration, [&](double t) {
      const double s = t / duration;
      const double sigma = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
      PoseTarget target;
      target.swing_position = rear_position;
      target.swing_rotation = rear_rotation;
      target.com = start.position + sigma * (middle - start.position);
      target.pelvis_height = settings_.pelvis_height;
      target.spring[static_cast<size_t>(front)] = front_spring + sigma * (0.5 * full - front_spring);
      target.spring[static_cast<size_t>(rear)] = rear_spring + sigma * (0.5 * full - rear_spring);
      return target;
    });
    return reference_;
  }
  // The centre of pressure runs from the last single support's (rear sole + u) to the
  // front sole centre.
  LipGait gait = PlanningGait(height);
  const Eigen::Vector2d zmp_start = rear_sole.position.head<2>() + zmp_offset_;
  gait.double_support = LoadDuration(gait, start, zmp_start, front_sole.position.head<2>());
  load_duration_ = gait.double_support;
  const Eigen::Vector2d zmp_rate = (front_sole.position.head<2>() - zmp_start) / gait.double_support;
  load_plan_ = {gait, start, zmp_start, zmp_rate, front_sole.position.head<2>(), true};
  FitReference(SupportDomain::kDouble, front, gait.double_support, [&](double t) {
    const double s = t / gait.double_support;
    PoseTarget target;
    target.swing_position = rear_position;
    target.swing_rotation = rear_rotation;
    target.com = PropagateLip(gait, start, zmp_start, zmp_rate, t).position;
    target.pelvis_height = settings_.pelvis_height;
    target.spring[static_cast<size_t>(front)] = front_spring + s * (full - front_spring);
    target.spring[static_cast<size_t>(rear)] = (1.0 - s) * rear_spring;
    return target;
  });
  return reference_;
}

template <typename Targets>
void WalkingController::FitReference(SupportDomain domain, Side stance, double duration,
                                     const Targets& targets,
                                     std::vector<Eigen::Vector2d>* zmp_shift) {
  const int n = settings_.samples;
  const int rows = OutputCount(domain);
  const size_t index = static_cast<size_t>(domain);
  Eigen::MatrixXd& values = plan_.values[index];  // the outputs, then δp_hip
  mju_copy(scratch_->qpos, state_.qpos.data(), model_->nq);
  Outputs y;
  double hip = 0.0;
  for (int i = 0; i < n; ++i) {
    const double phase = static_cast<double>(i) / (n - 1);
    SolvePose(stance, targets(phase * duration), &y, &hip);
    if (zmp_shift != nullptr) {
      plan_.poses.col(i) = Eigen::Map<const Eigen::VectorXd>(scratch_->qpos, model_->nq);
    }
    SetWaistOutputs(settings_.waist_pitch, &y);
    values.col(i).head(rows) = y.head(rows);
    values(rows, i) = hip;
  }
  if (zmp_shift != nullptr) AngularMomentumShifts(duration / (n - 1), zmp_shift);
  Eigen::MatrixXd& fit = plan_.fits[index];
  plan_.fitters[index].Fit(values, &fit);

  GaitReference& r = reference_;
  r.vd = 0.0;
  r.phase = PhaseSource::kTime;
  for (SupportDomain each : {SupportDomain::kDouble, SupportDomain::kSingle}) {
    // The other domain is not tracked before the next SetReference; it holds the end pose.
    DomainReference& ref = r.domains[static_cast<size_t>(each)];
    const int m = OutputCount(each);
    if (each == domain) {
      ref.alpha = fit.topRows(rows);
      ref.hip_path = fit.row(rows);
    } else {
      const int shared = std::min(m, rows);
      ref.alpha.setZero();
      ref.alpha.topRows(shared).colwise() = fit.col(kBezierOrder).head(shared);
      ref.hip_path.setConstant(fit(rows, kBezierOrder));
    }
    ref.hip_start = fit(rows, 0);
    ref.hip_end = fit(rows, kBezierOrder);
    ref.duration = duration;
    ref.overrun = each == SupportDomain::kSingle ? settings_.swing_overrun : 0.0;
  }
}

void WalkingController::AngularMomentumShifts(double dt, std::vector<Eigen::Vector2d>* shift) {
  const mjModel* m = model_;
  mjData* s = scratch_.get();
  const int body = constraints_.joint_map().pelvis_body;
  const Eigen::MatrixXd& poses = plan_.poses;
  std::vector<Eigen::Vector3d>& momentum = plan_.momentum;
  const int n = static_cast<int>(poses.cols());
  // Velocities by central differences of the poses, then the angular momentum about the
  // centre of mass at each pose, then its rate by central differences again.
  for (int i = 0; i < n; ++i) {
    const int lo = std::max(0, i - 1), hi = std::min(n - 1, i + 1);
    mj_differentiatePos(m, s->qvel, (hi - lo) * dt, poses.col(lo).data(), poses.col(hi).data());
    mju_copy(s->qpos, poses.col(i).data(), m->nq);
    mj_kinematics(m, s);
    mj_comPos(m, s);
    mj_comVel(m, s);
    mj_subtreeVel(m, s);
    momentum[static_cast<size_t>(i)] = Eigen::Map<const Eigen::Vector3d>(s->subtree_angmom + 3 * body);
  }
  const double mass = mj_getTotalmass(m);
  shift->resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int lo = std::max(0, i - 1), hi = std::min(n - 1, i + 1);
    const Eigen::Vector3d rate = (momentum[static_cast<size_t>(hi)] - momentum[static_cast<size_t>(lo)]) / ((hi - lo) * dt);
    (*shift)[static_cast<size_t>(i)] = AngularMomentumZmpShift(rate, mass, -m->opt.gravity[2]);
  }
}

LipGait WalkingController::PlanningGait(double com_height) const {
  LipGait gait = settings_.gait;
  gait.com_height = com_height;
  return gait;
}

double WalkingController::LoadDuration(const LipGait& gait, const ComState& start,
                                       const Eigen::Vector2d& zmp_start,
                                       const Eigen::Vector2d& zmp_end) const {
  const DoubleSupportTiming& timing = settings_.load_timing;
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

Eigen::Vector2d WalkingController::UpdateLandingCorrection(Side stance, const Eigen::Vector2d& landed,
                                                           const Eigen::Vector2d& target,
                                                           const StepContext& context) {
  // Errors are kept for a left foot being placed (y mirrored for a right one).
  const double landed_mirror = stance == Side::kLeft ? 1.0 : -1.0;
  if (aimed_target_) {
    const Eigen::Vector2d error = landed - *aimed_target_;
    landing_correction_ += settings_.landing_correction_gain *
                           Eigen::Vector2d(error.x(), landed_mirror * error.y());
    aimed_target_.reset();
  }
  if (context.course_done) return Eigen::Vector2d::Zero();
  aimed_target_ = target;
  return {landing_correction_.x(), -landed_mirror * landing_correction_.y()};
}

Eigen::Vector2d WalkingController::UpdateDcmCorrection(Side stance, const Eigen::Vector2d& dcm,
                                                       const LipGait& gait) {
  // The error of the last prediction is in the frame of the step that made it, whose
  // stance was the other foot; a shift b at the end of single support arrives as E_d·b.
  const double mirror = stance == Side::kLeft ? 1.0 : -1.0;
  if (predicted_dcm_) {
    const Eigen::Vector2d error = dcm - *predicted_dcm_;
    dcm_correction_ += settings_.dcm_correction_gain / std::exp(gait.omega() * gait.double_support) *
                       Eigen::Vector2d(error.x(), -mirror * error.y());
    predicted_dcm_.reset();
  }
  return {dcm_correction_.x(), mirror * dcm_correction_.y()};
}

ComState WalkingController::MeasureCom(Side stance, double* height) {
  const SoleKinematics& sole = stance == Side::kLeft ? state_.left_sole : state_.right_sole;
  const ComState com = MeasureCom(state_.qpos.data(), state_.qvel.data(), height);
  *height -= sole.position.z();
  return com;
}

ComState WalkingController::MeasureCom(const double* qpos, const double* qvel, double* height) {
  const mjModel* m = model_;
  mjData* s = scratch_.get();
  const int body = constraints_.joint_map().pelvis_body;
  mju_copy(s->qpos, qpos, m->nq);
  mj_kinematics(m, s);
  mj_comPos(m, s);
  RowMajor3& jacobian = plan_.com_jacobian;
  mj_jacSubtreeCom(m, s, jacobian.data(), body);
  ComState com;
  com.position = Eigen::Map<const Eigen::Vector2d>(s->subtree_com + 3 * body);
  com.velocity = (jacobian * Eigen::Map<const Eigen::VectorXd>(qvel, m->nv)).head<2>();
  *height = s->subtree_com[3 * body + 2];
  return com;
}

Eigen::Vector2d WalkingController::LoadBalanceCop(const mjData* d) {
  double height = 0.0;
  const ComState com = MeasureCom(d->qpos, d->qvel, &height);
  const LoadPlan& plan = load_plan_;
  const double omega = plan.gait.omega();
  const double duration = plan.gait.double_support;
  // The planned ξ now; past the ramp's end ξ keeps diverging from the front sole centre.
  const double t = std::max(d->time - phase_start_, 0.0);
  const ComState at = PropagateLip(plan.gait, plan.start, plan.zmp_start, plan.zmp_rate,
                                   std::min(t, duration));
  Eigen::Vector2d planned = at.position + at.velocity / omega;
  Eigen::Vector2d zmp = plan.zmp_start + plan.zmp_rate * std::min(t, duration);
  if (t > duration) planned = plan.front + (planned - plan.front) * std::exp(omega * (t - duration));
  const Eigen::Vector2d measured = com.position + com.velocity / omega;
  return DcmFeedbackCop(zmp - plan.front, measured, planned, settings_.load_feedback_rate, omega);
}

Eigen::Vector2d WalkingController::BalanceCop(const mjData* d) {
  double height = 0.0;
  const ComState com = MeasureCom(d->qpos, d->qvel, &height);
  const double omega = swing_plan_.omega;
  const std::vector<ComState>& path = plan_.com_path;
  // The planned ξ at this time, between the samples of the plan; past its end (a late
  // touchdown) ξ keeps diverging from the planned ZMP.
  const auto dcm = [&](const ComState& c) { return Eigen::Vector2d(c.position + c.velocity / omega); };
  const double last = static_cast<double>(path.size() - 1);
  const double phase = std::max((d->time - phase_start_) / swing_plan_.dt, 0.0);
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
  return DcmFeedbackCop(zmp_offset_, measured, planned, settings_.dcm_feedback_rate, omega);
}

void WalkingController::SolvePose(Side stance, const PoseTarget& target, Outputs* outputs,
                                  double* hip) {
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

  // Variables: the free base and the 12 actuated leg joints; waist set, springs set.
  const std::array<int, kPoseVariables>& dofs = plan_.dofs;
  for (Joint j : {kWaistYaw, kWaistRoll}) s->qpos[map.qpos[j]] = 0.0;
  s->qpos[map.qpos[kWaistPitch]] = settings_.waist_pitch;
  for (Side side : {Side::kLeft, Side::kRight}) {
    s->qpos[map.qpos[LegJointOf(side, kSpring)]] = target.spring[static_cast<size_t>(side)];
  }
  const int n = kPoseVariables;
  constexpr int kRows = kPoseTaskRows;
  RowMajor3& jp = plan_.position_jacobian;
  RowMajor3& jr = plan_.rotation_jacobian;
  Eigen::MatrixXd& jac = plan_.task_jacobian;
  Eigen::VectorXd& err = plan_.task_error;
  Eigen::VectorXd& dq = plan_.dq;
  Eigen::VectorXd& step = plan_.step;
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
    err.segment<3>(6) =
        target.swing_position - Eigen::Map<const Eigen::Vector3d>(s->site_xpos + 3 * swing_site);
    err.segment<3>(9) = RotationError(SiteRotation(s, swing_site), target.swing_rotation);
    mj_jacBody(m, s, nullptr, jr.data(), map.pelvis_body);
    put(12, jr);
    err.segment<3>(12) = RotationError(
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(s->xmat + 9 * map.pelvis_body),
        upright);
    mj_jacSubtreeCom(m, s, jp.data(), map.pelvis_body);
    for (int c = 0; c < n; ++c) {
      jac.block<2, 1>(15, c) = jp.block<2, 1>(0, dofs[static_cast<size_t>(c)]);
    }
    err.segment<2>(15) = target.com - Eigen::Map<const Eigen::Vector2d>(s->subtree_com + 3 * map.pelvis_body);
    mj_jacBody(m, s, jp.data(), nullptr, map.pelvis_body);
    for (int c = 0; c < n; ++c) jac(17, c) = jp(2, dofs[static_cast<size_t>(c)]);
    err(17) = stance_position.z() + target.pelvis_height - s->xpos[3 * map.pelvis_body + 2];
    if (err.norm() < 1e-7) break;
    // Damped least squares, Δ = Jᵀ (J Jᵀ + λ² I)⁻¹ e, with the step capped at 0.1.
    plan_.jjt.noalias() = jac * jac.transpose();
    plan_.jjt += 1e-4 * Eigen::MatrixXd::Identity(kRows, kRows);
    plan_.ldlt.compute(plan_.jjt);
    plan_.dls_solution = plan_.ldlt.solve(err);
    step.noalias() = jac.transpose() * plan_.dls_solution;
    if (step.norm() > 0.1) step *= 0.1 / step.norm();
    dq.setZero();
    for (int c = 0; c < n; ++c) dq(dofs[static_cast<size_t>(c)]) = step(c);
    mj_integratePos(m, s->qpos, dq.data(), 1.0);
    for (int j = 0; j < m->njnt; ++j) {
      if (m->jnt_type[j] != mjJNT_HINGE || !m->jnt_limited[j]) continue;
      mjtNum& q = s->qpos[m->jnt_qposadr[j]];
      q = std::clamp(q, m->jnt_range[2 * j] + settings_.joint_limit_margin,
                     m->jnt_range[2 * j + 1] - settings_.joint_limit_margin);
    }
  }
  mju_zero(s->qvel, m->nv);
  mj_forward(m, s);
  adapter_.Update(s, &scratch_state_);
  ActualOutputs& pose = plan_.pose_outputs;
  constraints_.Evaluate(scratch_state_, SupportDomain::kSingle, stance, &pose);
  *outputs = pose.value;
  *hip = pose.hip_position;
}

ControllerFactory WalkingControllerFactory(const Scenario& scenario,
                                           const WalkingControllerSettings& settings) {
  if (settings.reference == ReferenceSource::kGait) {
    // Read now, so that a bad file fails before the run (the controller reads it again
    // for its model). The DURUS model: a free joint (7 qpos, 6 dofs) and kJointCount
    // hinges and slides; SoleSize only scales α, which is not used here.
    const std::string path = settings.gait_path.empty() ? DefaultGaitPath() : settings.gait_path;
    const GaitFile gait = ReadGaitFile(path, SoleSize{0.1, 0.05}, 7 + kJointCount, 6 + kJointCount);
    if (std::abs(gait.reference.vd - scenario.walk.speed) > 1e-6) {
      throw InputError(scenario.source, 0, "walk.speed",
                       "the gait " + path + " walks at vd = " + std::to_string(gait.reference.vd) +
                           " m/s, not " + std::to_string(scenario.walk.speed));
    }
  }
  if (settings.reference == ReferenceSource::kLibrary) {
    const std::string path = settings.library_path.empty() ? DefaultGaitLibraryPath() : settings.library_path;
    const GaitLibrary library = ReadGaitLibrary(path, SoleSize{0.1, 0.05}, 7 + kJointCount, 6 + kJointCount);
    if (std::abs(library.vd - scenario.walk.speed) > 1e-6) {
      throw InputError(scenario.source, 0, "walk.speed",
                       "the gait library " + path + " walks at vd = " + std::to_string(library.vd) +
                           " m/s, not " + std::to_string(scenario.walk.speed));
    }
    // Every step the course asks for must lie inside the library's grid.
    const auto refuse = [&](const char* key, double lo, double hi, const std::vector<double>& grid) {
      if (lo < grid.front() - 1e-9 || hi > grid.back() + 1e-9) {
        throw InputError(scenario.source, 0, key,
                         "steps of " + std::to_string(lo) + " to " + std::to_string(hi) +
                             " m are outside the gait library's " + std::to_string(grid.front()) + " to " +
                             std::to_string(grid.back()) + " m (" + path + ")");
      }
    };
    const TerrainSettings& t = scenario.terrain;
    if (t.targets.empty()) {
      refuse("terrain.length", t.length.min, t.length.max, library.step_lengths);
      refuse("terrain.width", t.width.min, t.width.max, library.step_widths);
    } else {
      for (const auto& target : t.targets) {
        refuse("terrain.targets", target[0], target[0], library.step_lengths);
        refuse("terrain.targets", target[1], target[1], library.step_widths);
      }
    }
  }
  return [settings](const mjModel* m, const terrain::Course&) -> std::unique_ptr<Controller> {
    return std::make_unique<WalkingController>(m, settings);
  };
}

}  // namespace stonewalk
