// Random QPs with the shape of the controller's CLF-ECBF-QP (ClfEcbfQp in
// src/control/clf_ecbf_qp.h; paper eqs. (10), (16), (24)), shared by the QP tests and
// the QP benchmark. Decision x = (u, δ, δγ): 15 torques, the CLF relaxation δ and the
// barrier-rate relaxation δγ. Cost ‖A u + L²f‖² + reg ‖u‖² + p δ² + p_γ δγ² with A
// rank-deficient (fewer outputs than torques). 27 rows as the controller orders them:
// one CLF row (relaxed by δ); 11 contact-admissibility rows per foot
// (contact_constraints.h) acting on a random affine wrench λ = a + B_λ u of a randomly
// oriented sole, the second foot's rows inert (0 ≥ −1) in single support; four barrier
// rows (relaxed by δγ), inert in double support. Bounds |u| ≤ 250, 0 ≤ δγ ≤ γd in
// single support (δγ free in double support), δ free; optionally equality rows on the
// torques. Every instance is feasible: the rows are tight or slack at a random point
// inside the bounds where each foot's wrench is admissible, sometimes on the edge of
// its cone; the unconstrained minimiser asks for torques beyond the limits, so many
// bounds are active.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "control/contact_constraints.h"
#include "control/qp.h"

namespace stonewalk::qp_instances {

constexpr int kTorques = 15;
constexpr int kVariables = kTorques + 2;
constexpr int kDelta = kTorques;
constexpr int kDeltaGamma = kTorques + 1;
constexpr int kClfRow = 0;
constexpr int kFirstContactRow = 1;
constexpr int kContactRows = 2 * kContactRowCount;
constexpr int kFirstBarrierRow = kFirstContactRow + kContactRows;
constexpr int kBarrierRows = 4;
constexpr int kInequalities = kFirstBarrierRow + kBarrierRows;
constexpr double kTorqueLimit = 250.0;

// The physical-looking quantities an instance is built from; Drift perturbs them
// slightly to imitate consecutive control ticks.
struct ControllerQpParameters {
  Eigen::MatrixXd output_gain;   // A = L_g L_f y, outputs × torques
  Eigen::VectorXd output_drift;  // L²f
  double regularisation = 0.0;
  double clf_weight = 0.0;     // p
  double gamma_weight = 0.0;   // p_γ
  double gamma_desired = 0.0;  // γd
  Eigen::MatrixXd rows;        // kInequalities × kVariables
  Eigen::VectorXd row_bounds;  // kInequalities
  Eigen::MatrixXd equality_rows;
  Eigen::VectorXd equality_values;
  bool double_support = false;  // second foot's contact rows live, barriers inert
};

inline double LogUniform(std::mt19937& rng, double low, double high) {
  std::uniform_real_distribution<double> exponent(std::log(low), std::log(high));
  return std::exp(exponent(rng));
}

inline ControllerQpParameters RandomParameters(std::mt19937& rng, int num_equalities) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ControllerQpParameters params;
  const int outputs = unit(rng) < 0.5 ? 9 : 14;  // ds or ss output count
  const double gain_scale = LogUniform(rng, 0.01, 0.3);
  params.output_gain =
      Eigen::MatrixXd::NullaryExpr(outputs, kTorques, [&] { return gain_scale * normal(rng); });
  // Torques the outputs "want", beyond the limits in many joints.
  const Eigen::VectorXd wanted_torque =
      Eigen::VectorXd::NullaryExpr(kTorques, [&] { return 300.0 * normal(rng); });
  params.output_drift = -params.output_gain * wanted_torque;
  params.regularisation = LogUniform(rng, 1e-4, 1e-2) * gain_scale * gain_scale;
  params.clf_weight = LogUniform(rng, 1e3, 1e7);
  params.gamma_weight = LogUniform(rng, 1e3, 1e6);
  params.gamma_desired = LogUniform(rng, 5.0, 50.0);

  // A point inside the bounds at which the rows are tight or slack.
  Eigen::VectorXd feasible(kVariables);
  for (int i = 0; i < kTorques; ++i) feasible(i) = kTorqueLimit * (1.6 * unit(rng) - 0.8);
  feasible(kDelta) = normal(rng);
  feasible(kDeltaGamma) = params.gamma_desired * unit(rng);

  params.rows = Eigen::MatrixXd::Zero(kInequalities, kVariables);
  params.row_bounds = Eigen::VectorXd::Constant(kInequalities, -1.0);  // inert rows 0 ≥ −1
  params.double_support = unit(rng) < 0.5;
  const auto slack = [&](double scale) {
    return unit(rng) < 0.4 ? 0.0 : std::abs(normal(rng)) * 10.0 * scale;
  };
  const double row_scale = LogUniform(rng, 0.01, 1.0);
  // CLF: −L_gV A u + δ ≥ L_fV + L_gV L²f + (λ/ε)V.
  for (int i = 0; i < kTorques; ++i) params.rows(kClfRow, i) = row_scale * normal(rng);
  params.rows(kClfRow, kDelta) = 1.0;
  params.row_bounds(kClfRow) = params.rows.row(kClfRow).dot(feasible) - slack(row_scale);

