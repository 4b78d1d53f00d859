// The paper's controller as a Controller for the run loop: each tick the MuJoCo adapter
// fills a RobotState, the constrained dynamics of the current domain (double support:
// stance and swing soles held; single support: stance sole held) give q̈ and λ affine in
// u, the virtual constraints and the gait reference give η, A and L²f, and the
// CLF–ECBF–QP (control/clf_ecbf_qp.h) gives the torques. In single support with
// step barriers enabled, h1..h4 (eqs. (31), (36)) are built once per step, at the first
// single-support tick, from the window of ±tolerance around context.target and the
// swing sole's lift-off position; they act until touchdown. In single support the swing
// foot's spring rests on its lower joint limit (the unloaded sole hangs on it), so the
// dynamics hold it there as a seventh constraint; otherwise the model would let the sole
// fall freely and mispredict the whole swing leg.
//
// StepContext fields read: domain, stance, domain_start_time (τ for time-based phases,
// and the detection of a new domain), target, tolerance, course_done (no barriers
// after the last stone). walk_speed is not used: vd is the gait reference's.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <optional>
#include <string>

#include "control/clf_ecbf_qp.h"
#include "control/constrained_dynamics.h"
#include "control/step_barriers.h"
#include "control/virtual_constraints.h"
#include "core/robot_state.h"
#include "model/joint_map.h"
#include "model/mujoco_adapter.h"
#include "sim/controller.h"

namespace stonewalk {

struct ClfQpControllerSettings {
  ClfEcbfQpSettings qp;
  LegLengths legs;                        // for δp_hip and the swing slope
  double blend_time = 0.15;               // decay of the domain-entry output offsets [s]
  double stance_min_normal_force = 20.0;  // f_z floor of the stance sole in ss [N]
  bool step_barriers = true;              // h1..h4 toward context.target in ss
  // For tests: a single support entered without step barriers still builds h1..h4 and
  // records their values (TickRecord::h, so trace.csv and run.json's barrier_min), but no
  // ECBF row enters the QP; the robot walks as without barriers.
  bool barrier_values_without_rows = false;
  StepBarrierParams barrier_params;  // l1, d2, O3/O4 radii (step_barriers.h)
  // The barriers' window is the stone's tolerance less this [m] on each side: h1..h4 hold
  // the sole centre inside the window at zero height, but a sole first touches with its
  // centre a few millimetres up (tilted by a degree), where the O2 dome is a few
  // millimetres shorter (eq. (31)).
  double window_margin = 0.0;
  // The barriers' swing coordinates keep the stance sole's centre and heading of the
  // domain's entry, so that the window stays on its stone when the loaded sole turns or
  // slides; false: they move with the stance sole at every tick.
  bool barrier_frame_at_entry = false;
  // The held soles' holonomic constraints ask for [a; α] = −k [v; ω] instead of 0 (a
  // contact task with velocity damping), so that a sole that has begun to tip, turn or slide
  // on its stone is brought to rest rather than left moving [1/s]; 0: J q̈ + J̇q̇ = 0.
  double stance_damping = 0.0;
  double cop_weight = 1.0;  // SetCopTarget's cost weight, per (N·m)²
  // In single support the QP keeps the swing leg's six joints this far [rad] inside
  // their model ranges (ClfEcbfQp's joint-limit barriers); negative: no such rows.
  double joint_limit_inset = -1.0;
};

class ClfQpController : public Controller {
 public:
  // Throws InputError for a model without the DURUS names, std::invalid_argument for a
  // bad reference or settings.
  ClfQpController(const mjModel* m, const GaitReference& reference,
                  const ClfQpControllerSettings& settings = ClfQpControllerSettings());

  std::string name() const override { return "clf_ecbf_qp"; }

  // Replaces the gait reference (throws std::invalid_argument for a bad one, keeping the
  // old); meant for the first tick of a domain, when the entry blend restarts.
  void SetReference(const GaitReference& reference) { tracker_.SetReference(reference); }
  const GaitReference& reference() const { return tracker_.reference(); }

  // With a target set, y1 (δp_hip) and the stance ankle roll, the two outputs that place
  // the centre of mass over the stance sole, leave the CLF, and the QP instead pulls the
  // centre of pressure of the soles on the ground to `offset` (world xy, from the stance
  // sole centre, the front one in double support; QpContacts::track_cop with
  // settings.cop_weight). The caller closes the loop on the centre of mass.
  // std::nullopt (the default): every output is tracked.
  void SetCopTarget(const std::optional<Eigen::Vector2d>& offset) { cop_target_ = offset; }

