// The controller of `stonewalk run`: the CLF-ECBF-QP (sim/clf_qp_controller.h) with a
// gait reference planned per domain, and the start sequence from standing.
//
// Start sequence. The run begins in double support on the start platform with the right
// foot as stance (step 0 is made by the left foot). The first double support tracks the
// weight-shift reference (control/virtual_constraints.h, WeightShiftReference, relabelled
// for the right foot): the stance ankle rolls the hip over the right foot and the left
// knee bends until the left sole's force crosses the ds→ss guard. Single support then
// enters step 0 like any other step.
//
// Steps, settings.reference = kPlanned (the default): each domain's reference is planned
// when the domain begins, from the measured state, with the linear inverted pendulum of
// control/lip_step_planner.h:
// - Single support (swing): the planner (PlanStep) picks the centre-of-pressure offset u
//   and the single-support duration (settings.timing) that steer the divergent component
//   ξ toward the periodic gait of the next step (the stone after the target), and
//   predicts the centre of mass over the step. The swing sole goes from where it is to
//   the aim, `landing_depth` below the stance sole, over a bump of `swing_clearance`,
//   toe-down by up to `swing_pitch` early on and flat before it lands, arriving at
//   `touchdown_speed`; a touchdown later than planned finds the reference
//   still descending (`swing_overrun`). The aim is the target moved by a step-to-step landing correction and, up to
//   `placement_range`, by the foothold change that takes up the ξ miss u could not steer
//   (it stays within `placement_limit` of the target, inside the barriers' window). Step
//   barriers h1..h4 act as in ClfQpController. The pendulum's height z0 is the centre of
//   mass's measured height above the stance sole (about 0.91 m while walking, not the
//   pelvis's 0.95). Each plan's predicted ξ at the end of its step is compared with the ξ
//   measured at the next plan; a share of that error (`dcm_correction_gain`) accumulates
//   into a bias the later steps plan with, step-to-step integral action against what the
//   pendulum does not model (measured: x errors of +1 to +4 cm every step).
//   Every tick of single support closes the loop on ξ (BalanceCop): the QP stops tracking
//   the two outputs that place the centre of mass over the stance sole and instead pulls
//   the stance sole's centre of pressure to u + (1 + k/ω)(ξ − ξ_plan), k =
//   `dcm_feedback_rate` (ClfQpController::SetCopTarget). With `load_feedback_rate` the
//   same holds through the load part of double support (LoadBalanceCop), for both soles'
//   centre of pressure about the planned ZMP ramp.
// - Double support after a touchdown (load): the centre of pressure moves from the rear
//   sole to the front one while the springs hand the weight over (front from its
//   measured compression to the full weight's, rear to none). Its duration
//   (settings.load_timing, LoadDuration) brings ξ to the last plan's prediction, so a
//   touchdown that came late is caught up. When that time is up the next step's swing
//   reference starts on the front foot; the run loop's lift-off of the rear sole
//   continues it without a restart.
// - After the last stone the centre of mass moves to between the feet in `stop_time`.
// Steps, settings.reference = kGait: the first `gait_entry_steps` steps from standing are
// planned as above (the way into walking); at the touchdown that ends them the
// controller hands over to the optimised HZD gait (models/durus/gait_nominal.json,
// sim/gait_file.h): in every domain until the last stone the QP tracks the file's Bézier
// curves in the state-based τ(q) of δp_hip (paper §II-C), with vd from the file and the
// tracker's entry blend taking up the step from the planned motion (taken again once the
// impact has settled, `gait_impact_settle`); a hip still behind τ = 0 follows the curves'
// start tangents back (`gait_underrun`). As the step-to-step regulator a 3D
// underactuated orbit needs, it uses the same ξ feedback on the centre of pressure as
// above (`gait_dcm_feedback_rate`), about the gait's own nominal ξ and centre of
// pressure at this τ (from the file's nodes and their contact wrenches, the latter's
// trend in τ); with it y1 and the stance ankle roll leave the CLF. The swing sole is
// placed on the stone (`gait_placement_gain`). After the last stone the planned stop
// follows. The planned poses then carry the pelvis at the gait's post-impact height and
// waist pitch instead of `pelvis_height` and `waist_pitch`.
// Each planned reference is `samples` poses by inverse kinematics on the model (damped least
// squares on a scratch mjData: soles flat, pelvis upright at `pelvis_height` above the
// stance sole, centre of mass on the planned path, springs at the planned loads),
// whose outputs and δp_hip are fitted with 7th-order Béziers in a time-based τ.
//
// Planning a reference happens inside a control tick, at a domain switch; it works in
// buffers sized by the constructor, so that no tick allocates (issue 8 budget).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Cholesky>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "control/bezier.h"
#include "control/lip_step_planner.h"
#include "control/virtual_constraints.h"
#include "core/robot_state.h"
#include "core/scenario.h"
#include "model/model.h"
#include "sim/clf_qp_controller.h"
#include "sim/gait_file.h"
#include "sim/gait_library.h"
#include "sim/mujoco_adapter.h"
#include "sim/run_loop.h"