  // Contact rows C Rᵀ (a + B_λ u) ≥ d with the wrench at the feasible point admissible.
  const ContactConstraint contact = SoleFrameContactConstraint(ContactLimits());
  for (int foot = 0; foot < (params.double_support ? 2 : 1); ++foot) {
    const Eigen::Matrix3d rotation =
        Eigen::Quaterniond(1.0, 0.1 * normal(rng), 0.1 * normal(rng), normal(rng))
            .normalized()
            .toRotationMatrix();
    const Eigen::MatrixXd force_gain = Eigen::MatrixXd::NullaryExpr(
        6, kTorques, [&] { return LogUniform(rng, 0.1, 10.0) * normal(rng); });
    // An admissible sole wrench: normal force, CoP, tangential force and yaw moment at
    // random fractions of their limits, each fraction 1 (on the cone's edge) 20 % of the time.
    const auto fraction = [&] {
      return unit(rng) < 0.2 ? (unit(rng) < 0.5 ? -1.0 : 1.0) : 2.0 * unit(rng) - 1.0;
    };
    const ContactLimits limits;
    const double fz = 50.0 + 700.0 * unit(rng);
    Wrench sole_wrench;
    sole_wrench << limits.friction * fz * fraction(), limits.friction * fz * fraction(), fz,
        limits.cop_half_width * fz * fraction(), limits.cop_half_length * fz * fraction(),
        limits.yaw_moment_arm * fz * fraction();
    Wrench world_wrench;
    world_wrench << rotation * sole_wrench.head<3>(), rotation * sole_wrench.tail<3>();
    const Wrench offset = world_wrench - force_gain * feasible.head(kTorques);
    const ContactRows world_rows = WorldFrameContactRows(contact.rows, rotation);
    const int first = kFirstContactRow + foot * kContactRowCount;
    params.rows.block(first, 0, kContactRowCount, kTorques) = world_rows * force_gain;
    params.row_bounds.segment(first, kContactRowCount) = contact.bounds - world_rows * offset;
  }

  // Barriers, eq. (24): ∇h·p̈_u u − B δγ ≥ −(L_F B + γd B), only in single support.
  if (!params.double_support) {
    for (int k = 0; k < kBarrierRows; ++k) {
      const int row = kFirstBarrierRow + k;
      for (int i = 0; i < kTorques; ++i) params.rows(row, i) = row_scale * normal(rng);
      params.rows(row, kDeltaGamma) = -(0.2 * unit(rng) - 0.05);
      params.row_bounds(row) = params.rows.row(row).dot(feasible) - slack(row_scale);
    }
  }

  params.equality_rows = Eigen::MatrixXd::Zero(num_equalities, kVariables);
  for (int row = 0; row < num_equalities; ++row) {
    for (int i = 0; i < kTorques; ++i) params.equality_rows(row, i) = normal(rng);
  }
  params.equality_values = params.equality_rows * feasible;
  return params;
}

inline QpProblem BuildProblem(const ControllerQpParameters& params) {
  const double inf = std::numeric_limits<double>::infinity();
  QpProblem problem;
  const Eigen::MatrixXd& a = params.output_gain;
  problem.H = Eigen::MatrixXd::Zero(kVariables, kVariables);
  problem.H.topLeftCorner(kTorques, kTorques) =
      2.0 *
      (a.transpose() * a + params.regularisation * Eigen::MatrixXd::Identity(kTorques, kTorques));
  problem.H(kDelta, kDelta) = 2.0 * params.clf_weight;
  problem.H(kDeltaGamma, kDeltaGamma) = 2.0 * params.gamma_weight;
  problem.g = Eigen::VectorXd::Zero(kVariables);
  problem.g.head(kTorques) = 2.0 * a.transpose() * params.output_drift;
  problem.A_eq = params.equality_rows;
  problem.b_eq = params.equality_values;
  problem.A_in = params.rows;
  problem.b_in = params.row_bounds;
  problem.lb = Eigen::VectorXd::Constant(kVariables, -kTorqueLimit);
  problem.ub = Eigen::VectorXd::Constant(kVariables, kTorqueLimit);
  problem.lb(kDelta) = -inf;
  problem.ub(kDelta) = inf;
  problem.lb(kDeltaGamma) = params.double_support ? -inf : 0.0;
  problem.ub(kDeltaGamma) = params.double_support ? inf : params.gamma_desired;
  return problem;
}

// One control tick later: every quantity moves by a small relative amount.
inline void Drift(ControllerQpParameters& params, std::mt19937& rng, double relative) {
  std::normal_distribution<double> normal(0.0, relative);
  const auto jitter = [&](auto& m) {
    m = m.unaryExpr([&](double v) { return v * (1.0 + normal(rng)); });
  };
  jitter(params.output_gain);
  jitter(params.output_drift);
  jitter(params.rows);
  jitter(params.row_bounds);
}

// A mix of instances: every fourth one has two equality rows.
inline std::vector<QpProblem> RandomInstances(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<QpProblem> problems;
  problems.reserve(count);
  for (int k = 0; k < count; ++k) {
    problems.push_back(BuildProblem(RandomParameters(rng, k % 4 == 3 ? 2 : 0)));
  }
  return problems;
}

// Episodes of consecutive ticks (each a slight drift of the previous one), for
// measuring warm starts.
inline std::vector<QpProblem> TickSequences(int episodes, int ticks, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<QpProblem> problems;
  problems.reserve(episodes * ticks);
  for (int e = 0; e < episodes; ++e) {
    ControllerQpParameters params = RandomParameters(rng, 0);
    for (int t = 0; t < ticks; ++t) {
      problems.push_back(BuildProblem(params));
      Drift(params, rng, 1e-3);
    }
  }
  return problems;
}

}  // namespace stonewalk::qp_instances