  // Whether the single-support domains entered from now on have the step barriers.
  void SetStepBarriers(bool on) { settings_.step_barriers = on; }
  // ClfQpControllerSettings::barrier_frame_at_entry from the next domain's entry on.
  void SetBarrierFrameAtEntry(bool on) { settings_.barrier_frame_at_entry = on; }
  // ClfQpControllerSettings::stance_damping from the next tick on.
  void SetStanceDamping(double rate) { settings_.stance_damping = rate; }
  // The ECBF poles and the barriers' geometry; the geometry applies from the next
  // single support on (its barriers are built when it begins).
  void SetBarrierTuning(const EcbfParams& ecbf, const StepBarrierParams& geometry) {
    qp_.SetEcbfParams(ecbf);
    settings_.barrier_params = geometry;
  }

  // Fills ctrl (finite, within ±torque_limit), tau, h, B, V, delta, delta_gamma,
  // qp_status ("ok", or the failure word of the full QP when the fallback of
  // clf_ecbf_qp.h was applied) and qp_us (the QP solve time).
  void Tick(const mjData* d, const StepContext& context, TickRecord& record) override;

  // The state read at the last tick.
  const RobotState& state() const { return state_; }
  // η, A, L²f and the desired outputs of the last tick (nullptr before the first).
  const OutputDynamics* output_dynamics() const { return output_dynamics_; }
  // The last tick's q̈ and λ affine in u under the held soles' constraints (nullptr before
  // the first tick).
  const ConstrainedDynamicsResult* constrained_dynamics() const { return constrained_dynamics_; }

 private:
  // Whether this tick begins a domain (a new domain, stance or start time); remembers it.
  bool NoteDomainEntry(const StepContext& context);
  // Adds the stance_damping term to a held sole's J̇q̇.
  void AddStanceDamping(const SoleKinematics& sole,
                        Eigen::Ref<Eigen::Matrix<double, 6, 1>> jdot_qdot) const;
  // q̈ and λ affine in u under the domain's holonomic constraints.
  const ConstrainedDynamicsResult& SolveConstrainedDynamics(bool single, Foot stance,
                                                            const SoleKinematics& stance_sole,
                                                            const SoleKinematics& swing_sole);
  // η, A and L²f of the domain (without the centre-of-mass outputs under SetCopTarget).
  const OutputDynamics* TrackOutputs(Domain domain, Foot stance, bool entering,
                                     const StepContext& context,
                                     const ConstrainedDynamicsResult& dynamics);
  // Single support: swing_, and at the domain's entry the step barriers.
  void UpdateSwingAndBarriers(const StepContext& context, bool entering, Foot stance,
                              const SoleKinematics& stance_sole, const SoleKinematics& swing_sole,
                              const ConstrainedDynamicsResult& dynamics);
  // h1..h4 of eqs. (31), (36) from the window about context.target, or none.
  void BuildStepBarriers(const StepContext& context, const SoleKinematics& stance_sole,
                         const Eigen::Matrix3d& to_swing);
  // The feet on the ground for the QP, with the centre-of-pressure target when set.
  void SetContacts(bool single, const SoleKinematics& stance_sole, const SoleKinematics& swing_sole,
                   QpContacts* contacts) const;
  // The swing leg's joint-limit rows (single support, joint_limit_inset ≥ 0).
  void SetSwingJointLimits(bool single, Foot stance);
  // The QP's command and diagnostics into the tick's record.
  void RecordQpResult(const ClfEcbfQpResult& result, bool single, bool with_barriers,
                      TickRecord& record) const;

  ClfQpControllerSettings settings_;
  MujocoAdapter adapter_;
  RobotState state_;
  VirtualConstraints constraints_;
  ActualOutputs actual_;
  OutputTracker tracker_;
  ConstrainedDynamics double_support_;
  ConstrainedDynamics single_support_;
  Eigen::MatrixXd single_support_jacobian_;   // 7 × nv: stance sole, swing spring
  Eigen::VectorXd single_support_jdot_qdot_;  // 7
  Eigen::MatrixXd double_support_jacobian_;   // 12 × nv: both soles, with stance_damping
  Eigen::VectorXd double_support_jdot_qdot_;  // 12
  ClfEcbfQp qp_;
  SwingKinematics swing_;
  std::optional<StepBarriers> barriers_;
  // barrier_frame_at_entry: the stance sole's centre and heading at the domain's entry.
  Eigen::Vector3d barrier_origin_ = Eigen::Vector3d::Zero();
  double barrier_yaw_ = 0.0;
  bool barrier_rows_ = false;  // barriers_ enter the QP (else only their values are recorded)
  const OutputDynamics* output_dynamics_ = nullptr;
  const ConstrainedDynamicsResult* constrained_dynamics_ = nullptr;
  std::optional<Eigen::Vector2d> cop_target_;
  std::array<OutputDynamics, 2> free_com_outputs_;  // by domain, without the SetCopTarget rows
  std::array<std::array<double, 2>, kJointCount> joint_range_;  // model range less the inset
  JointLimits joint_limits_;
  bool started_ = false;
  Domain last_domain_ = Domain::kDoubleSupport;
  Foot last_stance_ = Foot::kLeft;
  double last_domain_start_ = 0.0;
};

}  // namespace stonewalk
