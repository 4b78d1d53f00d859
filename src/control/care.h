// Continuous algebraic Riccati equation FᵀP + PF − P G R⁻¹ Gᵀ P + Q = 0 (eq. (6)),
// whose stabilising solution P gives the RES-CLF of eq. (7). Solved with Laub's
// invariant-subspace method on the Hamiltonian matrix [F, −GR⁻¹Gᵀ; −Q, −Fᵀ]: its
// complex Schur form (Eigen's ComplexSchur) is reordered so that the n stable
// eigenvalues come first, and P = U₂ U₁⁻¹ from the first n Schur vectors. The complex
// form is used rather than the real one because reordering then only ever swaps
// adjacent 1×1 diagonal entries, each with one Givens rotation, which is exact in
// structure and has none of the ill-conditioned 2×2-block swap cases; the sign
// function iteration was not chosen because its accuracy degrades with the
// conditioning of the inverses it takes and it needs a scaling heuristic.
#pragma once

#include <Eigen/Core>

namespace stonewalk {

// Returns the symmetric stabilising solution P (n × n) for F n × n, G n × m, Q n × n
// symmetric positive semi-definite and R m × m symmetric positive definite. Throws
// std::invalid_argument on wrong sizes, non-finite data or R not positive definite,
// and std::runtime_error when no stabilising solution exists ((F, G) not
// stabilisable or (F, Q) with an unobservable mode on the imaginary axis) or the
// result fails its own residual check.
Eigen::MatrixXd SolveCare(const Eigen::MatrixXd& F, const Eigen::MatrixXd& G,
                          const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

// FᵀP + PF − P G R⁻¹ Gᵀ P + Q, the left side of eq. (6).
Eigen::MatrixXd CareResidual(const Eigen::MatrixXd& F, const Eigen::MatrixXd& G,
                             const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                             const Eigen::MatrixXd& P);

}  // namespace stonewalk
