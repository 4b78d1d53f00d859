// The CLF–ECBF–QP of the paper (eqs. (9), (18), (24)) assembled from its parts, one
// solve per control tick. Decision x = [u (nu); δ; δγ]:
//   minimise  uᵀAᵀAu + 2(L²f)ᵀAu + ρ‖u‖² + p δ² + pγ δγ² (+ wrench terms in ds, below)
//   s.t.      L_G V·A u − δ ≤ −(λ/ε)V − L_F V − L_G V·L²f          (CLF, eq. (10))
//             L_G B_i u − B_i δγ ≥ −(L_F B_i + γd B_i), i = 1..4      (ECBF, eqs. (16), (25))
//             contact admissibility of every foot on the ground       (beyond the paper)
//             joint-limit barriers of the swing leg                   (beyond the paper)
//             −u_max ≤ u ≤ u_max,  γd − γmax ≤ δγ ≤ γd               (TS, γ ≥ 0)
// A, L²f and η come from OutputTracker (virtual_constraints.h), λ = a_λ + B_λ u from the
// constrained dynamics. ρ is a small regularisation: in double support there are more
// inputs than outputs and it picks the least-torque internal force distribution.
// The contact rows hold each sole's wrench, in the sole frame, to: normal force ≥ f_min,
// a friction pyramid, the centre of pressure inside a shrunken sole, a bounded yaw moment.
// With QpContacts::track_cop the cost also pulls the feet's centre of pressure to a
// target (the walking controller's divergent-component feedback, sim/walking_controller.h).
//
// Failure behaviour: if the QP is not solved to optimality, the command is the solution
// of a reduced QP with only the (always feasible, relaxed) CLF row and the torque bounds;
// if that fails too, the previous command is held. The command is always finite and
// within ±u_max. Solve does not allocate.
#pragma once

#include <Eigen/Core>
#include <array>

#include "control/cbf.h"
#include "control/clf.h"
#include "control/constrained_dynamics.h"
#include "control/contact_constraints.h"
#include "control/qp.h"
#include "control/step_barriers.h"
#include "control/virtual_constraints.h"

