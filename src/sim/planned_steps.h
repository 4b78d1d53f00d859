// The planned references of the walking controller (sim/walking_controller.h): every
// domain of reference = "planned", and the steps from standing and the stop of the gait
// references. Each is planned when its domain begins, from the state measured then, with
// the linear inverted pendulum of control/lip_step_planner.h:
// - Start (the first double support): the ZMP moves away from the stance foot, then onto
//   it, so that at the end ξ is where step 0 needs it.
// - Swing (single support): PlanStep picks the centre-of-pressure offset u and the
//   single-support duration (settings.timing) that steer ξ toward the periodic gait of
//   the next step and predicts the centre of mass over the step. The swing sole goes
//   from where it is to the aim, `landing_depth` below the stance sole, over a bump of
//   `swing_clearance`, toe-down by up to `swing_pitch` early on and flat before it lands,
//   arriving at `touchdown_speed`; a late touchdown finds it still descending
//   (`swing_overrun`). The aim is the target moved by a step-to-step landing correction
//   and, up to `placement_range`, by the foothold change that takes up the ξ miss u could
//   not steer (within `placement_limit` of the target). The pendulum's z0 is the centre of
//   mass's measured height above the stance sole. Each plan's predicted ξ at the end of
//   its step is compared with the ξ measured at the next plan, and a share of the error
//   (`dcm_correction_gain`) accumulates into a bias the later steps plan with.
// - Load (the double support after a touchdown): the ZMP moves from the rear sole to the
//   front one while the springs hand the weight over; its duration (settings.load_timing)
//   brings ξ to the last plan's prediction.
// - Stop (after the last stone): the centre of mass moves between the feet in `stop_time`.
// A reference is `samples` whole-body poses (sim/pose_solver.h) whose outputs and δp_hip
// are fitted with 7th-order Béziers in a time-based τ. Two passes for a swing: the first
// gives the swing's angular momentum, whose ZMP shift the second plans around.
//
// Planning can be spread over control ticks (Advance with a budget); the plan's time
// still runs from the moment its domain began, and ReferenceFrom gives the part of it
// still ahead. Every buffer is sized by the constructor: no call allocates.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "control/bezier.h"
#include "control/lip_step_planner.h"
#include "control/virtual_constraints.h"
#include "core/robot_state.h"
#include "sim/centre_of_mass.h"
#include "sim/pose_solver.h"
#include "sim/walk_types.h"
#include "sim/walking_settings.h"

namespace stonewalk {

class PlannedSteps {
 public:
  // Throws std::invalid_argument for fewer than 8 samples (a 7th-order fit needs 8).
  PlannedSteps(const mjModel* m, const WalkingControllerSettings& settings,
               const VirtualConstraints& constraints);

  // The poses' posture, pelvis height above the stance sole [m] and waist pitch [rad]:
  // `steps` for the plans of the walk, `stop` for those after the last stone (the
  // settings' pelvis_height and waist_pitch for both until set).
  using Posture = std::array<double, 2>;
  void SetPosture(const Posture& steps, const Posture& stop);

  // Begin the plan of a domain starting now, from `state` measured now (copied).
  void BeginStart(const RobotState& state, Foot stance, const StepContext& context);
  void BeginSwing(const RobotState& state, Foot stance, const StepContext& context);
  void BeginLoad(const RobotState& state, Foot front, const StepContext& context);
  // Plans on for at most `budget` work units (an inverse-kinematics iteration each; 0: no
  // limit). True once the reference is ready.
  bool Advance(int budget);
  bool ready() const { return stage_ == Stage::kReady; }
  // The work units the plan begun last has taken so far. One call of Advance with a
  // budget takes at most that budget plus kPoseEndUnits (a pose whose last iteration used
  // the budget up ends), and at most kSwingTimingUnits with a smaller budget.
  int work() const { return work_; }

  // The ready reference from `elapsed` seconds into its domain on: the curves' part still
  // ahead (de Casteljau), over the time that is left. elapsed 0: the whole plan.
  const GaitReference& ReferenceFrom(double elapsed);
  // A reference for `domain` on `stance` that carries the outputs and δp_hip of `state`
  // on at their present rates (for the ticks before a plan is ready).
  const GaitReference& HoldReference(const RobotState& state, Domain domain, Foot stance);

  // The duration of the load part being planned or tracked (set by BeginLoad) [s].
  double load_duration() const { return load_duration_; }
  // The centre-of-pressure targets that close the loop on ξ, `elapsed` seconds into the
  // ready swing (stance sole) or load (both soles) plan; nullopt before it is ready.
  std::optional<Eigen::Vector2d> SwingBalanceCop(const mjData* d, double elapsed);
  std::optional<Eigen::Vector2d> LoadBalanceCop(const mjData* d, double elapsed);

  static constexpr int kBezierOrder = 7;
  // Work units of a pose's end (forward dynamics and outputs) and of a swing's timing
  // (angular momentum, PlanStep, placement) in Advance's budget.
  static constexpr int kPoseEndUnits = 1;
  static constexpr int kSwingTimingUnits = 10;

 private:
  enum class Motion { kStart, kSwing, kLoad, kStop };
  enum class Stage { kIdle, kPoses, kSwingTiming, kReady };

