// The controller of `stonewalk run`: the CLF-ECBF-QP (sim/clf_qp_controller.h) with a
// gait reference chosen per domain, and the start sequence from standing.
//
// Start sequence. The run begins in double support on the start platform with the right
// foot as stance (step 0 is made by the left foot). The first double support tracks the
// weight-shift reference (control/virtual_constraints.h, WeightShiftReference, relabelled
// for the right foot): the stance ankle rolls the hip over the right foot and the left
// knee bends until the left sole's force crosses the ds→ss guard. Single support then
// enters step 0 like any other step.
//
// Steps (PROVISIONAL, until models/durus/gait_nominal.json exists; it does not walk yet,
// see below): a quasi-static reference rebuilt from the measured state and the next
// target, τ time-based, vd = 0. It is not the paper's HZD gait.
// - Swing (single support): the outputs go from their actual values through a pose with
//   the swing sole lifted `swing_clearance`, halfway to the target, to a pose with the
//   sole on the target, `landing_depth` below the stance sole's height so that it touches
//   down; the centre of mass is held over the stance sole. Step barriers h1..h4 act as
//   in ClfQpController.
// - Load (double support after a touchdown): the front sole has only just touched and
//   carries nothing, and in the rigid double-support model u cannot load it (its normal
//   force comes from its passive spring), so the QP is infeasible there. Instead the
//   controller runs the single-support model on the rear (loaded) foot, with the front
//   sole's outputs aiming `landing_depth` plus one full-weight spring compression below
//   where it is, and the centre of mass moving over the front sole in `transfer_time`.
// - When the front sole carries `load_fraction` of the weight (after a third of the load
//   part) or at its end, the swing reference of the next step starts on the front foot;
//   the run loop's lift-off of the rear sole continues it without a restart.
// After the last stone the load part moves the centre of mass between the feet and stays.
// Poses come from inverse kinematics on the model (damped least squares on a scratch
// mjData: both soles flat, pelvis upright at `pelvis_height`, centre of mass xy, springs
// at the loads of the pose); their outputs are the Bézier control points.
// Measured on `flat`: the start sequence and step 0 work (the left sole lands within the
// ±2.5 cm window), but in the load part the rear ankle cannot move the centre of mass
// sideways within its centre-of-pressure bound, the front sole stays unloaded and the
// robot falls before step 1 lifts off.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

#include "control/virtual_constraints.h"
#include "core/robot_state.h"
#include "core/scenario.h"
#include "model/model.h"
#include "sim/clf_qp_controller.h"
#include "sim/mujoco_adapter.h"
#include "sim/run_loop.h"

namespace stonewalk {

struct WalkingControllerSettings {
  ClfQpControllerSettings controller;
  WeightShiftSpec start;           // the first double support (its single-support part
                                   // is replaced by step 0's swing at lift-off)
  double swing_time = 0.7;         // single support duration [s]
  double transfer_time = 1.5;      // load part of double support [s]
  double load_fraction = 0.6;      // front sole share of the weight that ends the load part
  double swing_clearance = 0.08;   // sole height of the mid-swing pose [m]
  double landing_depth = 0.01;     // end-of-swing sole below the stance sole height [m]
  double pelvis_height = 0.90;     // pelvis origin above the stance sole in the poses [m]
  int ik_iterations = 200;
};

WalkingControllerSettings DefaultWalkingControllerSettings();

class WalkingController : public Controller {
 public:
  // Throws InputError for a model without the DURUS names.
  WalkingController(const mjModel* m,
                    const WalkingControllerSettings& settings = DefaultWalkingControllerSettings());

  std::string name() const override { return controller_.name(); }
  void Tick(const mjData* d, const StepContext& context, TickRecord& record) override;

  const ClfQpController& controller() const { return controller_; }

 private:
  // References for the domain being entered, from the state in state_.
  GaitReference StartReference(Side stance);
  GaitReference SwingReference(Side stance, const StepContext& context);
  GaitReference LoadReference(Side rear, const StepContext& context);
  // Solves for a pose with the stance sole where it is now, the swing sole at
  // `swing_position` (flat, yawed like the stance sole), the pelvis upright at
  // pelvis_height, the centre of mass over `com_xy`, and the springs compressed as if
  // `loaded` carried the whole weight; starts from scratch_'s qpos. Returns the ss outputs
  // and δp_hip of the pose.
  void SolvePose(Side stance, Side loaded, const Eigen::Vector3d& swing_position,
                 const Eigen::Vector2d& com_xy,
                 Eigen::Matrix<double, kOutputRowCount, 1>* outputs, double* hip);

  const mjModel* model_;
  WalkingControllerSettings settings_;
  ClfQpController controller_;
  MujocoAdapter adapter_;
  RobotState state_;
  VirtualConstraints constraints_;
  ActualOutputs actual_;
  DataPtr scratch_;
  double full_load_compression_ = 0.0;  // spring compression under the whole weight [m]
  RobotState scratch_state_;
  // kUnload: the next step's swing reference, from the end of the load part until the
  // rear sole has lifted off and through that single support.
  enum class Phase { kStart, kSwing, kLoad, kUnload };
  Phase phase_ = Phase::kStart;
  ContactWrench front_wrench_, rear_wrench_;
  double phase_start_ = 0.0;
  bool started_ = false;
  Domain last_domain_ = Domain::kDoubleSupport;
  Foot last_stance_ = Foot::kLeft;
  double last_domain_start_ = 0.0;
};

// The factory DefaultController() returns. The scenario is not read yet: the provisional
// reference is quasi-static and has no speed; the gait file's vd will be checked against
// scenario.walk.speed once it exists.
ControllerFactory WalkingControllerFactory(const Scenario& scenario);

}  // namespace stonewalk
