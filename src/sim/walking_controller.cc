#include "sim/walking_controller.h"

#include <cmath>
#include <memory>

#include "core/error.h"
#include "model/joint_map.h"

namespace stonewalk {
namespace {

// The QP controller's settings: in the gait modes (their planned entry steps too) the
// centre of pressure may go gait_cop_half_width across the sole.
ClfQpControllerSettings QpControllerSettings(const WalkingControllerSettings& settings) {
  ClfQpControllerSettings qp = settings.controller;
  if (settings.reference != ReferenceKind::kPlanned) {
    qp.qp.contact.cop_half_width = settings.gait_cop_half_width;
  }
  return qp;
}

}  // namespace

WalkingController::WalkingController(const mjModel* m, const WalkingControllerSettings& settings)
    : model_(m),
      settings_(settings),
      // The QP controller is sized from a reference; this all-zero one is replaced on the
      // first tick.
      controller_(m, ZeroPlannedReference(), QpControllerSettings(settings)),
      adapter_(m),
      state_(adapter_.MakeState()),
      constraints_(MakeJointMap(m), settings.controller.legs),
      planned_(m, settings, constraints_) {
  if (settings.reference == ReferenceKind::kGait || settings.reference == ReferenceKind::kLibrary) {
    gait_.emplace(m, settings, constraints_);
    if (const auto posture = gait_->EntryPosture()) {
      settings_.pelvis_height = (*posture)[0];
      settings_.waist_pitch = (*posture)[1];
      // The stop after a library walk stands in the planned steps' own posture, not the
      // entry steps' (docs/gait_library.md, fifth round); after the single gait in its own.
      const PlannedSteps::Posture planned{settings.pelvis_height, settings.waist_pitch};
      planned_.SetPosture(*posture, gait_->library() ? planned : *posture);
    }
  }
}

void WalkingController::Tick(const mjData* d, const StepContext& context, TickRecord& record) {
  const Foot stance = context.stance;
  UpdatePhase(d, context);
  if (planning_) AdvancePlan(d, context);
  if (swing_ahead_) StartPlannedSwing(d);
  UpdateBarriers();
  started_ = true;
  last_domain_ = context.domain;
  last_stance_ = context.stance;
  last_domain_start_ = context.domain_start_time;

  // The controller sees each part as a domain of its own (its τ and entry blend restart),
  // from when its reference began.
  StepContext inner = context;
  if (Unloading()) inner.domain = Domain::kSingleSupport;
  inner.domain_start_time = reference_start_;
  const Domain support =
      inner.domain == Domain::kSingleSupport ? Domain::kSingleSupport : Domain::kDoubleSupport;
  controller_.SetCopTarget(CopTarget(d, support, stance));
  if (phase_ == Phase::kGait && settings_.gait_swing_placement &&
      support == Domain::kSingleSupport) {
    controller_.SetReference(gait_->PlaceSwing(stance, context));
  }
  controller_.Tick(d, inner, record);
}

void WalkingController::UpdatePhase(const mjData* d, const StepContext& context) {
  const Foot stance = context.stance;
  const bool entering = !started_ || context.domain != last_domain_ ||
                        context.stance != last_stance_ ||
                        context.domain_start_time != last_domain_start_;
  const bool single = context.domain == Domain::kSingleSupport;
  const bool unloaded = Unloading() && single;
  const double in_phase = d->time - phase_start_;
  if (entering && !unloaded) {
    adapter_.Update(d, &state_);
    if (swing_ahead_ && single) {
      // The rear sole lifted before the part's end: the swing planned ahead is this one.
      BeginPlannedSwing(d);
    } else if (!started_) {
      EnterPhase(Phase::kStart, d->time, stance, context);
    } else if (gait_ && gait_->TakesOver(context)) {
      gait_settled_ = single || settings_.gait_impact_settle <= 0.0;
      gait_unloading_ = false;
      const Domain domain = single ? Domain::kSingleSupport : Domain::kDoubleSupport;
      gait_->BeginStep(state_, stance, context, domain);
      EnterPhase(Phase::kGait, d->time, stance, context);
      controller_.SetReference(gait_->StartDomain(state_, domain, stance));
    } else {
      EnterPhase(single ? Phase::kSwing : Phase::kLoad, d->time, stance, context);
    }
  } else if ((phase_ == Phase::kStart || phase_ == Phase::kLoad) && !context.course_done &&
             !planning_ && !swing_ahead_ && in_phase >= PartEnd() - SwingLead()) {
    // The next swing is planned from now, ahead of the part's end (its time from now).
    adapter_.Update(d, &state_);
    planned_.BeginSwing(state_, stance, context);
    planning_ = true;
    plan_fresh_ = false;
    swing_ahead_ = true;
    swing_origin_ = d->time;
  } else if (phase_ == Phase::kGait && gait_->library() && settings_.gait_early_unload &&
             !gait_unloading_ && !single && !context.course_done &&
             gait_->HipPosition(d->qpos, stance) >= gait_->DoubleSupportHipEnd()) {
    // The hip has passed the double support's end: the swing begins (its τ from here).
    adapter_.Update(d, &state_);
    gait_unloading_ = true;
    gait_settled_ = true;
    EnterPhase(Phase::kGait, d->time, stance, context);
    controller_.SetReference(gait_->StartDomain(state_, Domain::kSingleSupport, stance));
  } else if (phase_ == Phase::kGait && !gait_settled_ &&
             in_phase >= settings_.gait_impact_settle - 1e-9) {
    // The impact has settled: a new domain start for the QP controller re-takes the entry
    // blend's offsets (τ is state-based, so it does not restart).
    gait_settled_ = true;
    EnterPhase(Phase::kGait, d->time, stance, context);
  }
}

void WalkingController::EnterPhase(Phase phase, double time, Foot stance,
                                   const StepContext& context) {
  phase_ = phase;
  phase_start_ = time;
  reference_start_ = time;
  planning_ = phase != Phase::kGait;
  plan_fresh_ = planning_;
  swing_ahead_ = false;
  switch (phase) {
    case Phase::kStart:
      planned_.BeginStart(state_, stance, context);
      break;
    case Phase::kSwing:
      planned_.BeginSwing(state_, stance, context);
      break;
    case Phase::kLoad:
      planned_.BeginLoad(state_, stance, context);
      break;
    case Phase::kUnload:  // begun by BeginPlannedSwing, never entered here
    case Phase::kGait:
      break;
  }
}

void WalkingController::AdvancePlan(const mjData* d, const StepContext& context) {
  if (planned_.Advance(settings_.planning_iterations_per_tick)) {
    planning_ = false;
    if (swing_ahead_) return;  // the swing starts when the part before it ends
    reference_start_ = d->time;
    controller_.SetReference(planned_.ReferenceFrom(d->time - phase_start_));
  } else if (plan_fresh_) {
    // A domain just began and its plan is not ready: the outputs go on as they are.
    const Domain domain = Unloading() || context.domain == Domain::kSingleSupport
                              ? Domain::kSingleSupport
                              : Domain::kDoubleSupport;
    controller_.SetReference(planned_.HoldReference(state_, domain, context.stance));
  }
  plan_fresh_ = false;
}

double WalkingController::PartEnd() const {
  return phase_ == Phase::kStart ? settings_.initiation_shift + settings_.initiation_settle
                                 : planned_.load_duration();
}

double WalkingController::SwingLead() const {
  return settings_.planning_iterations_per_tick > 0 ? settings_.swing_plan_lead : 0.0;
}

void WalkingController::StartPlannedSwing(const mjData* d) {
  // Once the swing planned ahead is ready and the start or load part is over (a plan not
  // ready by then: the part goes on until it is).
  if (!planning_ && d->time - phase_start_ >= PartEnd()) BeginPlannedSwing(d);
}

void WalkingController::BeginPlannedSwing(const mjData* d) {
  swing_ahead_ = false;
  phase_ = Phase::kUnload;
  phase_start_ = swing_origin_;
  reference_start_ = d->time;
  if (planning_) {
    plan_fresh_ = true;  // not ready yet: AdvancePlan holds the outputs until it is
    return;
  }
  controller_.SetReference(planned_.ReferenceFrom(d->time - swing_origin_));
}

void WalkingController::UpdateBarriers() {
  controller_.SetStepBarriers(settings_.controller.step_barriers &&
                              (phase_ != Phase::kGait || settings_.gait_step_barriers));
  // The gait steps' barrier tuning, set only when a tick moves into or out of them.
  if ((phase_ == Phase::kGait) == gait_barrier_tuning_) return;
  gait_barrier_tuning_ = phase_ == Phase::kGait;
  if (gait_barrier_tuning_) {
    StepBarrierParams geometry = settings_.controller.barrier_params;
    geometry.start_margin = settings_.gait_barrier_start_margin;
    geometry.width_min_radius = settings_.gait_barrier_width_min_radius;
    controller_.SetBarrierTuning(settings_.gait_ecbf, geometry);
    controller_.SetBarrierFrameAtEntry(settings_.gait_barrier_frame_at_entry);
    controller_.SetStanceDamping(settings_.gait_stance_damping);
  } else {
    controller_.SetBarrierTuning(settings_.controller.qp.ecbf, settings_.controller.barrier_params);
    controller_.SetBarrierFrameAtEntry(settings_.controller.barrier_frame_at_entry);
    controller_.SetStanceDamping(settings_.controller.stance_damping);
  }
}

std::optional<Eigen::Vector2d> WalkingController::CopTarget(const mjData* d, Domain domain,
                                                            Foot stance) {
  const double elapsed = d->time - phase_start_;
  if (phase_ == Phase::kGait) {
    if (settings_.gait_dcm_feedback_rate > 0.0) return gait_->BalanceCop(d, domain, stance);
    return std::nullopt;
  }
  if ((phase_ == Phase::kSwing || phase_ == Phase::kUnload) && domain == Domain::kSingleSupport &&
      settings_.dcm_feedback_rate > 0.0) {
    return planned_.SwingBalanceCop(d, elapsed);
  }
  if (phase_ == Phase::kLoad && settings_.load_feedback_rate > 0.0)
    return planned_.LoadBalanceCop(d, elapsed);
  return std::nullopt;
}

ControllerFactory WalkingControllerFactory(const Scenario& scenario,
                                           const WalkingControllerSettings& settings) {
  if (settings.reference == ReferenceKind::kGait) {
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
  if (settings.reference == ReferenceKind::kLibrary) {
    const std::string path =
        settings.library_path.empty() ? DefaultGaitLibraryPath() : settings.library_path;
    const GaitLibrary library =
        ReadGaitLibrary(path, SoleSize{0.1, 0.05}, 7 + kJointCount, 6 + kJointCount);
    if (std::abs(library.vd - scenario.walk.speed) > 1e-6) {
      throw InputError(scenario.source, 0, "walk.speed",
                       "the gait library " + path + " walks at vd = " + std::to_string(library.vd) +
                           " m/s, not " + std::to_string(scenario.walk.speed));
    }
    // Every step the course asks for must lie inside the library's grid.
    const auto refuse = [&](const char* key, double lo, double hi,
                            const std::vector<double>& grid) {
      if (lo < grid.front() - 1e-9 || hi > grid.back() + 1e-9) {
        throw InputError(scenario.source, 0, key,
                         "steps of " + std::to_string(lo) + " to " + std::to_string(hi) +
                             " m are outside the gait library's " + std::to_string(grid.front()) +
                             " to " + std::to_string(grid.back()) + " m (" + path + ")");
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