namespace stonewalk {

// The double-support (load) durations LoadDuration chooses between: a touchdown that comes
// late finds ξ ahead of the plan, and handing the centre of pressure to the front foot
// sooner takes that back (ξ diverges from a ZMP still near the rear sole).
struct DoubleSupportTiming {
  double shortest = 0.10;  // [s]
  double longest = 0.10;   // [s]
  int candidates = 1;      // evenly spaced over [shortest, longest]; 1: the nominal only
  double weight = 0.04;    // cost of leaving the nominal duration [m²/s²]
};

// The reference the steps track (see the header comment).
// kLibrary: as kGait, but at the start of every gait step (the double support after a
// touchdown) the gait is interpolated from the gait library (sim/gait_library.h) for the
// step from the stance sole to the step's target; its swing starts on the gait of the
// step just made (gait_transition_blend), begins once the hip has passed double
// support's end (gait_early_unload), and the entry steps keep the planned posture.
enum class ReferenceSource { kPlanned, kGait, kLibrary };

struct WalkingControllerSettings {
  ClfQpControllerSettings controller;
  ReferenceSource reference = ReferenceSource::kPlanned;
  std::string gait_path;        // kGait: the gait file; empty: DefaultGaitPath()
  std::string library_path;     // kLibrary: the gait library; empty: DefaultGaitLibraryPath()
  // kGait, kLibrary: the swing landing is moved onto the stone (PlaceGaitSwing); off, the
  // sole lands where the gait's own step takes it.
  bool gait_swing_placement = true;
  // kGait: planned steps from standing before the gait [≥ 1].
  int gait_entry_steps = 2;
  // kGait: the rate k [1/s] of the ξ feedback on the centre of pressure about the gait's
  // nominal ξ(τ); 0 tracks every output (pure HZD tracking).
  double gait_dcm_feedback_rate = 6.0;
  // kGait: this long [s] after a touchdown the entry blend takes its offsets again. The
  // touchdown is detected at the swing sole's first 20 N; MuJoCo's soft impact goes on for
  // some milliseconds and moves the new stance knee up to 6 rad/s away from the curve
  // (measured), which an entry blend taken at detection then leaves to the CLF. 0: no.
  double gait_impact_settle = 0.008;
  // kGait: y1 tracks the gait's own hip velocity δṗ_hip^d(τ) (FitHipVelocity; the shipped
  // gait's spans 0.42–0.77 m/s) instead of the constant vd. Matters only where y1 is in the
  // CLF (gait_dcm_feedback_rate 0). Off: from the earlier gait's fixed point, pure tracking
  // made 5 steps without it and 2 with it.
  bool gait_hip_velocity = false;
  // kGait: the steps on the gait have the step barriers h1..h4 (the planned ones always do).
  // Off: the optimised swing passes close to O2's dome and inside O4's arc, and the ECBF
  // rows then slowed every step and raised V (from the gait's own fixed point the shipped
  // gait walked 50 steps without them and fell with them).
  bool gait_step_barriers = false;
  // kGait, kLibrary: the ECBF poles β, γd (eqs. (15), (24)) and the barriers' lift-off
  // margin on the gait steps. An optimised swing approaches the barriers faster than a
  // planned one; with the planned steps' β = γd = 20/s the rows held 40 % of the gait
  // steps' ticks and slowed every swing (docs/gait_library.md).
  EcbfParams gait_ecbf{40.0, 40.0};
  double gait_barrier_start_margin = 0.03;  // [m], StepBarrierParams::start_margin
  // kGait: DomainReference::underrun of both gait domains. After a planned step the hip
  // can still be behind the gait's τ = 0 when a domain begins (an early lift-off); held
  // at τ = 0, the desired rates then jumped when τ left 0. 50 flat steps, seeds 1–50:
  // 50 complete with 0.3, 34 with 0.
  double gait_underrun = 0.3;
  // kGait, single support: the swing sole's landing moves by the stone's miss (its target
  // less the gait's own step from the stance sole) plus these shares (x, y) of the ξ
  // error of GaitBalanceCop, through the end coefficients of the swing slope and leg
  // roll (PlaceGaitSwing). 50 flat steps, seeds 1–50: all complete with every touchdown
  // inside its window; without the ξ share 49 complete; without any placement all 50
  // complete but 24 of 2500 touchdowns land outside their windows.
  Eigen::Vector2d gait_placement_gain{0.2, 0.15};
  // kLibrary: each gait domain's τ runs from the δp_hip measured when it begins (not the
  // gait's own hip_start) to the gait's hip_end. After a step of another length the hip
  // enters the next gait's domains ahead of or behind their start: a short step before a
  // long one put the hip past the long gait's whole double support (τ held at 1) and 0.56
  // of the way into its swing at lift-off. Off by default: with early_unload and
  // transition_blend that no longer happens, and on tuning seeds 11-30 the library with
  // barriers passed case 1 3/20 without it, 0/20 with it (docs/gait_library.md). (kGait
  // keeps the paper's τ: flat, seeds 1-10, lost one run of 10 with it.)
  bool gait_phase_from_entry = false;
  // kLibrary: each step's single-support curves go from the gait of the step just made
  // (measured, sole to sole) to the gait of the step ahead: Bézier coefficient j takes
  // the share w_j of the step ahead's (w = 0, 0, 0.2, …, 1, 1: the start and its tangent
  // from the last step's gait, the landing and its tangent from the next one's); double
  // support is the last step's. Off: the whole step on the gait of the step ahead.
  bool gait_transition_blend = true;
  // kLibrary: once the hip has passed the double-support domain's hip_end, the swing
  // curves are tracked (the rear sole is lifted) without waiting for the ds→ss guard.
  bool gait_early_unload = true;
  double initiation_shift = 0.5;   // gait initiation: ZMP to its via point [s]
  double initiation_settle = 0.5;  // then onto the stance sole [s]
  LipGait gait;                    // durations, nominal step (its com_height is measured, see below)
  double swing_clearance = 0.09;   // sole height at mid-swing [m]
  // The swing sole pitches toe-down by up to this [rad] in the first `swing_pitch_end` of
  // single support (θ·sin²(π s / end), flat again well before touchdown): with the knee
  // bent and the hip still back, a world-flat sole needs the ankle at its −0.8 rad stop.
  double swing_pitch = 0.0;
  double swing_pitch_end = 0.7;    // share of single support
  double landing_depth = 0.005;    // end-of-swing sole below the stance sole height [m]
  double touchdown_speed = 0.0;    // the swing sole's planned descent speed at the end [m/s]
  // A touchdown later than planned: the swing reference goes on along its end tangent
  // for this share of the single-support duration (DomainReference::overrun).
  double swing_overrun = 0.0;
  double pelvis_height = 0.95;     // pelvis origin above the stance sole in the poses [m]
  double waist_pitch = 0.0;        // waist pitch of the poses [rad]
  double stop_time = 1.0;          // after the last stone: centre of mass to mid-feet [s]
  // Step-to-step correction: the share of each step's divergent-component prediction
  // error (measured at the next plan) added to the bias every later step plans with.
  double dcm_correction_gain = 0.6;
  StepTiming timing;               // single-support durations the step planner may pick
  DoubleSupportTiming load_timing;  // double-support durations after a touchdown
  // Foot placement inside the stone's window: the foothold moves by up to this [m] per
  // axis to take up the divergent-component miss that u could not steer, and the aim
  // (with the landing correction) stays within placement_limit of the target.
  double placement_range = 0.0;
  double placement_limit = 0.02;
  // Step-to-step correction of where the swing sole is aimed: the share of each
  // touchdown's error from its target (measured at the next plan) added to the offset
  // every later step aims with, y mirrored per foot. 0: aim at the target.
  double landing_correction_gain = 0.0;
  // Single support: the rate k [1/s] at which the stance sole's centre of pressure steers
  // the measured ξ back to the planned one (BalanceCop); 0 tracks every output instead.
  double dcm_feedback_rate = 0.0;
  // The same rate in the load part of double support, on both soles' centre of pressure
  // (LoadBalanceCop); 0 tracks every output there.
  double load_feedback_rate = 0.0;
  double joint_limit_margin = 0.0;  // the poses keep this far inside each joint's range [rad]
  int samples = 12;                // inverse-kinematics poses per reference
  int ik_iterations = 200;
};

WalkingControllerSettings DefaultWalkingControllerSettings();

class WalkingController : public Controller {
 public:
  // Throws InputError for a model without the DURUS names or (kGait) a bad gait file,
  // std::invalid_argument for fewer than 8 samples.
  WalkingController(const mjModel* m,
                    const WalkingControllerSettings& settings = DefaultWalkingControllerSettings());

