// Rapidly exponentially stabilising control Lyapunov function (RES-CLF) of section III
// and the CLF terms it contributes to the QP of eqs. (9)–(10). The output state is
// η = (y1, y2, ẏ2) with n1 relative-degree-1 and n2 relative-degree-2 outputs; with
// the feedback-linearised input μ = A u + L²f its dynamics are η̇ = Fη + Gμ (eq. (5)).
// P solves the CARE (6) with R = I and V_ε(η) = ηᵀ I_ε P I_ε η (eq. (7)).
//
// Scaling I_ε = diag(I_{n1}, (1/ε) I_{n2}, I_{n2}): only the relative-degree-2
// positions are divided by ε. (The paper writes diag((1/ε) I, I) without saying
// where y1 goes; this choice makes ξ = I_ε η obey ξ̇ = (1/ε)(Fξ + G(εμ)) exactly,
// which is what the bound below needs.) With μ = −(1/ε) Gᵀ P_ε η,
//   V̇ = (1/ε) ξᵀ(FᵀP + PF − 2PGGᵀP)ξ = −(1/ε) ξᵀ(Q + PGGᵀP)ξ ≤ −(λ/ε) V_ε,
// with λ = λ_min(Q) / λ_max(P), the rate this struct reports as `rate`.
#pragma once

#include <Eigen/Core>

namespace stonewalk {

// The output dynamics matrices F, G of eq. (5) for n1 + 2·n2 states and n1 + n2 inputs.
Eigen::MatrixXd OutputDynamicsF(int n1, int n2);
Eigen::MatrixXd OutputDynamicsG(int n1, int n2);

// One CLF row of eq. (10), a·u ≤ b + δ (as a "≥" row for QpProblem: −a·u + δ ≥ −b).
struct ClfConstraint {
  Eigen::RowVectorXd a;  // A_CLF = L_G V_ε · A, one entry per input
  double b = 0.0;        // b_CLF = −(λ/ε)V_ε − L_F V_ε − L_G V_ε · L²f
};

// Cost ½uᵀH u + gᵀu of eq. (9) without the δ term: equals
// uᵀAᵀAu + 2(L²f)ᵀAu + ½ regularisation ‖u‖².
struct ClfCost {
  Eigen::MatrixXd H;  // 2AᵀA + regularisation·I
  Eigen::VectorXd g;  // 2AᵀL²f
};

struct ResClf {
  // n1 ≥ 0, n2 ≥ 0 (n1 + n2 ≥ 1), epsilon > 0, Q (n1+2n2)² symmetric positive
  // definite. Throws std::invalid_argument on bad sizes or values and whatever
  // SolveCare throws.
  ResClf(int n1, int n2, double epsilon, const Eigen::MatrixXd& Q);

  int n1;
  int n2;
  double epsilon;
  Eigen::MatrixXd F;      // eq. (5)
  Eigen::MatrixXd G;      // eq. (5)
  Eigen::MatrixXd Q;      // CARE weight of eq. (6)
  Eigen::MatrixXd P;      // CARE solution of eq. (6), R = I
  Eigen::MatrixXd P_eps;  // I_ε P I_ε of eq. (7)
  double rate;            // λ = λ_min(Q)/λ_max(P): V̇ ≤ −(λ/ε)V is achievable

  int num_states() const { return n1 + 2 * n2; }
  int num_outputs() const { return n1 + n2; }

  double Value(const Eigen::VectorXd& eta) const;             // V_ε, eq. (7)
  double LieF(const Eigen::VectorXd& eta) const;              // L_F V_ε, eq. (8)
  Eigen::RowVectorXd LieG(const Eigen::VectorXd& eta) const;  // L_G V_ε, eq. (8)

  // μ = −(1/ε) Gᵀ P_ε η, which satisfies the CLF condition with `rate`.
  Eigen::VectorXd StabilisingMu(const Eigen::VectorXd& eta) const;
  // The smallest-norm μ with L_F V + L_G V μ ≤ −(rate/ε) V (closed form of the
  // one-row QP): zero when that already holds at μ = 0.
  Eigen::VectorXd MinNormMu(const Eigen::VectorXd& eta) const;

  // Eq. (10) for the decoupling matrix A (outputs × inputs) and drift L²f (outputs),
  // so that μ = A u + L²f.
  ClfConstraint Constraint(const Eigen::VectorXd& eta, const Eigen::MatrixXd& A,
                           const Eigen::VectorXd& drift) const;
};

// Eq. (9): H = 2AᵀA + regularisation·I, g = 2AᵀL²f.
ClfCost TrackingCost(const Eigen::MatrixXd& A, const Eigen::VectorXd& drift, double regularisation);

}  // namespace stonewalk
