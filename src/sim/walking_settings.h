// The walking controller's settings (sim/walking_controller.h), each with the value the
// built-in scenarios run with. A scenario sets any of them in a [controller.<table>] table
// (ApplyControllerSettings; the tables and keys: ControllerSettingTable(), listed with
// their meaning and the measurements behind each value in docs/controller_settings.md),
// and run.json records them all (ControllerSettingsJson).
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "control/lip_step_planner.h"
#include "core/scenario.h"
#include "sim/clf_qp_controller.h"

namespace stonewalk {

// The QP controller's settings under the walking controller: ε 0.045, a lower O2 dome
// (d2 0.6 m), a 5 mm window margin and the swing leg's joint-limit rows at the model's
// ranges; the rest as ClfQpControllerSettings.
ClfQpControllerSettings WalkingQpSettings();

struct WalkingControllerSettings {
  ClfQpControllerSettings controller = WalkingQpSettings();
  ReferenceKind reference = ReferenceKind::kPlanned;
  std::string gait_path;     // kGait: the gait file; empty: DefaultGaitPath()
  std::string library_path;  // kLibrary: the gait library; empty: DefaultGaitLibraryPath()

  // The optimised gaits (kGait, kLibrary; sim/gait_steps.h).
  bool gait_swing_placement = true;  // the swing landing moved onto the stone (PlaceSwing)
  int gait_entry_steps = 2;          // planned steps from standing before the gait [≥ 1]
  // The rate k [1/s] of the ξ feedback on the centre of pressure about the gait's nominal
  // ξ(τ); 0 tracks every output (pure HZD tracking).
  double gait_dcm_feedback_rate = 12.0;
  // This long [s] after a touchdown the entry blend takes its offsets again (MuJoCo's soft
  // impact goes on for some milliseconds after the detection); 0: no.
  double gait_impact_settle = 0.008;
  // y1 tracks the gait's own hip velocity δṗ_hip^d(τ) instead of the constant vd (only
  // where y1 is in the CLF, gait_dcm_feedback_rate 0).
  bool gait_hip_velocity = false;
  bool gait_step_barriers = false;  // the gait steps have the step barriers h1..h4
  // The ECBF poles β, γd (eqs. (15), (24)) and the barriers' lift-off margin on the gait
  // steps (an optimised swing approaches the barriers faster than a planned one).
  EcbfParams gait_ecbf{80.0, 80.0};
  double gait_barrier_start_margin = 0.03;  // [m], StepBarrierParams::start_margin
  // [m], StepBarrierParams::width_min_radius: a smaller O4 lets an optimised swing, which
  // first moves in towards the stance sole, widen late.
  double gait_barrier_width_min_radius = 0.2;
  // [m]: in the gait modes (their planned entry steps too) in place of the QP's
  // cop_half_width, so that the ξ feedback reaches further across the 5 cm half-width sole.
  double gait_cop_half_width = 0.045;
  // The gait steps' barriers in the frame of the stance sole at the domain's entry
  // (ClfQpControllerSettings::barrier_frame_at_entry): a gait step's loaded sole can turn
  // on its stone by 0.1-0.4 rad (docs/gait_library.md); the planned steps' frame moves.
  bool gait_barrier_frame_at_entry = true;
  // ClfQpControllerSettings::stance_damping on the gait steps [1/s]: their loaded soles
  // tip and turn on their stones (docs/gait_library.md).
  double gait_stance_damping = 30.0;
  double gait_underrun = 0.3;  // DomainReference::underrun of both gait domains
  // kLibrary: the pelvis height of the planned entry steps [m]; 0: the planned pelvis_height.
  double gait_entry_pelvis_height = 1.0;
  // The swing landing moves by the stone's miss plus these shares (x, y) of the ξ error,
  // through the end coefficients of the swing slope and leg roll (PlaceSwing).
  Eigen::Vector2d gait_placement_gain{0.2, 0.15};
  // kLibrary: each gait domain's τ runs from the δp_hip measured when it begins.
  bool gait_phase_from_entry = false;
  bool gait_monotone_phase = false;  // library: τ never goes back within a domain
  // kLibrary: one step of preview. Each single support steers ξ (the centre-of-pressure
  // feedback's target) across toward where the next step's gait has it at its impact,
  // relative to the landing sole: of the gait for this step's length and the next step's
  // width, against this step's (widths stone to stone).
  bool gait_step_preview = true;
  // kLibrary: each swing goes from the gait of the step just made to the gait of the step
  // ahead (Bézier coefficient j takes the share 0, 0, 0.2, …, 1, 1 of the latter).
  bool gait_transition_blend = true;
  // kLibrary: the swing begins once the hip has passed the double support's hip_end.
  bool gait_early_unload = true;