  std::string name() const override { return controller_.name(); }
  void Tick(const mjData* d, const StepContext& context, TickRecord& record) override;

  const ClfQpController& controller() const { return controller_; }

 private:
  // The planned motion at one sample of a reference: where the swing sole and the
  // centre of mass are, and each spring's compression (by Side).
  struct PoseTarget {
    Eigen::Vector3d swing_position;
    Eigen::Matrix3d swing_rotation;
    Eigen::Vector2d com;
    double pelvis_height;  // pelvis origin above the stance sole [m]
    std::array<double, 2> spring;
  };

  // References for the domain being entered, from the state in state_, planned into
  // reference_.
  const GaitReference& StartReference(Side stance, const StepContext& context);
  const GaitReference& SwingReference(Side stance, const StepContext& context);
  const GaitReference& LoadReference(Side front, const StepContext& context);
  // Fits reference_ for `domain` (stance `stance`, duration `duration`) through the
  // poses of targets(t) (a callable double → PoseTarget) at `samples` times in
  // [0, duration]. With zmp_shift set, also writes the ZMP shift of the poses'
  // centroidal angular momentum rate at each sample (AngularMomentumShifts).
  template <typename Targets>
  void FitReference(SupportDomain domain, Side stance, double duration, const Targets& targets,
                    std::vector<Eigen::Vector2d>* zmp_shift = nullptr);
  // AngularMomentumZmpShift at each column of plan_.poses (qpos), poses dt apart, into
  // *shift (one per column).
  void AngularMomentumShifts(double dt, std::vector<Eigen::Vector2d>* shift);
  // The centre of mass and its velocity (world xy) in state_, and its height above the
  // stance sole (the LIP's z0 for the plan made from this state).
  ComState MeasureCom(Side stance, double* height);
  // The centre of mass (world xy), its velocity and its height (world z) for qpos, qvel.
  ComState MeasureCom(const double* qpos, const double* qvel, double* height);
  // The stance sole's centre-of-pressure target in single support (world xy, from the
  // stance sole centre at planning): the planned u plus (1 + k/ω) times the error of the
  // measured ξ from the planned one at this time, k = dcm_feedback_rate.
  Eigen::Vector2d BalanceCop(const mjData* d);
  // The same in the load part of double support (both soles' centre of pressure, from
  // the front sole centre), about the load plan's ZMP ramp.
  Eigen::Vector2d LoadBalanceCop(const mjData* d);
  // kGait: the stance sole's centre-of-pressure target (from its centre, the front sole
  // in double support) that steers the measured ξ to the gait's nominal ξ at this τ.
  // Also keeps the measured ξ's error from the nominal one in gait_dcm_error_.
  Eigen::Vector2d GaitBalanceCop(const mjData* d, SupportDomain domain, Side stance);
  // kGait, kLibrary: the reference of a gait domain starting now (stance `stance`): the
  // step's gait (kLibrary, gait_phase_from_entry: with this domain's hip_start at the
  // measured δp_hip), into gait_placed_ and to the QP controller.
  void StartGaitDomain(SupportDomain domain, Side stance);
  // kGait, single support: the gait's ss curves with the swing slope and leg roll moved
  // so that the sole lands at the target plus the ξ share (settings); to the QP controller.
  void PlaceGaitSwing(Side stance, const StepContext& context);
  // kGait, kLibrary: reads the gait file or library and the nominal balance of its nodes
  // (constructor).
  void LoadGait();
  // The nominal balance (ξ, centre of pressure and τ at the nodes) and the gait's own step
  // (swing sole from the stance sole at ss τ = 1, left stance) of `gait`; also the mean
  // centre-of-mass height above the stance sole [m].
  struct GaitBalance;
  void MeasureGaitBalance(const GaitFile& gait, GaitBalance* balance, double* mean_height);
  // kLibrary: at the start of a gait step, the gait and its balance for the step from
  // the stance sole to the target (clamped into the library's grid).
  void SelectStepGait(Side stance, const StepContext& context);
  // δp_hip of qpos on `stance` (docs/method.md §2), linear in the joint angles.
  double HipPosition(const double* qpos, Side stance) const;
  // kGait: whether the domain being entered tracks the gait.
  bool GaitTakesOver(const StepContext& context) const;
  // settings_.gait with the measured centre-of-mass height.
  LipGait PlanningGait(double com_height) const;
  // Folds the last prediction's error into dcm_correction_ (see the settings) and returns
  // the correction for a step on `stance` from the divergent component ξ (world).
  Eigen::Vector2d UpdateDcmCorrection(Side stance, const Eigen::Vector2d& dcm, const LipGait& gait);
  // The load duration whose LIP end state (ZMP from zmp_start to zmp_end) brings ξ nearest
  // the last plan's prediction for the end of this double support, with the timing cost
  // (settings.load_timing); the nominal one without a prediction.
  double LoadDuration(const LipGait& gait, const ComState& start, const Eigen::Vector2d& zmp_start,
                      const Eigen::Vector2d& zmp_end) const;
  // Folds the error of the last touchdown (`landed`, the stance sole centre now, against
  // the target it was aimed at) into landing_correction_ and returns the offset to aim
  // the swing sole at `target` with (aim = target − offset); zero after the course.
  Eigen::Vector2d UpdateLandingCorrection(Side stance, const Eigen::Vector2d& landed,
                                          const Eigen::Vector2d& target, const StepContext& context);
  // Solves for a pose with the stance sole where it is now and the rest as in `target`,
  // the pelvis upright; starts from scratch_'s qpos. Returns the ss
  // outputs and δp_hip of the pose.
  void SolvePose(Side stance, const PoseTarget& target,
                 Eigen::Matrix<double, kOutputRowCount, 1>* outputs, double* hip);

