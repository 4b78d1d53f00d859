#include "control/virtual_constraints.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>

namespace stonewalk {
namespace {

constexpr int kBezierColumns = 8;  // 7th order

int Index(Domain domain) { return static_cast<int>(domain); }

// The swing-sole orientation outputs y = sign · e_kᵀ R c (c a sole axis, k a world axis):
// ẏ = sign · (R c × e_k)ᵀ ω and ÿ at q̈ = 0 is sign · e_kᵀ(α₀ × R c + ω × (ω × R c)).
void OrientationRow(const SoleKinematics& sole, const Eigen::Vector3d& omega, int sole_axis,
                    int world_axis, double sign, int row, ActualOutputs* out) {
  const Eigen::Vector3d r = sole.rotation.col(sole_axis);
  const Eigen::Vector3d e = Eigen::Vector3d::Unit(world_axis);
  out->value(row) = sign * r(world_axis);
  out->jacobian.row(row).noalias() = sign * r.cross(e).transpose() * sole.jacobian.bottomRows<3>();
  const Eigen::Vector3d alpha0 = sole.jdot_qdot.tail<3>();
  out->jdot_qdot(row) = sign * (alpha0.cross(r) + omega.cross(omega.cross(r)))(world_axis);
}

}  // namespace

ActualOutputs::ActualOutputs(int nv)
    : value(Eigen::Matrix<double, kOutputRowCount, 1>::Zero()),
      jacobian(Eigen::Matrix<double, kOutputRowCount, Eigen::Dynamic>::Zero(kOutputRowCount, nv)),
      jdot_qdot(Eigen::Matrix<double, kOutputRowCount, 1>::Zero()),
      hip_jacobian(Eigen::RowVectorXd::Zero(nv)) {}

VirtualConstraints::VirtualConstraints(const JointMap& map, const LegLengths& legs) : map_(map) {
  if (!(legs.ankle > 0.0 && legs.calf > 0.0 && legs.thigh > 0.0)) {
    throw std::invalid_argument("VirtualConstraints: leg lengths must be positive");
  }
  for (Foot stance : {Foot::kLeft, Foot::kRight}) {
    const Foot swing = Other(stance);
    // Relabelling: a right stance foot is the mirror image of a left one, under which
    // roll and yaw angles change sign (model/symmetry.h).
    const double mirror = stance == Foot::kLeft ? 1.0 : -1.0;
    const auto s = [stance](LegJoint j) { return LegJointOf(stance, j); };
    const auto n = [swing](LegJoint j) { return LegJointOf(swing, j); };
    auto& c = linear_[static_cast<int>(stance)];
    c.setZero();
    c(kStanceKnee, s(kKneePitch)) = 1.0;
    for (LegJoint j : {kAnklePitch, kKneePitch, kHipPitch}) {
      c(kStanceTorsoPitch, s(j)) = -1.0;
      c(kSwingSlope, s(j)) = -1.0;
    }
    c(kStanceAnkleRoll, s(kAnkleRoll)) = mirror;
    c(kStanceTorsoRoll, s(kAnkleRoll)) = -mirror;
    c(kStanceTorsoRoll, s(kHipRoll)) = -mirror;
    c(kStanceHipYaw, s(kHipYaw)) = mirror;
    c(kWaistRollOutput, kWaistRoll) = mirror;
    c(kWaistPitchOutput, kWaistPitch) = 1.0;
    c(kWaistYawOutput, kWaistYaw) = mirror;
    c(kSwingKnee, n(kKneePitch)) = 1.0;
    c(kSwingSlope, n(kKneePitch)) = legs.calf / (legs.calf + legs.thigh);
    c(kSwingSlope, n(kHipPitch)) = 1.0;
    c(kSwingLegRoll, s(kHipRoll)) = mirror;
    c(kSwingLegRoll, n(kHipRoll)) = -mirror;

    auto& hip = hip_[static_cast<int>(stance)];
    hip.setZero();
    hip(s(kAnklePitch)) = legs.ankle;
    hip(s(kKneePitch)) = legs.ankle + legs.calf;
    hip(s(kHipPitch)) = legs.ankle + legs.calf + legs.thigh;
  }
}

double LinearHipPosition(const LegLengths& legs, double ankle_pitch, double knee_pitch,
                         double hip_pitch) {
  return legs.ankle * ankle_pitch + (legs.ankle + legs.calf) * knee_pitch +
         (legs.ankle + legs.calf + legs.thigh) * hip_pitch;
}

void VirtualConstraints::Evaluate(const RobotState& state, Domain domain, Foot stance,
                                  ActualOutputs* out) const {
  const int rows = OutputCount(domain);
  const int linear_rows = std::min(rows, static_cast<int>(kLinearOutputRows));
  const auto& c = linear_[static_cast<int>(stance)];
  const auto& hip = hip_[static_cast<int>(stance)];
  out->count = rows;
  out->jacobian.setZero();
  out->jdot_qdot.setZero();
  out->hip_jacobian.setZero();
  out->value.setZero();
  out->hip_position = 0.0;
  for (int j = 0; j < kJointCount; ++j) {
    const double angle = state.qpos(map_.qpos[j]);
    const int dof = map_.dof[j];
    for (int i = 0; i < linear_rows; ++i) {
      out->value(i) += c(i, j) * angle;
      out->jacobian(i, dof) = c(i, j);
    }
    out->hip_position += hip(j) * angle;
    out->hip_jacobian(dof) = hip(j);
  }
  if (domain == Domain::kDoubleSupport) return;

  const SoleKinematics& sole = stance == Foot::kLeft ? state.right_sole : state.left_sole;
  const double mirror = stance == Foot::kLeft ? 1.0 : -1.0;
  const Eigen::Vector3d omega = sole.jacobian.bottomRows<3>() * state.qvel;
  OrientationRow(sole, omega, 1, 2, mirror, kSwingFootRoll, out);  // (R e_y)_z
  OrientationRow(sole, omega, 0, 2, 1.0, kSwingFootPitch, out);    // (R e_x)_z
  OrientationRow(sole, omega, 0, 1, mirror, kSwingFootYaw, out);   // (R e_x)_y
}

void ValidateGaitReference(const GaitReference& reference) {
  for (Domain domain : {Domain::kDoubleSupport, Domain::kSingleSupport}) {
    const DomainReference& d = reference.domains[Index(domain)];
    const std::string_view name = domain == Domain::kDoubleSupport ? "ds" : "ss";
    if (d.alpha.rows() != OutputCount(domain) || d.alpha.cols() != kBezierColumns ||
        !d.alpha.allFinite()) {
      throw std::invalid_argument("GaitReference: " + std::string(name) + " needs " +
                                  std::to_string(OutputCount(domain)) +
                                  " x 8 finite Bezier coefficients");
    }
    const bool state_phase = reference.phase == PhaseSource::kHipPosition;
    if (d.hip_path.size() != 0 &&
        (state_phase || d.hip_path.size() != kBezierColumns || !d.hip_path.allFinite())) {
      throw std::invalid_argument("GaitReference: " + std::string(name) +
                                  " hip_path needs a time-based phase and 8 finite coefficients");
    }
    if (d.hip_velocity.size() != 0 &&
        (!state_phase || d.hip_velocity.size() != kBezierColumns || !d.hip_velocity.allFinite())) {
      throw std::invalid_argument(
          "GaitReference: " + std::string(name) +
          " hip_velocity needs a state-based phase and 8 finite coefficients");
    }
    if (!(d.overrun >= 0.0) || !(d.underrun >= 0.0) || !std::isfinite(d.overrun) ||
        !std::isfinite(d.underrun)) {
      throw std::invalid_argument("GaitReference: " + std::string(name) +
                                  " overrun and underrun must be finite and >= 0");
    }
    if ((state_phase && !(d.hip_end != d.hip_start)) || !(d.duration > 0.0) ||
        !std::isfinite(d.hip_start) || !std::isfinite(d.hip_end)) {
      throw std::invalid_argument("GaitReference: " + std::string(name) +
                                  " needs finite hip_start != hip_end and duration > 0");
    }
  }
  if (!std::isfinite(reference.vd) || !(reference.hip_position_gain >= 0.0)) {
    throw std::invalid_argument("GaitReference: vd not finite or hip_position_gain < 0");
  }
}

GaitReference WeightShiftReference(const Eigen::Matrix<double, kOutputRowCount, 1>& start,
                                   double start_hip, const WeightShiftSpec& spec) {
  GaitReference reference;
  reference.vd = 0.0;
  reference.phase = PhaseSource::kTime;

  Eigen::Matrix<double, kOutputRowCount, 1> shifted = start;
  shifted(kStanceAnkleRoll) = spec.ankle_roll;
  shifted(kStanceTorsoRoll) = 0.0;
  shifted(kStanceHipYaw) = 0.0;
  shifted(kWaistRollOutput) = 0.0;
  shifted(kWaistPitchOutput) = 0.0;
  shifted(kWaistYawOutput) = 0.0;
  shifted(kSwingLegRoll) = spec.swing_leg_roll;
  shifted(kSwingFootRoll) = 0.0;
  shifted(kSwingFootPitch) = 0.0;
  shifted(kSwingFootYaw) = 0.0;
  shifted(kSwingKnee) += spec.unload_knee;
  Eigen::Matrix<double, kOutputRowCount, 1> lifted = shifted;
  lifted(kSwingKnee) += spec.knee_lift;

  DomainReference& ds = reference.domains[Index(Domain::kDoubleSupport)];
  ds.alpha.resize(OutputCount(Domain::kDoubleSupport), kBezierColumns);
  for (int k = 0; k < kBezierColumns; ++k) {
    ds.alpha.col(k) = (k < 4 ? start : shifted).head(OutputCount(Domain::kDoubleSupport));
  }
  ds.hip_start = start_hip;
  ds.hip_end = start_hip;
  ds.duration = spec.shift_time;

  DomainReference& ss = reference.domains[Index(Domain::kSingleSupport)];
  ss.alpha.resize(kOutputRowCount, kBezierColumns);
  for (int k = 0; k < kBezierColumns; ++k) ss.alpha.col(k) = k < 1 ? shifted : lifted;
  ss.hip_start = start_hip;
  ss.hip_end = start_hip;
  ss.duration = spec.lift_time;
  return reference;
}

OutputDynamics::OutputDynamics(int n2_in, int nu)
    : n2(n2_in),
      eta(Eigen::VectorXd::Zero(1 + 2 * n2_in)),
      A(Eigen::MatrixXd::Zero(1 + n2_in, nu)),
      drift(Eigen::VectorXd::Zero(1 + n2_in)),
      desired(Eigen::VectorXd::Zero(n2_in)) {}

void ReleaseCentreOfMassOutputs(const OutputDynamics& in, OutputDynamics* out) {
  *out = in;
  // η = (y1, y2, ẏ2): y1 is row 0 of A and L²f, output r is row 1 + r.
  for (const int row : {0, 1 + kStanceAnkleRoll}) {
    out->A.row(row).setZero();
    out->drift(row) = 0.0;
    out->eta(row) = 0.0;
    if (row > 0) out->eta(row + out->n2) = 0.0;
  }
}

OutputTracker::OutputTracker(const GaitReference& reference, int nv, int nu, double blend_time)
    : reference_(reference),
      blend_time_(blend_time),
      out_{OutputDynamics(OutputCount(Domain::kDoubleSupport), nu),
           OutputDynamics(OutputCount(Domain::kSingleSupport), nu)},
      offset0_(Eigen::Matrix<double, kOutputRowCount, 1>::Zero()),
      offset_rate0_(Eigen::Matrix<double, kOutputRowCount, 1>::Zero()),
      bez_(Eigen::Matrix<double, kOutputRowCount, 1>::Zero()),
      bez1_(Eigen::Matrix<double, kOutputRowCount, 1>::Zero()),
      bez2_(Eigen::Matrix<double, kOutputRowCount, 1>::Zero()),
      jacobian_(Eigen::Matrix<double, kOutputRowCount, Eigen::Dynamic>::Zero(kOutputRowCount, nv)),
      curvature_(Eigen::Matrix<double, kOutputRowCount, 1>::Zero()),
      hip_value_(1),
      hip_first_(1),
      hip_second_(1),
      velocity_value_(1),
      velocity_first_(1),
      velocity_second_(1) {
  ValidateGaitReference(reference_);
  if (!(blend_time > 0.0)) throw std::invalid_argument("OutputTracker: blend_time must be > 0");
  UpdateCurves();
}

void OutputTracker::SetReference(const GaitReference& reference) {
  ValidateGaitReference(reference);
  reference_ = reference;  // alpha keeps its storage (same size per domain); BezierRow has none
  UpdateCurves();
}

namespace {

using Domains = std::array<DomainReference, 2>;

bool EveryDomainHas(const Domains& domains, BezierRow DomainReference::*row) {
  for (const DomainReference& d : domains) {
    if ((d.*row).size() == 0) return false;
  }
  return true;
}

// One single-row Bézier per domain from its `row` coefficients, in place when `curves`
// already has one per domain.
void SetRowCurves(const Domains& domains, BezierRow DomainReference::*row,
                  std::vector<Bezier>* curves) {
  const auto coefficients = [&](size_t i) {
    const BezierRow& v = domains[i].*row;
    return Eigen::Map<const Eigen::MatrixXd>(v.data(), 1, v.size());
  };
  if (curves->size() == domains.size()) {
    for (size_t i = 0; i < curves->size(); ++i) (*curves)[i].SetCoefficients(coefficients(i));
    return;
  }
  curves->clear();
  for (size_t i = 0; i < domains.size(); ++i)
    curves->emplace_back(Eigen::MatrixXd(coefficients(i)));
}

}  // namespace

void OutputTracker::UpdateCurves() {
  // Validated, so SetCoefficients does not throw; each domain's alpha has a fixed size.
  if (curves_.empty()) {
    for (const DomainReference& d : reference_.domains) curves_.emplace_back(d.alpha);
  } else {
    for (size_t i = 0; i < curves_.size(); ++i) {
      curves_[i].SetCoefficients(reference_.domains[i].alpha);
    }
  }
  // The desired hip velocity and hip path curves: each for all domains or none.
  velocity_active_ = EveryDomainHas(reference_.domains, &DomainReference::hip_velocity);
  if (velocity_active_)
    SetRowCurves(reference_.domains, &DomainReference::hip_velocity, &velocity_curves_);
  hip_path_active_ = EveryDomainHas(reference_.domains, &DomainReference::hip_path);
  if (hip_path_active_) SetRowCurves(reference_.domains, &DomainReference::hip_path, &hip_curves_);
}

namespace {

// ẏ2_i^a = J_i q̇ of the actual output i.
double ActualRate(const ActualOutputs& actual, const Eigen::VectorXd& qvel, int i) {
  return actual.jacobian.row(i).dot(qvel);
}

}  // namespace

const OutputDynamics& OutputTracker::Update(Domain domain, bool entering, double time,
                                            double domain_start, const ActualOutputs& actual,
                                            const Eigen::VectorXd& qvel,
                                            const ConstrainedDynamicsResult& dynamics) {
  const int d = Index(domain);
  const int n2 = OutputCount(domain);
  OutputDynamics& o = out_[d];
  const DomainReference& ref = reference_.domains[d];
  if (entering) tau_reached_[static_cast<size_t>(d)] = -std::numeric_limits<double>::infinity();
  const Phase phase = EvaluatePhase(d, ref, n2, time, domain_start, actual, qvel);
  o.tau = phase.tau;
  SetEffectiveJacobian(n2, phase, actual);
  if (entering) {  // the entry offsets the blend decays from
    blend_start_ = time;
    for (int i = 0; i < n2; ++i) {
      offset0_(i) = actual.value(i) - bez_(i);
      offset_rate0_(i) = ActualRate(actual, qvel, i) - bez1_(i) * phase.tau_dot;
    }
  }
  const double elapsed = time - blend_start_;
  const EntryBlend blend = EntryBlendAt(elapsed);
  const double hip_rate = actual.hip_jacobian.dot(qvel);
  const HipTargets hip = EvaluateHipTargets(d, ref, phase, actual.hip_position, hip_rate);
  // y1: δṗ_hip less its desired value and, for a time-based τ, the hip position terms.
  o.eta(0) = hip_rate - hip.velocity - hip.position_rate - hip.feedback;
  SetOutputErrors(n2, phase.tau_dot, elapsed, blend, actual, qvel, &o);

  // ẏ1 = J_hip q̈ and ÿ2 = J_eff q̈ + curvature with q̈ = a_q + B_q u (eq. (4)).
  o.A.row(0).noalias() = actual.hip_jacobian * dynamics.qacc_gain;
  o.drift(0) = actual.hip_jacobian.dot(dynamics.qacc_offset) - hip.position_acc -
               hip.feedback_rate - hip.velocity_rate;
  o.A.bottomRows(n2).noalias() = jacobian_.topRows(n2) * dynamics.qacc_gain;
  o.drift.tail(n2).noalias() = jacobian_.topRows(n2) * dynamics.qacc_offset;
  o.drift.tail(n2) += curvature_.head(n2);
  return o;
}

OutputTracker::Phase OutputTracker::EvaluatePhase(int d, const DomainReference& ref, int n2,
                                                  double time, double domain_start,
                                                  const ActualOutputs& actual,
                                                  const Eigen::VectorXd& qvel) {
  // Phase τ and τ̇; τ̈ = J_τ q̈ for the state-based phase (linear in q).
  double tau_raw = 0.0, tau_dot = 0.0, phase_gain = 0.0;
  bool held_back = false;  // monotone_phase: the hip is behind the furthest τ reached
  if (reference_.phase == PhaseSource::kHipPosition) {
    phase_gain = 1.0 / (ref.hip_end - ref.hip_start);
    tau_raw = (actual.hip_position - ref.hip_start) * phase_gain;
    tau_dot = actual.hip_jacobian.dot(qvel) * phase_gain;
    double& reached = tau_reached_[static_cast<size_t>(d)];
    if (reference_.monotone_phase && tau_raw < reached) {
      tau_raw = reached;
      held_back = true;
    }
    reached = std::max(reached, tau_raw);
  } else {
    tau_raw = (time - domain_start) / ref.duration;
    tau_dot = 1.0 / ref.duration;
  }
  const double tau = SaturatePhase(tau_raw);
  curves_[static_cast<size_t>(d)].Evaluate(tau, bez_.head(n2), bez1_.head(n2), bez2_.head(n2));
  double hip_tau_dot = tau_dot;  // δp_hip^d holds past either end
  const double underrun = reference_.phase == PhaseSource::kHipPosition ? ref.underrun : 0.0;
  if ((tau_raw > 1.0 && tau_raw <= 1.0 + ref.overrun) ||
      (tau_raw < 0.0 && tau_raw >= -underrun)) {  // on along the end tangents
    bez_.head(n2) += (tau_raw - tau) * bez1_.head(n2);
    bez2_.setZero();
    hip_tau_dot = 0.0;
  } else if (tau != tau_raw) {  // past either end the desired outputs hold their end values
    bez_.head(n2) += (tau_raw > 1.0 ? ref.overrun : -underrun) * bez1_.head(n2);
    bez1_.setZero();
    bez2_.setZero();
    tau_dot = hip_tau_dot = 0.0;
    phase_gain = 0.0;
  }
  if (held_back) {  // held where the hip was furthest, at rest
    bez1_.setZero();
    bez2_.setZero();
    tau_dot = hip_tau_dot = 0.0;
    phase_gain = 0.0;
  }
  return Phase{tau, tau_dot, hip_tau_dot, phase_gain};
}

void OutputTracker::SetEffectiveJacobian(int n2, const Phase& phase, const ActualOutputs& actual) {
  // J_eff = J_a − b′ J_τ and the velocity-product terms J̇q̇ − b″τ̇².
  jacobian_.topRows(n2) = actual.jacobian.topRows(n2);
  if (phase.phase_gain != 0.0) {
    jacobian_.topRows(n2).noalias() -= (phase.phase_gain * bez1_.head(n2)) * actual.hip_jacobian;
  }
  curvature_.head(n2) =
      actual.jdot_qdot.head(n2) - (phase.tau_dot * phase.tau_dot) * bez2_.head(n2);
}

OutputTracker::EntryBlend OutputTracker::EntryBlendAt(double elapsed) const {
  // Quintic w(x) = 1 − 10x³ + 15x⁴ − 6x⁵: w(0) = 1, w′(0) = w″(0) = 0, w(1) = 0.
  EntryBlend blend;
  if (elapsed < blend_time_) {
    const double x = std::max(0.0, elapsed) / blend_time_;
    const double x2 = x * x, x3 = x2 * x;
    blend.w = 1.0 - 10.0 * x3 + 15.0 * x3 * x - 6.0 * x3 * x2;
    blend.w1 = (-30.0 * x2 + 60.0 * x3 - 30.0 * x3 * x) / blend_time_;
    blend.w2 = (-60.0 * x + 180.0 * x2 - 120.0 * x3) / (blend_time_ * blend_time_);
  }
  return blend;
}

OutputTracker::HipTargets OutputTracker::EvaluateHipTargets(int d, const DomainReference& ref,
                                                            const Phase& phase, double hip_position,
                                                            double hip_rate) {
  const double tau = phase.tau, hip_tau_dot = phase.hip_tau_dot;
  HipTargets hip;
  // y1 = δṗ_hip − vd, with the hip position term of GaitReference for a time-based τ.
  // Time-based τ: δp_hip^d = hip_start + σ(τ)(hip_end − hip_start), σ = 3τ² − 2τ³ (at
  // rest at both ends), so δṗ_hip^d = σ′τ̇Δ and its derivative σ″τ̇²Δ enters L_f y1.
  if (reference_.phase == PhaseSource::kTime) {
    const double gain = reference_.hip_position_gain;
    const double span = ref.hip_end - ref.hip_start;
    double hip_desired = 0.0;
    if (!hip_path_active_) {
      const double sigma = tau * tau * (3.0 - 2.0 * tau);
      hip_desired = ref.hip_start + sigma * span;
      hip.position_rate = 6.0 * tau * (1.0 - tau) * hip_tau_dot * span;
      hip.position_acc = 6.0 * (1.0 - 2.0 * tau) * hip_tau_dot * hip_tau_dot * span;
    } else {  // hip_tau_dot is 0 past the ends, so the hip holds its end value there
      hip_curves_[static_cast<size_t>(d)].Evaluate(tau, hip_value_, hip_first_, hip_second_);
      hip_desired = hip_value_(0);
      hip.position_rate = hip_first_(0) * hip_tau_dot;
      hip.position_acc = hip_second_(0) * hip_tau_dot * hip_tau_dot;
    }
    hip.feedback = gain * (hip_desired - hip_position);
    hip.feedback_rate = gain * (hip.position_rate - hip_rate);
  }
  // The desired hip velocity: vd, or δṗ_hip^d(τ) whose rate b′(τ)τ̇ enters L_f y1.
  hip.velocity = reference_.vd;
  if (velocity_active_) {
    velocity_curves_[static_cast<size_t>(d)].Evaluate(tau, velocity_value_, velocity_first_,
                                                      velocity_second_);
    hip.velocity = velocity_value_(0);
    hip.velocity_rate = velocity_first_(0) * hip_tau_dot;
  }
  return hip;
}

void OutputTracker::SetOutputErrors(int n2, double tau_dot, double elapsed, const EntryBlend& blend,
                                    const ActualOutputs& actual, const Eigen::VectorXd& qvel,
                                    OutputDynamics* o) {
  // y2 = y2^a − (b(τ) + entry offset) and ẏ2; the offset's acceleration enters curvature_.
  for (int i = 0; i < n2; ++i) {
    const double linear = offset0_(i) + offset_rate0_(i) * elapsed;
    const double offset = blend.w * linear;
    const double offset_rate = blend.w1 * linear + blend.w * offset_rate0_(i);
    const double offset_acc = blend.w2 * linear + 2.0 * blend.w1 * offset_rate0_(i);
    o->desired(i) = bez_(i) + offset;
    o->eta(1 + i) = actual.value(i) - o->desired(i);
    o->eta(1 + n2 + i) = ActualRate(actual, qvel, i) - bez1_(i) * tau_dot - offset_rate;
    curvature_(i) -= offset_acc;
  }
}

}  // namespace stonewalk
