#include "control/constrained_dynamics.h"

#include <stdexcept>

namespace stonewalk {

ConstrainedDynamics::ConstrainedDynamics(int nv, int nu, int nc)
    : mass_factor_(nv),
      schur_factor_(nc),
      stacked_jacobian_(Eigen::MatrixXd::Zero(nc, nv)),
      stacked_jdot_qdot_(Eigen::VectorXd::Zero(nc)),
      minv_jt_(nv, nc),
      minv_b_(nv, nu),
      minv_bias_(nv),
      schur_(nc, nc),
      schur_pivot_inverse_(nc) {
  result_.qacc_offset = Eigen::VectorXd::Zero(nv);
  result_.qacc_gain = Eigen::MatrixXd::Zero(nv, nu);
  result_.force_offset = Eigen::VectorXd::Zero(nc);
  result_.force_gain = Eigen::MatrixXd::Zero(nc, nu);
}

template <typename Derived>
void ConstrainedDynamics::ApplySchurInverse(Eigen::MatrixBase<Derived>& x) const {
  // S = Pᵀ L D Lᵀ P, so S⁺ x = Pᵀ L⁻ᵀ D⁺ L⁻¹ P x.
  x = schur_factor_.transpositionsP() * x;
  schur_factor_.matrixL().solveInPlace(x);
  x = schur_pivot_inverse_.asDiagonal() * x;
  schur_factor_.matrixU().solveInPlace(x);
  x = schur_factor_.transpositionsP().transpose() * x;
}

const ConstrainedDynamicsResult& ConstrainedDynamics::Solve(
    const RobotDynamics& dynamics, const Eigen::Ref<const Eigen::MatrixXd>& jacobian,
    const Eigen::Ref<const Eigen::VectorXd>& jdot_qdot) {
  const Eigen::Index nv = minv_jt_.rows();
  const Eigen::Index nc = schur_.rows();
  if (jacobian.rows() != nc || jacobian.cols() != nv || jdot_qdot.size() != nc ||
      dynamics.M.rows() != nv || dynamics.B.cols() != minv_b_.cols()) {
    throw std::invalid_argument("ConstrainedDynamics::Solve: size mismatch");
  }

  // M⁻¹ applied to Jᵀ, B and H with one factorisation.
  mass_factor_.compute(dynamics.M);
  minv_jt_ = jacobian.transpose();
  mass_factor_.solveInPlace(minv_jt_);
  minv_b_ = dynamics.B;
  mass_factor_.solveInPlace(minv_b_);
  minv_bias_ = dynamics.bias;
  mass_factor_.solveInPlace(minv_bias_);

  // Eliminating q̈ from J q̈ + J̇q̇ = 0 gives S λ = J M⁻¹ (H − B u) − J̇q̇, S = J M⁻¹ Jᵀ.
  schur_.noalias() = jacobian * minv_jt_;
  schur_factor_.compute(schur_);
  const auto pivots = schur_factor_.vectorD();
  const double largest_pivot = pivots.cwiseAbs().maxCoeff();
  result_.dropped_constraints = 0;
  for (Eigen::Index i = 0; i < nc; ++i) {
    if (pivots(i) > kRedundantPivotRatio * largest_pivot) {
      schur_pivot_inverse_(i) = 1.0 / pivots(i);
    } else {
      schur_pivot_inverse_(i) = 0.0;
      ++result_.dropped_constraints;
    }
  }
  result_.force_offset.noalias() = jacobian * minv_bias_;
  result_.force_offset -= jdot_qdot;
  ApplySchurInverse(result_.force_offset);
  result_.force_gain.noalias() = -jacobian * minv_b_;
  ApplySchurInverse(result_.force_gain);

  // q̈ = M⁻¹ (B u − H + Jᵀ λ).
  result_.qacc_offset.noalias() = minv_jt_ * result_.force_offset;
  result_.qacc_offset -= minv_bias_;
  result_.qacc_gain = minv_b_;
  result_.qacc_gain.noalias() += minv_jt_ * result_.force_gain;

  result_.ok = mass_factor_.info() == Eigen::Success && mass_factor_.isPositive() &&
               result_.qacc_offset.allFinite() && result_.qacc_gain.allFinite() &&
               result_.force_offset.allFinite() && result_.force_gain.allFinite();
  return result_;
}

const ConstrainedDynamicsResult& ConstrainedDynamics::Solve(const RobotDynamics& dynamics,
                                                            const SoleKinematics& stance) {
  return Solve(dynamics, stance.jacobian, stance.jdot_qdot);
}

const ConstrainedDynamicsResult& ConstrainedDynamics::Solve(const RobotDynamics& dynamics,
                                                            const SoleKinematics& first,
                                                            const SoleKinematics& second) {
  if (stacked_jacobian_.rows() != 12) {
    throw std::invalid_argument("ConstrainedDynamics: two feet need nc = 12");
  }
  stacked_jacobian_.topRows<6>() = first.jacobian;
  stacked_jacobian_.bottomRows<6>() = second.jacobian;
  stacked_jdot_qdot_.head<6>() = first.jdot_qdot;
  stacked_jdot_qdot_.tail<6>() = second.jdot_qdot;
  return Solve(dynamics, stacked_jacobian_, stacked_jdot_qdot_);
}

}  // namespace stonewalk
