#include "control/care.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <stdexcept>

#include "control/clf.h"

namespace stonewalk {
namespace {

double MinEigenvalue(const Eigen::MatrixXd& symmetric) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(symmetric).eigenvalues().minCoeff();
}

double MaxRealEigenvalue(const Eigen::MatrixXd& matrix) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(matrix).eigenvalues().real().maxCoeff();
}

TEST(CareTest, ScalarCaseMatchesClosedForm) {
  // 2aP − P²b²/r + q = 0  ⇒  P = r(a + √(a² + b²q/r))/b².
  for (double a : {-1.5, 0.0, 2.0}) {
    const double b = 0.7, q = 3.0, r = 0.5;
    const Eigen::MatrixXd P =
        SolveCare(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b),
                  Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, r));
    EXPECT_NEAR(P(0, 0), r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b), 1e-12);
  }
}

TEST(CareTest, DoubleIntegratorMatchesHandSolution) {
  // ẍ = u, Q = I, R = 1: P = [√3 1; 1 √3].
  Eigen::Matrix2d F;
  F << 0, 1, 0, 0;
  const Eigen::MatrixXd P =
      SolveCare(F, Eigen::Vector2d(0, 1), Eigen::Matrix2d::Identity(), Eigen::MatrixXd::Ones(1, 1));
  Eigen::Matrix2d expected;
  expected << std::sqrt(3.0), 1.0, 1.0, std::sqrt(3.0);
  EXPECT_LT((P - expected).cwiseAbs().maxCoeff(), 1e-12);
}

class CareOutputDynamicsTest : public ::testing::TestWithParam<int> {};

TEST_P(CareOutputDynamicsTest, CareResidualSmallAndPPositiveDefinite) {
  // Eq. (5) with one relative-degree-1 output and n2 relative-degree-2 outputs.
  const int n2 = GetParam();
  const Eigen::MatrixXd F = OutputDynamicsF(1, n2);
  const Eigen::MatrixXd G = OutputDynamicsG(1, n2);
  const int n = 1 + 2 * n2;
  // A Q that couples the states: diagonal weights plus a small dense part.
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) Q(i, i) = 1.0 + 0.5 * i;
  for (int i = 0; i + 1 < n; ++i) Q(i, i + 1) = Q(i + 1, i) = 0.2;
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(1 + n2, 1 + n2);
  const Eigen::MatrixXd P = SolveCare(F, G, Q, R);
  const double residual = CareResidual(F, G, Q, R, P).cwiseAbs().maxCoeff();
  RecordProperty("residual", std::to_string(residual));
  EXPECT_LT(residual, 1e-9);
  EXPECT_LT((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(MinEigenvalue(P), 0.0);
  // The LQR gain stabilises: F − G GᵀP is Hurwitz.
  EXPECT_LT(MaxRealEigenvalue(F - G * G.transpose() * P), -1e-3);
}

INSTANTIATE_TEST_SUITE_P(OutputCounts, CareOutputDynamicsTest, ::testing::Values(8, 9, 14));

TEST(CareTest, RandomStabilisableSystems) {
  std::mt19937 rng(2016);
  std::normal_distribution<double> normal(0.0, 1.0);
  double worst_residual = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 2 + trial % 7;
    const int m = 1 + trial % 3;
    Eigen::MatrixXd F(n, n), G(n, m), L(n, n), S(m, m);
    for (int i = 0; i < F.size(); ++i) F(i) = normal(rng);
    for (int i = 0; i < G.size(); ++i) G(i) = normal(rng);
    for (int i = 0; i < L.size(); ++i) L(i) = normal(rng);
    for (int i = 0; i < S.size(); ++i) S(i) = normal(rng);
    const Eigen::MatrixXd Q = L * L.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd R = S * S.transpose() + 0.5 * Eigen::MatrixXd::Identity(m, m);
    const Eigen::MatrixXd P = SolveCare(F, G, Q, R);
    const double scale = 1.0 + P.norm() * (F.norm() + P.norm() * G.squaredNorm());
    worst_residual = std::max(worst_residual, CareResidual(F, G, Q, R, P).norm() / scale);
    EXPECT_GT(MinEigenvalue(P), 0.0);
    EXPECT_LT(MaxRealEigenvalue(F - G * R.llt().solve(G.transpose() * P)), 0.0);
  }
  RecordProperty("worst_relative_residual", std::to_string(worst_residual));
  EXPECT_LT(worst_residual, 1e-12);
}

TEST(CareTest, StableUncontrollableModeIsAccepted) {
  // x1 uncontrollable but stable: solution decouples, P11 = q/(2·1) = 0.5.
  Eigen::Matrix2d F;
  F << -1, 0, 0, 2;
  const Eigen::MatrixXd P =
      SolveCare(F, Eigen::Vector2d(0, 1), Eigen::Matrix2d::Identity(), Eigen::MatrixXd::Ones(1, 1));
  EXPECT_NEAR(P(0, 0), 0.5, 1e-12);
  EXPECT_NEAR(P(0, 1), 0.0, 1e-12);
  EXPECT_NEAR(P(1, 1), 2.0 + std::sqrt(5.0), 1e-12);
}

TEST(CareTest, ThrowsWithoutStabilisingSolution) {
  // Unstable uncontrollable mode.
  Eigen::Matrix2d F;
  F << 1, 0, 0, 2;
  EXPECT_THROW(
      SolveCare(F, Eigen::Vector2d(0, 1), Eigen::Matrix2d::Identity(), Eigen::MatrixXd::Ones(1, 1)),
      std::runtime_error);
  // Uncontrollable, unobservable mode on the imaginary axis.
  EXPECT_THROW(SolveCare(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1),
                         Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1)),
               std::runtime_error);
}

TEST(CareTest, ThrowsOnBadInput) {
  const Eigen::MatrixXd I2 = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW(SolveCare(I2, Eigen::MatrixXd::Ones(3, 1), I2, Eigen::MatrixXd::Ones(1, 1)),
               std::invalid_argument);
  EXPECT_THROW(SolveCare(I2, Eigen::MatrixXd::Ones(2, 1), I2, -Eigen::MatrixXd::Ones(1, 1)),
               std::invalid_argument);
}

}  // namespace
}  // namespace stonewalk
