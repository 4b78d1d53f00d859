// Plastic impact of the rigid model (paper §II-B; Hereid et al. T-RO 2018, eq. 8):
// at touchdown the velocities jump so that every sole in contact afterwards is at rest,
//   M (q̇⁺ − q̇⁻) = Jᵀ Λ,   J q̇⁺ = 0,
// with J the stacked sole Jacobians of the contacts after impact and Λ their impulses.
#pragma once

#include <Eigen/Core>

namespace stonewalk::gait {

struct ImpactResult {
  Eigen::VectorXd qvel_plus;  // q̇⁺ (MuJoCo velocity coordinates)
  Eigen::VectorXd impulse;    // Λ, one 6-vector [force; moment] per sole [N·s, N·m·s]
};

// Solves the impact equations; `jacobian` is nc × nv.
ImpactResult PlasticImpact(const Eigen::MatrixXd& mass, const Eigen::MatrixXd& jacobian,
                           const Eigen::VectorXd& qvel_minus);

}  // namespace stonewalk::gait