  // The planned steps (kPlanned, and the entry steps and stop of the others;
  // sim/planned_steps.h).
  double initiation_shift = 0.5;                 // gait initiation: ZMP to its via point [s]
  double initiation_settle = 0.5;                // then onto the stance sole [s]
  LipGait gait = PlanningPendulum();             // durations and nominal step (z0 is measured)
  StepTiming timing{0.40, 0.65, 26, 0.04};       // single-support durations PlanStep may pick
  StepTiming load_timing{0.04, 0.16, 13, 0.04};  // double-support durations after a touchdown
  double swing_clearance = 0.09;                 // sole height at mid-swing [m]
  // Toe-down swing sole: by up to this [rad] in the first `swing_pitch_end` of single
  // support (θ·sin²(π s / end)), flat again well before touchdown.
  double swing_pitch = 0.1;
  double swing_pitch_end = 0.7;  // share of single support
  double landing_depth = 0.005;  // end-of-swing sole below the stance sole height [m]
  double touchdown_speed = 0.2;  // the swing sole's planned descent speed at the end [m/s]
  // A late touchdown: the swing reference goes on along its end tangent for this share of
  // the single-support duration (DomainReference::overrun).
  double swing_overrun = 0.2;
  double pelvis_height = 0.95;  // pelvis origin above the stance sole in the poses [m]
  double waist_pitch = 0.0;     // waist pitch of the poses [rad]
  double stop_time = 1.0;       // after the last stone: centre of mass to mid-feet [s]
  // Step-to-step correction: the share of each step's ξ prediction error (measured at the
  // next plan) added to the bias every later step plans with.
  double dcm_correction_gain = 0.6;
  // The foothold moves by up to placement_range [m] per axis to take up the ξ miss u
  // could not steer; the aim stays within placement_limit of the target.
  double placement_range = 0.01;
  double placement_limit = 0.015;
  // The share of each touchdown's error from its target added to the offset every later
  // step aims with (y mirrored per foot); 0: aim at the target.
  double landing_correction_gain = 0.5;
  // The rate k [1/s] at which the stance sole's centre of pressure steers ξ back to the
  // plan in single support (SwingBalanceCop) and both soles' in the load part
  // (LoadBalanceCop); 0 tracks every output instead.
  double dcm_feedback_rate = 4.0;
  double load_feedback_rate = 4.0;
  double joint_limit_margin = 0.05;  // the poses keep this far inside each joint's range [rad]
  int samples = 12;                  // inverse-kinematics poses per reference [≥ 8]
  int ik_iterations = 200;           // per pose, at most
  // The planning a domain switch starts is spread over control ticks, at most this many
  // inverse-kinematics iterations per tick (PlannedSteps::Advance); until it is done the
  // outputs go on from where they are (PlannedSteps::HoldReference). 0: the whole plan
  // in the switch's tick.
  int planning_iterations_per_tick = 80;
  // With a limited planning budget, the swing after a start or load part is planned this
  // long [s] before that part ends (from the state then), to be ready when it begins.
  double swing_plan_lead = 0.005;

  // The pendulum's durations and nominal step: a 0.55 s single support.
  static LipGait PlanningPendulum();
};

// The settings the built-in scenarios run with (WalkingControllerSettings{}).
WalkingControllerSettings DefaultWalkingControllerSettings();

// One setting a scenario can give as [controller.<table>] <key> = value.
struct ControllerSetting {
  const char* table;
  const char* key;
  SettingKind kind;
  double min, max;  // the accepted range (numbers and integers)
  const char* meaning;
  void* (*field)(WalkingControllerSettings&);  // where it lives
};
const std::vector<ControllerSetting>& ControllerSettingTable();

// Sets each value in *settings. Throws InputError naming the file, line and key for an
// unknown table or key, a value of the wrong kind or outside its range.
void ApplyControllerSettings(const std::vector<ControllerSettingValue>& values,
                             WalkingControllerSettings* settings);

// Every setting of the table with its value in `settings`, by table and key.
nlohmann::json ControllerSettingsJson(const WalkingControllerSettings& settings);

}  // namespace stonewalk
