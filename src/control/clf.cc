#include "control/clf.h"

#include <Eigen/Eigenvalues>
#include <stdexcept>

#include "control/care.h"

namespace stonewalk {

Eigen::MatrixXd OutputDynamicsF(int n1, int n2) {
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(n1 + 2 * n2, n1 + 2 * n2);
  F.block(n1, n1 + n2, n2, n2).setIdentity();  // d/dt y2 = ẏ2
  return F;
}

Eigen::MatrixXd OutputDynamicsG(int n1, int n2) {
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n1 + 2 * n2, n1 + n2);
  G.topLeftCorner(n1, n1).setIdentity();      // ẏ1 = μ1
  G.bottomRightCorner(n2, n2).setIdentity();  // ÿ2 = μ2
  return G;
}

ResClf::ResClf(int n1_in, int n2_in, double epsilon_in, const Eigen::MatrixXd& Q_in)
    : n1(n1_in), n2(n2_in), epsilon(epsilon_in), Q(Q_in) {
  if (n1 < 0 || n2 < 0 || n1 + n2 < 1) throw std::invalid_argument("ResClf: bad output counts");
  if (!(epsilon > 0.0)) throw std::invalid_argument("ResClf: epsilon must be positive");
  const int n = num_states();
  if (Q.rows() != n || Q.cols() != n) throw std::invalid_argument("ResClf: Q has wrong size");
  Q = 0.5 * (Q + Q.transpose()).eval();
  const Eigen::VectorXd q_eigenvalues =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Q).eigenvalues();
  if (!(q_eigenvalues.minCoeff() > 0.0)) {
    throw std::invalid_argument("ResClf: Q must be positive definite");
  }
  F = OutputDynamicsF(n1, n2);
  G = OutputDynamicsG(n1, n2);
  P = SolveCare(F, G, Q, Eigen::MatrixXd::Identity(n1 + n2, n1 + n2));

  Eigen::VectorXd scaling = Eigen::VectorXd::Ones(n);
  scaling.segment(n1, n2).setConstant(1.0 / epsilon);  // I_ε
  P_eps = scaling.asDiagonal() * P * scaling.asDiagonal();

  const Eigen::VectorXd p_eigenvalues =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P).eigenvalues();
  rate = q_eigenvalues.minCoeff() / p_eigenvalues.maxCoeff();
}

double ResClf::Value(const Eigen::VectorXd& eta) const { return eta.dot(P_eps * eta); }

double ResClf::LieF(const Eigen::VectorXd& eta) const {
  return eta.dot((F.transpose() * P_eps + P_eps * F) * eta);
}

Eigen::RowVectorXd ResClf::LieG(const Eigen::VectorXd& eta) const {
  return 2.0 * eta.transpose() * P_eps * G;
}

Eigen::VectorXd ResClf::StabilisingMu(const Eigen::VectorXd& eta) const {
  return -(1.0 / epsilon) * G.transpose() * P_eps * eta;
}

Eigen::VectorXd ResClf::MinNormMu(const Eigen::VectorXd& eta) const {
  // ψ0 + ψ1 μ ≤ 0 with ψ0 = L_F V + (λ/ε)V, ψ1 = L_G V; μ* = −ψ0 ψ1ᵀ/‖ψ1‖² if ψ0 > 0.
  const double psi0 = LieF(eta) + (rate / epsilon) * Value(eta);
  const Eigen::RowVectorXd psi1 = LieG(eta);
  const double psi1_squared = psi1.squaredNorm();
  if (psi0 <= 0.0 || psi1_squared == 0.0) return Eigen::VectorXd::Zero(num_outputs());
  return -(psi0 / psi1_squared) * psi1.transpose();
}

ClfConstraint ResClf::Constraint(const Eigen::VectorXd& eta, const Eigen::MatrixXd& A,
                                 const Eigen::VectorXd& drift) const {
  if (A.rows() != num_outputs() || drift.size() != num_outputs() || eta.size() != num_states()) {
    throw std::invalid_argument("ResClf::Constraint: sizes do not match the outputs");
  }
  const Eigen::RowVectorXd lie_g = LieG(eta);
  ClfConstraint row;
  row.a = lie_g * A;
  row.b = -(rate / epsilon) * Value(eta) - LieF(eta) - lie_g.dot(drift);
  return row;
}

ClfCost TrackingCost(const Eigen::MatrixXd& A, const Eigen::VectorXd& drift,
                     double regularisation) {
  if (drift.size() != A.rows()) throw std::invalid_argument("TrackingCost: size mismatch");
  ClfCost cost;
  cost.H = 2.0 * A.transpose() * A;
  cost.H.diagonal().array() += regularisation;
  cost.g = 2.0 * A.transpose() * drift;
  return cost;
}

}  // namespace stonewalk
