// Constrained dynamics of the hybrid model (paper §II-B): with the feet in contact held
// by holonomic constraints, M q̈ + H = B u + Jᵀλ and J q̈ + J̇q̇ = 0 give the joint
// accelerations and the contact wrenches affine in the torques,
//   q̈ = a_q + B_q u,   λ = a_λ + B_λ u,
// which is what the CLF and ECBF rows of the QP (eqs. 9, 16) and its contact-wrench rows
// are built from. λ stacks one 6-vector per foot, [force; moment about the sole centre]
// in world coordinates, in the order of the Jacobian's rows. Pure Eigen; one solver per
// constraint count (6 in single support, 12 in double support) so nothing reallocates.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "core/robot_state.h"

namespace stonewalk {

// q̈ = qacc_offset + qacc_gain u and λ = force_offset + force_gain u.
struct ConstrainedDynamicsResult {
  Eigen::VectorXd qacc_offset;   // a_q, nv
  Eigen::MatrixXd qacc_gain;     // B_q, nv × nu
  Eigen::VectorXd force_offset;  // a_λ, nc
  Eigen::MatrixXd force_gain;    // B_λ, nc × nu
  bool ok = false;               // M positive definite and every entry finite
  int dropped_constraints = 0;   // Schur pivots treated as zero (redundant constraints)
};

class ConstrainedDynamics {
 public:
  // nv velocities, nu inputs, nc constraint rows; all workspaces are sized here.
  ConstrainedDynamics(int nv, int nu, int nc);

  // Solves the KKT system [M −Jᵀ; J 0][q̈; λ] = [B u − H; −J̇q̇] for the affine terms.
  // jacobian is nc × nv, jdot_qdot has nc rows.
  const ConstrainedDynamicsResult& Solve(const RobotDynamics& dynamics,
                                         const Eigen::Ref<const Eigen::MatrixXd>& jacobian,
                                         const Eigen::Ref<const Eigen::VectorXd>& jdot_qdot);
  // Single support: one flat foot (nc = 6).
  const ConstrainedDynamicsResult& Solve(const RobotDynamics& dynamics,
                                         const SoleKinematics& stance);
  // Double support: both flat feet (nc = 12), λ = [λ_first; λ_second].
  const ConstrainedDynamicsResult& Solve(const RobotDynamics& dynamics, const SoleKinematics& first,
                                         const SoleKinematics& second);

  const ConstrainedDynamicsResult& result() const { return result_; }
  int constraint_count() const { return static_cast<int>(schur_.rows()); }

  // Schur pivots below this fraction of the largest are treated as redundant.
  static constexpr double kRedundantPivotRatio = 1e-10;

 private:
  ConstrainedDynamicsResult result_;
  Eigen::LDLT<Eigen::MatrixXd> mass_factor_;   // M = Lᵀ D L
  Eigen::LDLT<Eigen::MatrixXd> schur_factor_;  // S = J M⁻¹ Jᵀ, symmetric pivoting
  Eigen::MatrixXd stacked_jacobian_;           // nc × nv, for the Sole overloads
  Eigen::VectorXd stacked_jdot_qdot_;          // nc
  Eigen::MatrixXd minv_jt_;                    // M⁻¹ Jᵀ, nv × nc
  Eigen::MatrixXd minv_b_;                     // M⁻¹ B, nv × nu
  Eigen::VectorXd minv_bias_;                  // M⁻¹ H, nv
  Eigen::MatrixXd schur_;                      // S, nc × nc
  Eigen::VectorXd schur_pivot_inverse_;        // 1/D of S's LDLT, 0 for dropped pivots

  // x ← S⁺ x with S's LDLT, dropping pivots of redundant constraint combinations.
  template <typename Derived>
  void ApplySchurInverse(Eigen::MatrixBase<Derived>& x) const;
};

}  // namespace stonewalk