namespace stonewalk {

// Joint-limit barriers (beyond the paper). For a joint with range [lower, upper] and the
// nearer limit's h = q − lower or upper − q, ḧ = ±(a_q + B_q u)_j from the constrained
// dynamics, the row ḧ + (β + γ)ḣ + βγ·h ≥ 0 keeps h ≥ 0 (eq. (17) with fixed poles and no
// relaxation), so the QP gives up an output rather than drive a joint into its stop,
// where the model's limit impulse is something the dynamics do not predict.
struct JointLimitParams {
  double activation = 0.05;  // a joint's row acts once it is this near a limit [rad]
  double beta = 5.0;         // [1/s]
  double gamma = 5.0;        // [1/s]
};

// The joints whose limits the QP keeps, with their state.
struct JointLimitState {
  int dof = 0;  // index into q̇ (and the rows of a_q, B_q)
  double position = 0.0;
  double velocity = 0.0;
  double lower = 0.0;  // the range the barrier keeps [rad]
  double upper = 0.0;
};
constexpr int kJointLimitRows = 6;
struct JointLimits {
  int count = 0;  // ≤ kJointLimitRows
  std::array<JointLimitState, kJointLimitRows> joints;
};

struct ClfEcbfQpSettings {
  double epsilon = 0.1;                 // ε of eq. (7): output convergence rate about 1/ε [s]
  double clf_state_weight = 1.0;        // Q = clf_state_weight · I in the CARE (6)
  double clf_penalty = 1e4;             // p of eq. (9), on the CLF relaxation δ
  double gamma_penalty = 1e3;           // pγ of eq. (24), on δγ
  double torque_limit = 250.0;          // u_max [N·m] (docs/method.md §3)
  double torque_regularisation = 1e-4;  // ρ, per (N·m)²
  // Double support only, where u has directions that leave the outputs unchanged and only
  // redistribute the contact wrench between the feet: weights of each sole's moment
  // (sole frame) and tangential force in the cost. They centre the centres of pressure,
  // so the weight moves between the feet as normal force (docs/method.md §8: feet can tip).
  double sole_moment_weight = 1e-2;  // per (N·m)²
  double sole_shear_weight = 1e-3;   // per N²
  ContactLimits contact;
  EcbfParams ecbf;  // β, γd, γmax of eqs. (15), (24)
  JointLimitParams joint_limits;
  QpSettings solver{200, 1e-9, true};
};

// The swing sole centre relative to the stance sole centre in swing coordinates
// (step_barriers.h): p, ṗ and p̈ = p_ddot_drift + p_ddot_input·u, the stance sole being
// held still by its holonomic constraint.
struct SwingKinematics {
  SwingKinematics() = default;
  explicit SwingKinematics(int nu);

  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_dot = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_ddot_drift = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, Eigen::Dynamic> p_ddot_input;
};

// to_swing = SwingCoordinateMatrix(stance yaw, swing is left). No allocation.
void ComputeSwingKinematics(const SoleKinematics& stance, const SoleKinematics& swing,
                            const Eigen::Matrix3d& to_swing, const Eigen::VectorXd& qvel,
                            const ConstrainedDynamicsResult& dynamics, SwingKinematics* out);
// The same about a fixed origin (world) instead of the stance sole centre.
void ComputeSwingKinematics(const Eigen::Vector3d& origin, const SoleKinematics& swing,
                            const Eigen::Matrix3d& to_swing, const Eigen::VectorXd& qvel,
                            const ConstrainedDynamicsResult& dynamics, SwingKinematics* out);

// The feet on the ground, in the order of λ's 6-blocks.
struct QpContacts {
  int feet = 1;                                      // 1 (single support) or 2 (double support)
  std::array<Eigen::Matrix3d, 2> rotation;           // each sole's frame (columns: axes in world)
  std::array<double, 2> min_normal_force{0.0, 0.0};  // [N]
  std::array<Eigen::Vector3d, 2> position{Eigen::Vector3d::Zero(),
                                          Eigen::Vector3d::Zero()};  // sole centres (world) [m]
  // Optional: cop_weight times the squared x and y components (first sole's axes) of the
  // feet's net moment about the point `cop` (first sole's frame, from its centre),
  // pulling the centre of pressure of every foot on the ground to that point.
  bool track_cop = false;
  Eigen::Vector2d cop = Eigen::Vector2d::Zero();  // [m]
  double cop_weight = 0.0;                        // per (N·m)²
};

struct ClfEcbfQpResult {
  Eigen::VectorXd u;         // the command, nu, finite, within ±u_max
  double delta = 0.0;        // δ
  double delta_gamma = 0.0;  // δγ (0 without barriers)
  double V = 0.0;            // V_ε(η), eq. (7)
  std::array<double, 4> h;   // h1..h4, NaN without barriers
  std::array<double, 4> B;   // B1..B4 of eq. (15), NaN without barriers
  int barriers_active = 0;   // how many ECBF rows (16) hold with equality at the optimum
  QpStatus status = QpStatus::kInvalidInput;  // of the full QP
  bool fallback = false;                      // the command is the failure fallback (see above)
  // How far the solved QP's torques lay outside ±u_max before the clamp to them [N·m]: 0
  // up to round-off, as u_max bounds the QP; 0 when the previous command is held.
  double torque_excess = 0.0;
  int iterations = 0;
};

class ClfEcbfQp {
 public:
  // Solves the CAREs for both domains (throws what ResClf throws) and sizes everything.
  ClfEcbfQp(int nu, const ClfEcbfQpSettings& settings = ClfEcbfQpSettings());

  // β, γd, γmax of the ECBF rows (eqs. (15), (24)) from the next Solve on.
  void SetEcbfParams(const EcbfParams& ecbf) { settings_.ecbf = ecbf; }

