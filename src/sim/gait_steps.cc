#include "sim/gait_steps.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/bezier.h"
#include "control/lip_step_planner.h"
#include "core/error.h"
#include "model/joint_map.h"

namespace stonewalk {
namespace {

// The gait file's centre of pressure at its nodes zig-zags between each Hermite–Simpson
// interval's end and middle nodes (the defects do not see that mode of the wrenches,
// gait/collocation.h); tracked as it is, the target rocked the stance sole onto its edge.
// Replaces `cop` by its least-squares cubic in τ (docs/gait_library.md).
void FitCopTrend(const std::vector<double>& tau, std::vector<Eigen::Vector2d>* cop) {
  const Eigen::Index n = static_cast<Eigen::Index>(tau.size());
  Eigen::VectorXd phase(n);
  Eigen::MatrixXd values(2, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    phase(k) = tau[static_cast<size_t>(k)];
    values.col(k) = (*cop)[static_cast<size_t>(k)];
  }
  const Bezier trend(FitBezier(phase, values, 3));
  for (Eigen::Index k = 0; k < n; ++k)
    (*cop)[static_cast<size_t>(k)] = trend.Evaluate(phase(k)).value;
}

// The Bernstein polynomial C(n, j) t^j (1 − t)^(n − j).
double BernsteinBasis(int n, int j, double t) {
  double binomial = 1.0;
  for (int i = 1; i <= j; ++i) binomial = binomial * (n - j + i) / i;
  return binomial * std::pow(t, j) * std::pow(1.0 - t, n - j);
}

}  // namespace

GaitSteps::GaitSteps(const mjModel* m, const WalkingControllerSettings& settings,
                     const VirtualConstraints& constraints)
    : model_(m),
      settings_(settings),
      constraints_(constraints),
      com_(m, constraints.joint_map().pelvis_body) {
  if (settings_.gait_entry_steps < 1) {
    throw std::invalid_argument("WalkingController: gait_entry_steps must be >= 1");
  }
  const int foot = mj_name2id(m, mjOBJ_GEOM, "left_foot");
  if (foot < 0) throw InputError("", 0, "left_foot", "the model has no left_foot geom");
  const SoleSize sole{m->geom_size[3 * foot], m->geom_size[3 * foot + 1]};
  GaitBalance balance;
  double mean_height = 0.0;
  if (settings_.reference == ReferenceKind::kLibrary) {
    library_ = ReadGaitLibrary(
        settings_.library_path.empty() ? DefaultGaitLibraryPath() : settings_.library_path, sole,
        m->nq, m->nv);
    for (GaitFile& gait : library_->gaits) {
      for (DomainReference& domain : gait.reference.domains)
        domain.underrun = settings_.gait_underrun;
      gait.reference.domains[static_cast<size_t>(Domain::kSingleSupport)].overrun =
          settings_.swing_overrun;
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
    gait_ = ReadGaitFile(settings_.gait_path.empty() ? DefaultGaitPath() : settings_.gait_path,
                         sole, m->nq, m->nv);
    if (settings_.gait_hip_velocity) FitHipVelocity(constraints_.joint_map(), &*gait_);
    DomainReference& ss = gait_->reference.domains[static_cast<size_t>(Domain::kSingleSupport)];
    ss.overrun = settings_.swing_overrun;  // a late touchdown finds the sole still descending
    for (DomainReference& domain : gait_->reference.domains)
      domain.underrun = settings_.gait_underrun;
  }
  MeasureGaitBalance(*gait_, &balance, &mean_height);
  gait_balance_ = balance.domains;
  balance_last_ = balance.domains;
  preview_now_ = balance.domains;
  preview_next_ = balance.domains;
  gait_step_ = balance.step;
  gait_omega_ = std::sqrt(-m->opt.gravity[2] / mean_height);
  placed_ = gait_->reference;
  placed_.monotone_phase = library_.has_value() && settings_.gait_monotone_phase;
  // The entry steps' posture (EntryPosture): kGait's first node's; kLibrary's pelvis height
  // from the settings.
  if (settings_.reference == ReferenceKind::kLibrary) {
    if (settings_.gait_entry_pelvis_height > 0.0)
      entry_posture_ =
          std::array<double, 2>{settings_.gait_entry_pelvis_height, settings_.waist_pitch};
    return;
  }
  const JointMap& map = constraints_.joint_map();
  const mjData* s = com_.data();
  const GaitNodes& ds = gait_->nodes[static_cast<size_t>(Domain::kDoubleSupport)];
  double unused = 0.0;
  com_.Measure(ds.qpos.front().data(), ds.qvel.front().data(), &unused);
  const double pelvis_height =
      s->xpos[3 * map.pelvis_body + 2] -
      s->site_xpos[3 * map.sole_site[static_cast<size_t>(Foot::kLeft)] + 2];
  entry_posture_ = std::array<double, 2>{pelvis_height, ds.qpos.front()(map.qpos[kWaistPitch])};
}

void GaitSteps::MeasureGaitBalance(const GaitFile& gait, GaitBalance* balance,
                                   double* mean_height) {
  // The centre of mass and the centre of pressure (from the contact wrenches) at every
  // node, relative to the stance (left, front) sole centre; then ξ = c + ċ/ω.
  const mjModel* m = model_;
  const JointMap& map = constraints_.joint_map();
  const mjData* s = com_.data();
  std::array<std::vector<ComState>, 2> com;
  double height_sum = 0.0;
  int count = 0;
  const auto sole_at = [&](Foot side) {
    return Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(
        s->site_xpos + 3 * map.sole_site[static_cast<size_t>(side)]));
  };
  for (Domain domain : {Domain::kDoubleSupport, Domain::kSingleSupport}) {
    const size_t i = static_cast<size_t>(domain);
    const GaitNodes& nodes = gait.nodes[i];
    const DomainReference& ref = gait.reference.domains[i];
    NominalBalance& b = balance->domains[i];
    b = NominalBalance{};
    for (size_t k = 0; k < nodes.t.size(); ++k) {
      double height = 0.0;
      com[i].push_back(com_.Measure(nodes.qpos[k].data(), nodes.qvel[k].data(), &height));
      // MeasureCom left the node's kinematics in scratch_.
      const Eigen::Vector3d stance = sole_at(Foot::kLeft);
      com[i].back().position -= stance.head<2>();
      height_sum += height - stance.z();
      ++count;
      b.tau.push_back((HipPosition(nodes.qpos[k].data(), Foot::kLeft) - ref.hip_start) /
                      (ref.hip_end - ref.hip_start));
      Eigen::Vector2d moment = Eigen::Vector2d::Zero();
      double force = 0.0;
      const Eigen::VectorXd& w = nodes.wrench[k];
      for (int f = 0; 6 * f < w.size(); ++f) {
        const Eigen::Vector3d p = sole_at(f == 0 ? Foot::kLeft : Foot::kRight) - stance;
        const double fz = w(6 * f + 2);
        moment +=
            fz * p.head<2>() + Eigen::Vector2d(-w(6 * f + 4), w(6 * f + 3));  // p + (−m_y, m_x)/f_z
        force += fz;
      }
      b.cop.push_back(moment / std::max(force, 1.0));
    }
    FitCopTrend(b.tau, &b.cop);
  }
  *mean_height = height_sum / count;
  const double omega = std::sqrt(-m->opt.gravity[2] / *mean_height);
  for (size_t i = 0; i < 2; ++i) {
    for (const ComState& c : com[i])
      balance->domains[i].dcm.push_back(c.position + c.velocity / omega);
  }
  // The gait's own step: the swing (right) sole from the stance one at ss τ = 1.
  const GaitNodes& swing = gait.nodes[static_cast<size_t>(Domain::kSingleSupport)];
  double unused = 0.0;
  com_.Measure(swing.qpos.back().data(), swing.qvel.back().data(), &unused);
  balance->step = (sole_at(Foot::kRight) - sole_at(Foot::kLeft)).head<2>();
}

Eigen::Vector2d GaitSteps::BlendBalance(const GaitBlend& blend,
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

Eigen::Vector2d GaitSteps::GridStep(const Eigen::Vector2d& step, double mirror) const {
  return Eigen::Vector2d(
      std::clamp(step.x(), library_->step_lengths.front(), library_->step_lengths.back()),
      std::clamp(-mirror * step.y(), library_->step_widths.front(), library_->step_widths.back()));
}

void GaitSteps::SelectStepGait(const RobotState& state, Foot stance, const StepContext& context) {
  const double mirror = stance == Foot::kLeft ? 1.0 : -1.0;
  // The step just made, from the rear sole to the new stance sole (its width is toward the
  // new stance side: the y mirror of a step from this stance).
  const SoleKinematics& sole = stance == Foot::kLeft ? state.left_sole : state.right_sole;
  const SoleKinematics& rear = stance == Foot::kLeft ? state.right_sole : state.left_sole;
  const Eigen::Vector2d made_step = sole.position.head<2>() - rear.position.head<2>();
  const Eigen::Vector2d made = GridStep(Eigen::Vector2d(made_step.x(), -made_step.y()), mirror);
  const Eigen::Vector2d ahead = GridStep(context.target - origin_, mirror);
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
    const size_t ds = static_cast<size_t>(Domain::kDoubleSupport);
    const size_t ss = static_cast<size_t>(Domain::kSingleSupport);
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
  SetStepPreview(context, ahead.x(), mirror);
  placed_.domains = gait_->reference.domains;
  placed_.vd = gait_->reference.vd;
}

void GaitSteps::SetStepPreview(const StepContext& context, double length, double mirror) {
  preview_shift_.setZero();
  const Eigen::Vector2d from = previous_target_.value_or(origin_);
  previous_target_ = context.target;
  if (!settings_.gait_step_preview || !context.has_next_target) return;
  // Widths stone to stone: this step's from the last step's target (at the first gait
  // step, from the stance sole), the next one's from this target, the other foot standing.
  const double width_now = GridStep(context.target - from, mirror).y();
  const double width_next = GridStep(context.next_target - context.target, -mirror).y();
  const Eigen::Vector2d step_now =
      BlendBalance(BlendFor(*library_, length, width_now), &preview_now_);
  const Eigen::Vector2d step_next =
      BlendBalance(BlendFor(*library_, length, width_next), &preview_next_);
  // ξ at the single support's end (τ = 1) relative to the landing sole, in the tables'
  // left-stance frame: the next width's gait against this width's. Across only: along the
  // step the library's gaits differ node to node by more than the steps ask for.
  const size_t ss = static_cast<size_t>(Domain::kSingleSupport);
  preview_shift_.y() =
      (preview_next_[ss].dcm.back() - step_next).y() - (preview_now_[ss].dcm.back() - step_now).y();
}

double GaitSteps::HipPosition(const double* qpos, Foot stance) const {
  const LegLengths& legs = settings_.controller.legs;
  const JointMap& map = constraints_.joint_map();
  const auto angle = [&](LegJoint j) { return qpos[map.qpos[LegJointOf(stance, j)]]; };
  return LinearHipPosition(legs, angle(kAnklePitch), angle(kKneePitch), angle(kHipPitch));
}

bool GaitSteps::TakesOver(const StepContext& context) const {
  return gait_.has_value() && !context.course_done && context.step >= settings_.gait_entry_steps;
}

Eigen::Vector2d GaitSteps::BalanceCop(const mjData* d, Domain domain, Foot stance) {
  const NominalBalance& b = gait_balance_[static_cast<size_t>(domain)];
  const DomainReference& ref = gait_->reference.domains[static_cast<size_t>(domain)];
  const double tau =
      std::clamp((HipPosition(d->qpos, stance) - ref.hip_start) / (ref.hip_end - ref.hip_start),
                 b.tau.front(), b.tau.back());
  // Linear between the nodes (their τ increase along the domain).
  size_t k = 0;
  while (k + 2 < b.tau.size() && b.tau[k + 1] < tau) ++k;
  const double w = std::clamp((tau - b.tau[k]) / std::max(b.tau[k + 1] - b.tau[k], 1e-9), 0.0, 1.0);
  const double mirror = stance == Foot::kLeft ? 1.0 : -1.0;  // the nodes are left stance
  const Eigen::Vector2d flip(1.0, mirror);
  // Single support: the step preview's shift comes in with τ.
  const double preview = domain == Domain::kSingleSupport ? std::clamp(tau, 0.0, 1.0) : 0.0;
  const Eigen::Vector2d dcm =
      flip.cwiseProduct((1.0 - w) * b.dcm[k] + w * b.dcm[k + 1] + preview * preview_shift_);
  const Eigen::Vector2d cop = flip.cwiseProduct((1.0 - w) * b.cop[k] + w * b.cop[k + 1]);
  double height = 0.0;
  const ComState com = com_.Measure(d->qpos, d->qvel, &height);
  const Eigen::Vector2d measured = com.position - origin_ + com.velocity / gait_omega_;
  dcm_error_ = measured - dcm;
  return DcmFeedbackZmp(cop, measured, dcm, settings_.gait_dcm_feedback_rate, gait_omega_);
}

const GaitReference& GaitSteps::StartDomain(const RobotState& state, Domain domain, Foot stance) {
  const size_t i = static_cast<size_t>(domain);
  const DomainReference& gait = gait_->reference.domains[i];
  DomainReference& placed = placed_.domains[i];
  placed = gait;
  if (library_ && settings_.gait_phase_from_entry) {
    // τ from where the hip is, keeping at least a quarter of the gait's own span (a hip
    // already that near the end keeps the gait's start: the domain is almost over).
    const double span = gait.hip_end - gait.hip_start;
    const double hip = HipPosition(state.qpos.data(), stance);
    placed.hip_start = std::min(hip, gait.hip_end - 0.25 * span);
  }
  return placed_;
}

const GaitReference& GaitSteps::PlaceSwing(Foot stance, const StepContext& context) {
  // The landing's move (world): the stone's miss and the ξ share; then in the left-stance
  // frame of the curves.
  const double mirror = stance == Foot::kLeft ? 1.0 : -1.0;
  const Eigen::Vector2d gait_landing =
      origin_ + Eigen::Vector2d(gait_step_.x(), mirror * gait_step_.y());
  const Eigen::Vector2d move =
      context.target - gait_landing + settings_.gait_placement_gain.cwiseProduct(dcm_error_);
  // Linearised about a vertical swing leg, the sole lands −(Lc + Lt)·Δslope forward and
  // −(Lc + Lt)·Δroll to the left (virtual_constraints.h: the slope is the swing thigh's
  // absolute pitch plus the knee's share, the roll the hips' difference). The move comes
  // in over the first part of the swing: s(τ) with Bézier coefficients 0, 0, ½, 1, …, 1
  // (at rest at τ = 0, 0.86 of the move at τ = 0.5, all of it at rest at τ = 1).
  constexpr std::array<double, 8> kRamp{0.0, 0.0, 0.5, 1.0, 1.0, 1.0, 1.0, 1.0};
  const LegLengths& legs = settings_.controller.legs;
  const double leg = legs.calf + legs.thigh;
  const size_t ss = static_cast<size_t>(Domain::kSingleSupport);
  const Eigen::MatrixXd& nominal = gait_->reference.domains[ss].alpha;
  Eigen::MatrixXd& placed = placed_.domains[ss].alpha;
  for (int j = 0; j < static_cast<int>(kRamp.size()); ++j) {
    placed(kSwingSlope, j) =
        nominal(kSwingSlope, j) - kRamp[static_cast<size_t>(j)] * move.x() / leg;
    placed(kSwingLegRoll, j) =
        nominal(kSwingLegRoll, j) - kRamp[static_cast<size_t>(j)] * mirror * move.y() / leg;
  }
  return placed_;
}

void GaitSteps::BeginStep(const RobotState& state, Foot stance, const StepContext& context,
                          Domain domain) {
  const SoleKinematics& sole = stance == Foot::kLeft ? state.left_sole : state.right_sole;
  origin_ = sole.position.head<2>();
  if (library_ && domain == Domain::kDoubleSupport) SelectStepGait(state, stance, context);
}

double GaitSteps::DoubleSupportHipEnd() const {
  return gait_->reference.domains[static_cast<size_t>(Domain::kDoubleSupport)].hip_end;
}

}  // namespace stonewalk