  // The common start of the Begin functions: the state and context copied, the work reset.
  void BeginPlan(const RobotState& state, Foot stance, const StepContext& context, Motion motion);
  // The pose at time t of the motion being planned.
  PoseTarget Target(double t) const;
  PoseTarget StartTarget(double t) const;
  PoseTarget SwingTarget(double t) const;
  PoseTarget LoadTarget(double t) const;
  PoseTarget StopTarget(double t) const;
  // Starts the poses of `domain` over `duration` (with_shift: keep them for the ZMP shifts).
  void BeginPoses(Domain domain, double duration, bool with_shift);
  // The swing's second pass: ZMP shifts of pass one, step timing, placement.
  void PlanSwingTiming();
  // Fits the sampled poses into reference_.
  void FitReference();
  // The ZMP shifts of the angular momentum rate of the poses, dt apart.
  void AngularMomentumShifts(double dt);
  ComState MeasureCom(double* height);  // of state_, height above the stance sole
  LipGait PlanningGait(double com_height) const;
  Eigen::Vector2d UpdateDcmCorrection(Foot stance, const Eigen::Vector2d& dcm, const LipGait& gait);
  double LoadDuration(const LipGait& gait, const ComState& start, const Eigen::Vector2d& zmp_start,
                      const Eigen::Vector2d& zmp_end) const;
  Eigen::Vector2d UpdateLandingCorrection(Foot stance, const Eigen::Vector2d& landed,
                                          const Eigen::Vector2d& target,
                                          const StepContext& context);
  const SoleKinematics& Sole(Foot side) const {
    return side == Foot::kLeft ? state_.left_sole : state_.right_sole;
  }

  const mjModel* model_;
  WalkingControllerSettings settings_;
  Posture steps_posture_, stop_posture_;
  double pelvis_height_ = 0.0, waist_pitch_ = 0.0;  // the plan in progress's posture
  VirtualConstraints constraints_;
  PoseSolver solver_;
  CentreOfMass com_;
  double full_load_compression_ = 0.0;  // spring compression under the whole weight [m]

  // The plan in progress: its state and context at the start, motion, stage, domain,
  // duration and the next sample.
  RobotState state_;
  StepContext context_;
  Foot stance_ = Foot::kLeft;
  Motion motion_ = Motion::kStart;
  Stage stage_ = Stage::kIdle;
  Domain domain_ = Domain::kDoubleSupport;
  double duration_ = 0.0;
  bool with_shift_ = false;
  int sample_ = 0;
  bool pose_open_ = false;
  int work_ = 0;

  // What the poses follow, per motion.
  struct StartMotion {
    LipGait gait;
    ComState start;  // relative to p
    Eigen::Vector2d p, q, via;
    ComState after_first;
    double first = 0.0, second = 0.0;
    Eigen::Vector3d swing_position;
    Eigen::Matrix3d swing_rotation;
    double start_height = 0.0;
  } start_;
  struct SwingMotion {
    LipGait gait;
    ComState start;  // relative to p
    Eigen::Vector2d p, target, aim, correction, bias;
    Eigen::Vector3d lift, land;
    Eigen::Matrix3d rotation;
    double dt = 0.0;
  } swing_;
  struct LoadMotion {
    LipGait gait;
    ComState start;
    Eigen::Vector2d zmp_start, zmp_rate, middle;
    Eigen::Vector3d rear_position;
    Eigen::Matrix3d rear_rotation;
    double front_spring = 0.0, rear_spring = 0.0;
  } load_;

  // Buffers. Per Domain: the fit at the sample phases i/(samples−1), the sampled
  // outputs then δp_hip ((outputs + 1) × samples), and their coefficients.
  std::array<BezierFitter, 2> fitters_;
  std::array<Eigen::MatrixXd, 2> values_;
  std::array<Eigen::MatrixXd, 2> fits_;
  Eigen::MatrixXd poses_;                  // nq × samples, for AngularMomentumShifts
  std::vector<Eigen::Vector3d> momentum_;  // per sample
  // The swing: ZMP shifts and ZMPs per sample, zero shifts, the planned centre-of-mass
  // path and a scratch path.
  std::vector<Eigen::Vector2d> zmp_shift_, zmp_, no_shift_;
  std::vector<ComState> com_path_, other_path_;
  ActualOutputs hold_outputs_;
  Eigen::Matrix<double, kOutputRowCount, 1> hold_rates_;
  GaitReference reference_;  // the last plan
  GaitReference tail_;       // ReferenceFrom's
  GaitReference hold_;       // HoldReference's

  // Kept from step to step.
  Eigen::Vector2d zmp_offset_ = Eigen::Vector2d::Zero();  // u of the last single support
  struct SwingPlan {  // for SwingBalanceCop: origin of the path, samples' spacing, ω
    Eigen::Vector2d origin = Eigen::Vector2d::Zero();
    double dt = 0.0;
    double omega = 0.0;
    bool valid = false;
  } swing_plan_;
  struct LoadPlan {  // for LoadBalanceCop: the pendulum (world), ZMP start and rate, front sole
    LipGait gait;
    ComState start;
    Eigen::Vector2d zmp_start = Eigen::Vector2d::Zero();
    Eigen::Vector2d zmp_rate = Eigen::Vector2d::Zero();
    Eigen::Vector2d front = Eigen::Vector2d::Zero();
    bool valid = false;
  } load_plan_;
  double load_duration_ = 0.0;
  // The step-to-step correction, y mirrored to a left stance, and the last plan's
  // predicted ξ at the end of its step (world).
  Eigen::Vector2d dcm_correction_ = Eigen::Vector2d::Zero();
  std::optional<Eigen::Vector2d> predicted_dcm_;
  // The landing correction (a left foot's frame) and the target of the step in progress.
  Eigen::Vector2d landing_correction_ = Eigen::Vector2d::Zero();
  std::optional<Eigen::Vector2d> aimed_target_;
};

// A reference of the QP controller's sizes, all zero, with hip paths (time-based τ).
GaitReference ZeroPlannedReference();

}  // namespace stonewalk