  // barriers and swing are both null (no step barriers) or both set (single support).
  // λ's first 6·contacts.feet entries are the feet's wrenches; any further rows (other
  // constraints of the dynamics) get no contact rows. joint_limits: null for none.
  const ClfEcbfQpResult& Solve(Domain domain, const OutputDynamics& outputs,
                               const ConstrainedDynamicsResult& dynamics,
                               const QpContacts& contacts, const StepBarriers* barriers,
                               const SwingKinematics* swing,
                               const JointLimits* joint_limits = nullptr);

  const ResClf& clf(Domain domain) const { return clf_[static_cast<size_t>(domain)]; }
  const ClfEcbfQpResult& result() const { return result_; }
  // Rows of the full QP: 1 CLF, 11 per foot for two feet, 4 step barriers, the joint
  // limits.
  static constexpr int kContactRowsPerFoot = kContactRowCount;
  static constexpr int kInequalities = 1 + 2 * kContactRowsPerFoot + 4 + kJointLimitRows;

 private:
  // The first of the four ECBF rows, after the CLF row and the contact rows.
  static constexpr int kBarrierRow = 1 + 2 * kContactRowsPerFoot;

  // The cost of eqs. (9), (24) with the double-support wrench terms and, with
  // contacts.track_cop, the centre-of-pressure term.
  void SetCost(const OutputDynamics& outputs, const ConstrainedDynamicsResult& dynamics,
               const QpContacts& contacts);
  // Adds the QpContacts::track_cop cost.
  void AddCopCost(const QpContacts& contacts, const ConstrainedDynamicsResult& dynamics);
  // The CLF row (10) of the domain; returns V_ε(η).
  double SetClfRow(Domain domain, const OutputDynamics& outputs);
  // The ECBF rows (16), (25) and δγ's bounds, or inert rows without barriers; sets
  // result_.h and result_.B.
  void SetStepBarrierRows(const StepBarriers* barriers, const SwingKinematics* swing);
  // Solves the full QP (or, failing that, the fallback) and stores the command in result_.
  void SolveAndStoreCommand(double V, bool with_barriers);
  // Adds w‖cᵀλ_foot‖² to the cost for the sole-frame direction c (6, world coordinates).
  void AddWrenchCost(int foot, const Eigen::Matrix<double, 6, 1>& direction, double weight,
                     const ConstrainedDynamicsResult& dynamics);
  // wrench_row_ += cᵀB_λ of `foot`; returns cᵀa_λ of that foot.
  double AccumulateWrenchRow(int foot, const Eigen::Matrix<double, 6, 1>& direction,
                             const ConstrainedDynamicsResult& dynamics);
  // Adds w(wrench_row_·u + offset)² to the cost.
  void AddWrenchRowCost(double offset, double weight);
  void AddContactRows(int foot, const Eigen::Matrix3d& rotation, double min_normal_force,
                      const ConstrainedDynamicsResult& dynamics, int first_row);
  // The joint-limit rows from first_row on (inert for joints far from their limits).
  void AddJointLimitRows(const JointLimits* joint_limits, const ConstrainedDynamicsResult& dynamics,
                         int first_row);

  int nu_;
  ClfEcbfQpSettings settings_;
  std::array<ResClf, 2> clf_;
  QpSolver solver_;
  QpSolver fallback_solver_;
  QpProblem problem_;
  QpProblem fallback_problem_;
  ClfEcbfQpResult result_;
  std::array<Eigen::VectorXd, 2> p_eta_;     // P_ε η per domain
  std::array<Eigen::VectorXd, 2> f_eta_;     // F η per domain
  std::array<Eigen::RowVectorXd, 2> lie_g_;  // L_G V per domain
  Eigen::MatrixXd empty_input_;              // 3 × 0, see Solve
  Eigen::RowVectorXd wrench_row_;            // cᵀB_λ of AddWrenchCost, nu
  Eigen::RowVectorXd normal_row_;            // nᵀ B_λ of AddContactRows, nu
  ContactConstraint sole_contact_;           // the rows C w ≥ d of settings.contact
};

}  // namespace stonewalk
