#include "control/care.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

namespace stonewalk {
namespace {

using ComplexMatrix = Eigen::MatrixXcd;

// Swaps the adjacent diagonal entries k, k+1 of the upper-triangular T = Uᴴ H U,
// keeping T triangular and U unitary.
void SwapAdjacent(ComplexMatrix& T, ComplexMatrix& U, Eigen::Index k) {
  const std::complex<double> a = T(k, k);
  const std::complex<double> b = T(k + 1, k + 1);
  // (T(k,k+1), b − a) is the eigenvector of the 2×2 block for eigenvalue b; the
  // rotation whose first column is along it moves b to position k.
  Eigen::JacobiRotation<std::complex<double>> rotation;
  rotation.makeGivens(T(k, k + 1), b - a);
  T.applyOnTheLeft(k, k + 1, rotation.adjoint());
  T.applyOnTheRight(k, k + 1, rotation);
  U.applyOnTheRight(k, k + 1, rotation);
  T(k + 1, k) = 0.0;
  T(k, k) = b;
  T(k + 1, k + 1) = a;
}

void CheckSizes(const Eigen::MatrixXd& F, const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q,
                const Eigen::MatrixXd& R) {
  const Eigen::Index n = F.rows();
  const Eigen::Index m = G.cols();
  if (n == 0 || F.cols() != n || G.rows() != n || m == 0 || Q.rows() != n || Q.cols() != n ||
      R.rows() != m || R.cols() != m) {
    throw std::invalid_argument("SolveCare: inconsistent sizes of F, G, Q, R");
  }
  if (!F.allFinite() || !G.allFinite() || !Q.allFinite() || !R.allFinite()) {
    throw std::invalid_argument("SolveCare: non-finite input");
  }
}

}  // namespace

Eigen::MatrixXd CareResidual(const Eigen::MatrixXd& F, const Eigen::MatrixXd& G,
                             const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                             const Eigen::MatrixXd& P) {
  const Eigen::MatrixXd gain = R.llt().solve(G.transpose() * P);  // R⁻¹GᵀP
  return F.transpose() * P + P * F - P * G * gain + Q;
}

Eigen::MatrixXd SolveCare(const Eigen::MatrixXd& F, const Eigen::MatrixXd& G,
                          const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  CheckSizes(F, G, Q, R);
  const Eigen::Index n = F.rows();
  Eigen::LLT<Eigen::MatrixXd> r_factor(0.5 * (R + R.transpose()));
  if (r_factor.info() != Eigen::Success) {
    throw std::invalid_argument("SolveCare: R is not positive definite");
  }
  const Eigen::MatrixXd S = G * r_factor.solve(G.transpose());  // G R⁻¹ Gᵀ

  // Hamiltonian matrix; its eigenvalues are symmetric about the imaginary axis.
  Eigen::MatrixXd hamiltonian(2 * n, 2 * n);
  hamiltonian << F, -S, -0.5 * (Q + Q.transpose()), -F.transpose();

  Eigen::ComplexSchur<ComplexMatrix> schur(hamiltonian.cast<std::complex<double>>());
  if (schur.info() != Eigen::Success) throw std::runtime_error("SolveCare: Schur form failed");
  ComplexMatrix T = schur.matrixT();
  ComplexMatrix U = schur.matrixU();

  // No eigenvalue may lie on the imaginary axis, else there is no stabilising P.
  const double axis_tolerance =
      1e3 * std::numeric_limits<double>::epsilon() * std::max(1.0, hamiltonian.norm());
  int num_stable = 0;
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    const double re = T(i, i).real();
    if (std::abs(re) <= axis_tolerance) {
      throw std::runtime_error("SolveCare: Hamiltonian eigenvalue on the imaginary axis");
    }
    if (re < 0.0) ++num_stable;
  }
  if (num_stable != n) throw std::runtime_error("SolveCare: stable subspace has wrong dimension");

  // Bubble each stable eigenvalue up to the next free leading position.
  Eigen::Index next = 0;
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    if (T(i, i).real() >= 0.0) continue;
    for (Eigen::Index k = i; k > next; --k) SwapAdjacent(T, U, k - 1);
    ++next;
  }

  // The stable invariant subspace is spanned by [U₁; U₂] = U(:, 0:n); P = U₂ U₁⁻¹.
  const ComplexMatrix U1 = U.topLeftCorner(n, n);
  const ComplexMatrix U2 = U.bottomLeftCorner(n, n);
  Eigen::PartialPivLU<ComplexMatrix> u1_factor(U1.transpose());
  if (!(u1_factor.rcond() > 1e3 * std::numeric_limits<double>::epsilon())) {
    throw std::runtime_error("SolveCare: (F, G) is not stabilisable");
  }
  const ComplexMatrix P_complex = u1_factor.solve(U2.transpose()).transpose();
  const double p_scale = std::max(1.0, P_complex.norm());
  if (P_complex.imag().norm() > 1e-6 * p_scale) {
    throw std::runtime_error("SolveCare: solution is not real");
  }
  Eigen::MatrixXd P = P_complex.real();
  P = 0.5 * (P + P.transpose()).eval();
  if (!P.allFinite()) throw std::runtime_error("SolveCare: non-finite solution");

  // Accept only a solution that satisfies eq. (6) to a relative accuracy.
  const double scale = Q.norm() + 2.0 * (F.transpose() * P).norm() + (P * S * P).norm();
  if (CareResidual(F, G, Q, R, P).norm() > 1e-8 * std::max(1.0, scale)) {
    throw std::runtime_error("SolveCare: residual check failed");
  }
  return P;
}

}  // namespace stonewalk
