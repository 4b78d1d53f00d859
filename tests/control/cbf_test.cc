#include "control/cbf.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "control/step_barriers.h"

namespace stonewalk {
namespace {

// A point p ∈ R³ with p̈ = drift + input·u (u ∈ R⁴), starting at p0 with velocity v0:
// for constant u the path is p0 + v0 t + ½ p̈ t².
struct PointSystem {
  Eigen::Vector3d p0;
  Eigen::Vector3d v0;
  Eigen::Vector3d drift;
  Eigen::Matrix<double, 3, 4> input;

  Eigen::Vector3d Position(const Eigen::Vector4d& u, double t) const {
    return p0 + v0 * t + 0.5 * (drift + input * u) * t * t;
  }
};

// B = ḣ + βh and Ḃ by central differences of h(p(t)) (eqs. (15)–(16)).
struct BarrierRates {
  double barrier;
  double barrier_rate;
};

template <typename H>
BarrierRates FiniteDifferenceRates(const H& h, const PointSystem& system, const Eigen::Vector4d& u,
                                   double beta) {
  const double dt = 1e-4;
  double values[5];
  for (int k = -2; k <= 2; ++k) values[k + 2] = h(system.Position(u, k * dt));
  // Fourth-order central differences for ḣ and ḧ.
  const double h_dot = (values[0] - 8 * values[1] + 8 * values[3] - values[4]) / (12 * dt);
  const double h_ddot =
      (-values[0] + 16 * values[1] - 30 * values[2] + 16 * values[3] - values[4]) / (12 * dt * dt);
  return {h_dot + beta * values[2], h_ddot + beta * h_dot};
}

TEST(CbfTest, EcbfBarrierIsEquation15) {
  EXPECT_DOUBLE_EQ(EcbfBarrier(0.2, -1.5, 10.0), -1.5 + 10.0 * 0.2);
}

// The row a_u·u + a_γ·δγ ≤ b of eqs. (24)–(25) equals Ḃ + (γd − δγ)B ≥ 0 for every u and
// δγ, with Ḃ and B measured by finite differences along the motion that u produces.
TEST(CbfTest, EcbfRowIsLinearInInputAndMatchesFiniteDifference) {
  const StepBarriers barriers{StepWindow(), SwingStart()};
  std::mt19937 rng(21);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  EcbfParams params;
  params.beta = 15.0;
  params.gamma = 25.0;
  params.gamma_max = 40.0;
  double worst = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    PointSystem system;
    // Mid-swing positions in swing coordinates, swing-like velocities.
    system.p0 =
        Eigen::Vector3d(-0.2 + 0.5 * unit(rng), 0.2 + 0.05 * unit(rng), 0.02 + 0.08 * unit(rng));
    system.v0 = Eigen::Vector3d(1.5 * normal(rng), 0.3 * normal(rng), 0.5 * normal(rng));
    system.drift = 5.0 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    system.input = Eigen::Matrix<double, 3, 4>::NullaryExpr([&] { return 0.1 * normal(rng); });
    const StepBarrierValues values = barriers.Evaluate(system.p0);
    for (int i = 0; i < 4; ++i) {
      const EcbfInput input =
          PositionBarrierInput(values[i], system.v0, system.drift, system.input);
      const EcbfConstraint row = BuildEcbfConstraint(input, params);
      const auto h = [&](const Eigen::Vector3d& p) { return barriers.Evaluate(p)[i].value; };
      for (int sample = 0; sample < 3; ++sample) {
        const Eigen::Vector4d u = 20.0 * Eigen::Vector4d::NullaryExpr([&] { return normal(rng); });
        const double delta_gamma =
            row.gamma_slack_min + (row.gamma_slack_max - row.gamma_slack_min) * unit(rng);
        const BarrierRates rates = FiniteDifferenceRates(h, system, u, params.beta);
        const double condition =
            rates.barrier_rate + (params.gamma - delta_gamma) * rates.barrier;  // eq. (16)
        // b − a_u·u − a_γ·δγ ≥ 0 is the same condition.
        const double from_row = row.b - row.a_u.dot(u) - row.a_gamma * delta_gamma;
        const double scale =
            1.0 + std::abs(rates.barrier_rate) + params.gamma_max * std::abs(rates.barrier);
        EXPECT_NEAR(from_row, condition, 1e-6 * scale) << "barrier " << i + 1;
        EXPECT_NEAR(row.barrier, rates.barrier, 1e-7 * (1.0 + std::abs(rates.barrier)));
        worst = std::max(worst, std::abs(from_row - condition) / scale);
      }
    }
  }
  std::printf("worst ECBF row vs finite difference: %.3g (relative)\n", worst);
}

TEST(CbfTest, GammaSlackBoundsKeepGammaInRange) {
  EcbfParams params;
  params.gamma = 30.0;
  params.gamma_max = 50.0;
  EcbfInput input;
  input.h = 0.1;
  input.h_dot = -0.3;
  input.h_ddot_drift = 2.0;
  input.h_ddot_input = Eigen::RowVector2d(1.0, -2.0);
  const EcbfConstraint row = BuildEcbfConstraint(input, params);
  // γ = γd − δγ ∈ [0, γmax] (eqs. (22), (24)).
  EXPECT_DOUBLE_EQ(params.gamma - row.gamma_slack_max, 0.0);
  EXPECT_DOUBLE_EQ(params.gamma - row.gamma_slack_min, params.gamma_max);
  EXPECT_DOUBLE_EQ(row.a_gamma, row.barrier);
  EXPECT_EQ(row.a_u, -input.h_ddot_input);
  EXPECT_DOUBLE_EQ(row.b, 2.0 + params.beta * (-0.3) + params.gamma * row.barrier);
}

// Eq. (17): enforcing Ḃ + γB ≥ 0 on ḧ = u keeps h ≥ 0 while a nominal input drives the
// state into the boundary; B decays no faster than B(0) e^{−γt} (eq. (21)).
TEST(CbfTest, EnforcedEcbfKeepsDoubleIntegratorSafe) {
  EcbfParams params;
  params.beta = 8.0;
  params.gamma = 12.0;
  const double dt = 1e-4;
  double h = 0.3;
  double h_dot = 0.0;
  const double barrier0 = EcbfBarrier(h, h_dot, params.beta);
  double min_h = h;
  double worst_decay = 0.0;
  int active_ticks = 0;
  for (int k = 0; k < 30000; ++k) {
    const double nominal = -40.0;  // pushes h below zero
    EcbfInput input;
    input.h = h;
    input.h_dot = h_dot;
    input.h_ddot_drift = 0.0;
    input.h_ddot_input = Eigen::RowVectorXd::Ones(1);
    const EcbfConstraint row = BuildEcbfConstraint(input, params);
    // Smallest change of the nominal input satisfying a_u u ≤ b at δγ = 0.
    double u = nominal;
    if (row.a_u(0) * u > row.b) {
      u = row.b / row.a_u(0);
      ++active_ticks;
    }
    // Exact integration of ḧ = u over one tick.
    h += h_dot * dt + 0.5 * u * dt * dt;
    h_dot += u * dt;
    min_h = std::min(min_h, h);
    const double t = (k + 1) * dt;
    worst_decay = std::max(
        worst_decay, barrier0 * std::exp(-params.gamma * t) - EcbfBarrier(h, h_dot, params.beta));
  }
  EXPECT_GT(active_ticks, 1000);
  EXPECT_GE(min_h, -1e-9 * barrier0);
  EXPECT_LT(h, 1e-3);  // it does reach the boundary
  // Zero-order hold of u within a tick costs O(dt) of B(0).
  EXPECT_LE(worst_decay, 1e-3 * barrier0);
}

TEST(CbfTest, RejectsBadParameters) {
  EcbfInput input;
  input.h_ddot_input = Eigen::RowVectorXd::Ones(2);
  EcbfParams params;
  params.beta = 0.0;
  EXPECT_THROW(BuildEcbfConstraint(input, params), std::invalid_argument);
  params = EcbfParams();
  params.gamma = -1.0;
  EXPECT_THROW(BuildEcbfConstraint(input, params), std::invalid_argument);
  params = EcbfParams();
  params.gamma_max = 0.5 * params.gamma;
  EXPECT_THROW(BuildEcbfConstraint(input, params), std::invalid_argument);
}

}  // namespace
}  // namespace stonewalk