  // The inverse kinematics' variables: the free base and the 12 actuated leg joints.
  static constexpr int kPoseVariables = 18;
  // Rows of its task: stance sole pose, swing sole pose, pelvis orientation, centre of
  // mass xy, pelvis height.
  static constexpr int kPoseTaskRows = 18;
  using RowMajor3 = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>;

  // The buffers of the planning, sized once (the constructor) for the model and
  // settings.samples.
  struct PlanBuffers {
    // Throws std::invalid_argument for fewer than 8 samples (a 7th-order fit needs 8).
    PlanBuffers(const mjModel* m, const JointMap& map, int samples);

    // FitReference, per SupportDomain: the fit at the sample phases i/(samples−1), the
    // sampled outputs then δp_hip ((outputs + 1) × samples), and their coefficients
    // ((outputs + 1) × 8).
    std::array<BezierFitter, 2> fitters;
    std::array<Eigen::MatrixXd, 2> values;
    std::array<Eigen::MatrixXd, 2> fits;
    Eigen::MatrixXd poses;                  // nq × samples, for AngularMomentumShifts
    std::vector<Eigen::Vector3d> momentum;  // AngularMomentumShifts, per sample
    // SwingReference: the ZMP shifts and ZMPs per sample, zero shifts, the planned
    // centre-of-mass path and a scratch path.
    std::vector<Eigen::Vector2d> zmp_shift, zmp, no_shift;
    std::vector<ComState> com_path, other_path;
    // SolvePose: the variables' dofs, site/body Jacobians (3 × nv), the task Jacobian
    // and error, J Jᵀ + λ²I and its factorisation, the step and its qvel-sized form.
    std::array<int, kPoseVariables> dofs;
    RowMajor3 position_jacobian, rotation_jacobian;
    Eigen::MatrixXd task_jacobian, jjt;
    Eigen::VectorXd task_error, dls_solution, step, dq;
    Eigen::LDLT<Eigen::MatrixXd> ldlt;
    ActualOutputs pose_outputs;
    RowMajor3 com_jacobian;  // MeasureCom
  };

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
  PlanBuffers plan_;
  GaitReference reference_;  // the last planned reference (sized like the QP controller's)
  // kUnload: the next step's swing reference, from the end of the load part until the
  // rear sole has lifted off and through that single support.
  // kGait: a domain tracked on the optimised gait.
  enum class Phase { kStart, kSwing, kLoad, kUnload, kGait };
  Phase phase_ = Phase::kStart;
  Eigen::Vector2d zmp_offset_ = Eigen::Vector2d::Zero();  // u of the last single support
  // The last swing plan, for BalanceCop: the stance sole centre its path is relative to,
  // the samples' spacing and ω.
  struct SwingPlan {
    Eigen::Vector2d origin = Eigen::Vector2d::Zero();
    double dt = 0.0;
    double omega = 0.0;
    bool valid = false;
  } swing_plan_;
  // The load reference in progress, for LoadBalanceCop: its pendulum (world), the ZMP's
  // start and rate, and the front sole centre the ZMP runs to.
  struct LoadPlan {
    LipGait gait;
    ComState start;
    Eigen::Vector2d zmp_start = Eigen::Vector2d::Zero();
    Eigen::Vector2d zmp_rate = Eigen::Vector2d::Zero();
    Eigen::Vector2d front = Eigen::Vector2d::Zero();
    bool valid = false;
  } load_plan_;
  // The step-to-step correction, y mirrored to a left stance (x forward, y toward the
  // stance side), and the last plan's predicted ξ at the end of its step (world).
  Eigen::Vector2d dcm_correction_ = Eigen::Vector2d::Zero();
  std::optional<Eigen::Vector2d> predicted_dcm_;
  // The landing correction (a left foot's frame) and the target of the step in progress.
  Eigen::Vector2d landing_correction_ = Eigen::Vector2d::Zero();
  std::optional<Eigen::Vector2d> aimed_target_;
  // kGait, kLibrary: the gait file (the step's interpolated gait), and per SupportDomain the nominal ξ and centre of pressure
  // (relative to the stance sole centre, left stance) at the nodes' τ, for GaitBalanceCop.
  std::optional<GaitFile> gait_;
  struct NominalBalance {
    std::vector<double> tau;
    std::vector<Eigen::Vector2d> dcm, cop;
  };
  std::array<NominalBalance, 2> gait_balance_;
  struct GaitBalance {
    std::array<NominalBalance, 2> domains;
    Eigen::Vector2d step = Eigen::Vector2d::Zero();
  };
  // kLibrary: the library, each grid gait's balance, and the last step requested of it.
  std::optional<GaitLibrary> library_;
  std::vector<GaitBalance> library_balance_;
  // gait_transition_blend: the gait of the last step and its balance.
  std::optional<GaitFile> gait_last_;
  std::array<NominalBalance, 2> balance_last_;
  // Blends the balance tables of `blend` into *balance (sizes kept) and returns their step.
  Eigen::Vector2d BlendBalance(const GaitBlend& blend, std::array<NominalBalance, 2>* balance) const;
  Eigen::Vector2d library_step_ = Eigen::Vector2d::Zero();  // (length, width) [m]
  double gait_omega_ = 0.0;  // √(g/z0), z0 the nodes' mean centre-of-mass height [1/s]
  Eigen::Vector2d gait_origin_ = Eigen::Vector2d::Zero();  // stance sole centre at entry
  bool gait_settled_ = false;  // the entry blend was taken again after the impact
  bool gait_unloading_ = false;  // double support tracking the swing curves (gait_early_unload)
  Eigen::Vector2d gait_step_ = Eigen::Vector2d::Zero();       // swing sole at ss τ = 1, left stance
  Eigen::Vector2d gait_dcm_error_ = Eigen::Vector2d::Zero();  // measured − nominal ξ (world)
  GaitReference gait_placed_;  // the gait with PlaceGaitSwing's swing curves
  bool gait_barrier_tuning_ = false;  // the QP controller has the gait steps' barrier tuning
  double phase_start_ = 0.0;
  double load_duration_ = 0.0;  // of the load reference in progress [s]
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
