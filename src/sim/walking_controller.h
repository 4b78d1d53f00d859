// The controller of `stonewalk run`: the CLF-ECBF-QP (sim/clf_qp_controller.h) tracking a
// reference per domain, and the phase machine that decides which.
//
// Start. The run begins in double support on the start platform with the right foot as
// stance (step 0 is made by the left foot): the first double support shifts the weight
// onto the right foot (PlannedSteps' start), and its end begins step 0's swing.
//
// Phases. kStart, then per step kUnload (the swing reference, planned when the load part
// is over, tracked while the rear sole unloads and through single support; a lift-off
// continues it without a restart), or kSwing (a single support entered otherwise), and
// kLoad (the double support after a touchdown). With reference = "gait" or "library" the
// steps from `gait_entry_steps` on are kGait: every domain tracks the optimised gait
// (sim/gait_steps.h), and with the library the swing begins once the hip has passed the
// double support's end (`gait_early_unload`). After the last stone the planned stop.
//
// References. Planned ones (sim/planned_steps.h) are made from the measured state within
// `planning_iterations_per_tick` per tick: a swing after a start or load part (whose end
// is known) `swing_plan_lead` before that part ends, so that it is ready when the swing
// begins; one for a domain that began by an event (a touchdown, a lift-off) when it
// begins, the outputs carrying on from where they are until it is ready
// (PlannedSteps::HoldReference). Each is tracked from its time on. Gait domains take their curves
// from the gait. In both, the stance sole's centre of pressure closes the loop on ξ where the
// settings say so (ClfQpController::SetCopTarget).
#pragma once

#include <mujoco/mujoco.h>

#include <optional>
#include <string>

#include "control/virtual_constraints.h"
#include "core/robot_state.h"
#include "core/scenario.h"
#include "model/mujoco_adapter.h"
#include "sim/clf_qp_controller.h"
#include "sim/gait_steps.h"
#include "sim/planned_steps.h"
#include "sim/run_loop.h"
#include "sim/walking_settings.h"

namespace stonewalk {

class WalkingController : public Controller {
 public:
  // Throws InputError for a model without the DURUS names or (kGait, kLibrary) a bad gait
  // file, std::invalid_argument for fewer than 8 samples.
  WalkingController(const mjModel* m,
                    const WalkingControllerSettings& settings = DefaultWalkingControllerSettings());

  std::string name() const override { return controller_.name(); }
  nlohmann::json settings() const override { return ControllerSettingsJson(settings_); }
  void Tick(const mjData* d, const StepContext& context, TickRecord& record) override;

  const ClfQpController& controller() const { return controller_; }

 private:
  enum class Phase { kStart, kSwing, kLoad, kUnload, kGait };

  // The phase changes of this tick (domain switches, a load part's end, a gait's early
  // unload or settled impact), with the references they begin.
  void UpdatePhase(const mjData* d, const StepContext& context);
  // Enters `phase` now; planned phases begin their plan from state_.
  void EnterPhase(Phase phase, double time, Foot stance, const StepContext& context);
  // A plan in progress goes on; until it is ready its domain tracks the hold.
  void AdvancePlan(const mjData* d, const StepContext& context);
  // The swing planned ahead begins (kUnload) once it is ready and the part before is over.
  void StartPlannedSwing(const mjData* d);
  // It begins now (the part is over, or the rear sole lifted off before).
  void BeginPlannedSwing(const mjData* d);
  double PartEnd() const;    // the start or load part's duration [s]
  double SwingLead() const;  // how long before it ends the next swing is planned [s]
  // The step barriers and their tuning for the phase.
  void UpdateBarriers();
  // The centre-of-pressure target of this tick, if any.
  std::optional<Eigen::Vector2d> CopTarget(const mjData* d, Domain domain, Foot stance);
  bool Unloading() const {
    return phase_ == Phase::kUnload || (phase_ == Phase::kGait && gait_unloading_);
  }

  const mjModel* model_;
  WalkingControllerSettings settings_;
  ClfQpController controller_;
  MujocoAdapter adapter_;
  RobotState state_;  // measured at the last phase change
  VirtualConstraints constraints_;
  PlannedSteps planned_;
  std::optional<GaitSteps> gait_;
  Phase phase_ = Phase::kStart;
  double phase_start_ = 0.0;          // when the phase (and its plan's time) began [s]
  double reference_start_ = 0.0;      // when the QP's reference began (its domain entry) [s]
  bool planning_ = false;             // a planned reference is not ready yet
  bool plan_fresh_ = false;           // ... and no tick has advanced it
  bool swing_ahead_ = false;          // the plan is the swing after the start or load part
  double swing_origin_ = 0.0;         // when that swing plan's state was measured [s]
  bool gait_settled_ = false;         // kGait: the entry blend was taken again after the impact
  bool gait_unloading_ = false;       // kGait: double support tracking the swing curves
  bool gait_barrier_tuning_ = false;  // the QP controller has the gait steps' barrier tuning
  bool started_ = false;
  Domain last_domain_ = Domain::kDoubleSupport;
  Foot last_stance_ = Foot::kLeft;
  double last_domain_start_ = 0.0;
};

// The factory DefaultController() returns, with `settings`' reference source. The planned
// references take their speed from the nominal step and durations (LipGait); the gait
// file's vd is checked against scenario.walk.speed here (InputError naming both when they
// differ by more than 1e-6), and the file is read here too, so a bad one fails before the
// run.
ControllerFactory WalkingControllerFactory(
    const Scenario& scenario,
    const WalkingControllerSettings& settings = DefaultWalkingControllerSettings());

}  // namespace stonewalk
