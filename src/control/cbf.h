// Exponential control barrier functions (section IV-B/D) for position constraints
// h(q) ≥ 0 of relative degree 2. With ḧ = a + b·u affine in the input (from the
// constrained dynamics), B = ḣ + βh (eq. (15)) and the condition
// Ḃ + γB ≥ 0 (eq. (16)) is linear in u; with the time-varying γ = γd − δγ of
// eqs. (24)–(25) it is linear in (u, δγ) because B is known at the current state:
//   −b·u + B·δγ ≤ a + βḣ + γd·B.
// Enforcing it keeps B ≥ 0 and then h ≥ 0 ((d/dt + β)(d/dt + γ)h ≥ 0, eq. (17)).
// Each barrier contributes one such row; the controller stacks them.
#pragma once

#include <Eigen/Core>
#include <limits>

namespace stonewalk {

struct EcbfParams {
  double beta = 20.0;   // β of eq. (15), 1/s: pole of h in B = ḣ + βh
  double gamma = 20.0;  // γd of eq. (25), 1/s: desired pole of B
  // Largest γ = γd − δγ allowed (eq. (22)); infinity leaves δγ unbounded below.
  double gamma_max = std::numeric_limits<double>::infinity();
};

// h, ḣ and ḧ = h_ddot_drift + h_ddot_input·u at the current state.
struct EcbfInput {
  double h = 0.0;
  double h_dot = 0.0;
  double h_ddot_drift = 0.0;
  Eigen::RowVectorXd h_ddot_input;
};

// The row a_u·u + a_gamma·δγ ≤ b of eq. (24)–(25), plus δγ's bounds from γ ∈ [0, γmax].
// As a "≥" row for QpProblem: −a_u·u − a_gamma·δγ ≥ −b.
struct EcbfConstraint {
  Eigen::RowVectorXd a_u;        // A_CBF = −L_G B = −b
  double a_gamma = 0.0;          // B: coefficient of δγ
  double b = 0.0;                // L_F B + γd·B = a + βḣ + γd·B
  double barrier = 0.0;          // B = ḣ + βh, eq. (15)
  double gamma_slack_min = 0.0;  // δγ ≥ γd − γmax
  double gamma_slack_max = 0.0;  // δγ ≤ γd, i.e. γ ≥ 0
};

double EcbfBarrier(double h, double h_dot, double beta);  // eq. (15)

// Throws std::invalid_argument for β ≤ 0, γd ≤ 0 or γmax < γd.
EcbfConstraint BuildEcbfConstraint(const EcbfInput& input, const EcbfParams& params);

}  // namespace stonewalk
