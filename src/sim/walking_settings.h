// The walking controller's settings (sim/walking_controller.h): the reference the steps
// track, the planned steps' pendulum, timing, swing and pose settings, and the gait
// references' feedback and placement. DefaultWalkingControllerSettings() holds the values
// the built-in scenarios run with.
#pragma once

#include <Eigen/Core>
#include <string>

#include "control/lip_step_planner.h"
#include "sim/clf_qp_controller.h"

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
  int ik_iterations = 200;         // per pose, at most
  // The planning a domain switch starts is spread over control ticks, at most this many
  // inverse-kinematics iterations per tick (a pose's end and the step timing count as
  // a few; PlannedSteps::Advance). Until it is done the outputs go on from where they
  // are (PlannedSteps::HoldReference). 0: the whole plan in the switch's tick.
  int planning_iterations_per_tick = 0;
};

WalkingControllerSettings DefaultWalkingControllerSettings();

}  // namespace stonewalk
