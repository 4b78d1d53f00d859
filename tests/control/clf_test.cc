#include "control/clf.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace stonewalk {
namespace {

Eigen::VectorXd RandomVector(int n, std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = normal(rng);
  return v;
}

// V̇ along η̇ = Fη + Gμ, computed from the definition, not from LieF/LieG.
double ValueRate(const ResClf& clf, const Eigen::VectorXd& eta, const Eigen::VectorXd& mu) {
  const Eigen::VectorXd eta_dot = clf.F * eta + clf.G * mu;
  return 2.0 * eta.dot(clf.P_eps * eta_dot);
}

TEST(ClfTest, StructureOfScaledLyapunovMatrix) {
  const int n1 = 1, n2 = 3;
  const double epsilon = 0.1;
  const ResClf clf(n1, n2, epsilon, Eigen::MatrixXd::Identity(7, 7));
  Eigen::VectorXd scaling = Eigen::VectorXd::Ones(7);
  scaling.segment(1, 3).setConstant(10.0);
  EXPECT_LT((clf.P_eps - scaling.asDiagonal() * clf.P * scaling.asDiagonal()).norm(), 1e-12);
  // λ = λmin(Q)/λmax(P) with Q = I.
  const double p_max =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(clf.P).eigenvalues().maxCoeff();
  EXPECT_NEAR(clf.rate, 1.0 / p_max, 1e-12);
  EXPECT_GT(clf.rate, 0.0);
}

class ClfRateTest : public ::testing::TestWithParam<int> {};

TEST_P(ClfRateTest, ClfStabilisingAndMinNormMuMeetTheRate) {
  const int n2 = GetParam();
  const int n = 1 + 2 * n2;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
  Q.diagonal().tail(n2).setConstant(0.5);
  for (double epsilon : {1.0, 0.2, 0.05}) {
    const ResClf clf(1, n2, epsilon, Q);
    std::mt19937 rng(n2 * 100 + static_cast<int>(epsilon * 100));
    double worst_margin = -1e300;
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::VectorXd eta = RandomVector(n, rng);
      const double v = clf.Value(eta);
      const double bound = -(clf.rate / epsilon) * v;
      const Eigen::VectorXd mu = clf.StabilisingMu(eta);
      // Eq. (8) against the definition of V̇.
      EXPECT_NEAR(clf.LieF(eta) + clf.LieG(eta).dot(mu), ValueRate(clf, eta, mu),
                  1e-9 * (1.0 + v / epsilon));
      const double vdot = ValueRate(clf, eta, mu);
      EXPECT_LE(vdot, bound + 1e-10 * v / epsilon);
      worst_margin = std::max(worst_margin, (vdot - bound) / (v / epsilon));
      // The min-norm μ meets the rate with equality or better, and is no longer.
      const Eigen::VectorXd mu_min = clf.MinNormMu(eta);
      EXPECT_LE(ValueRate(clf, eta, mu_min), bound + 1e-9 * v / epsilon);
      EXPECT_LE(mu_min.norm(), mu.norm() * (1.0 + 1e-12));
    }
    EXPECT_LE(worst_margin, 1e-10);
  }
}

INSTANTIATE_TEST_SUITE_P(OutputCounts, ClfRateTest, ::testing::Values(8, 14));

TEST(ClfTest, ClfMinNormClosedLoopDecaysAtTheRate) {
  // Integrating η̇ = Fη + G μ_min(η) (RK4) gives V(t) ≤ V(0) e^{−λt/ε}: the min-norm
  // control of eqs. (7)–(8) exponentially stabilises the outputs at rate λ/ε.
  const int n2 = 4;
  const int n = 1 + 2 * n2;
  const double epsilon = 0.1;
  const ResClf clf(1, n2, epsilon, Eigen::MatrixXd::Identity(n, n));
  std::mt19937 rng(31);
  const auto eta_dot = [&clf](const Eigen::VectorXd& eta) {
    return Eigen::VectorXd(clf.F * eta + clf.G * clf.MinNormMu(eta));
  };
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd eta = RandomVector(n, rng);
    const double v0 = clf.Value(eta);
    const double dt = 1e-4;
    double worst = 0.0;
    for (int k = 1; k <= 5000; ++k) {
      const Eigen::VectorXd k1 = eta_dot(eta);
      const Eigen::VectorXd k2 = eta_dot(eta + 0.5 * dt * k1);
      const Eigen::VectorXd k3 = eta_dot(eta + 0.5 * dt * k2);
      const Eigen::VectorXd k4 = eta_dot(eta + dt * k3);
      eta += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      const double bound = v0 * std::exp(-(clf.rate / epsilon) * k * dt);
      worst = std::max(worst, clf.Value(eta) / bound - 1.0);
    }
    EXPECT_LE(worst, 1e-6) << "trial " << trial;
  }
}

TEST(ClfTest, ClfRateIsTightForSomeState) {
  // The bound λ = λmin(Q)/λmax(P) is not loose by orders of magnitude: along the top
  // eigenvector of P (scaled back by I_ε⁻¹), V̇/V under μ = −GᵀP_εη/ε is at most
  // −λ/ε and within the factor 1 + λmax(PGGᵀP)/λmin(Q) of it.
  const ResClf clf(1, 2, 0.5, Eigen::MatrixXd::Identity(5, 5));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(clf.P);
  Eigen::VectorXd xi = eig.eigenvectors().col(4);
  Eigen::VectorXd eta = xi;
  eta.segment(1, 2) *= clf.epsilon;
  const double ratio = ValueRate(clf, eta, clf.StabilisingMu(eta)) / clf.Value(eta);
  const double pgp = (clf.P * clf.G * clf.G.transpose() * clf.P).norm();
  EXPECT_LE(ratio, -clf.rate / clf.epsilon);
  EXPECT_GE(ratio, -(clf.rate / clf.epsilon) * (1.0 + pgp));
}

TEST(ClfTest, ClfConstraintMatchesMuSpaceCondition) {
  const int n1 = 1, n2 = 8;
  const int outputs = n1 + n2, n = n1 + 2 * n2;
  const ResClf clf(n1, n2, 0.1, Eigen::MatrixXd::Identity(n, n));
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::MatrixXd A(outputs, outputs);
    for (int j = 0; j < outputs; ++j) A.col(j) = RandomVector(outputs, rng);
    A += 3.0 * Eigen::MatrixXd::Identity(outputs, outputs);  // invertible
    const Eigen::VectorXd drift = RandomVector(outputs, rng);
    const Eigen::VectorXd eta = RandomVector(n, rng);
    const Eigen::VectorXd mu = RandomVector(outputs, rng) * 5.0;
    const Eigen::VectorXd u = A.partialPivLu().solve(mu - drift);  // Au + L²f = μ
    const ClfConstraint row = clf.Constraint(eta, A, drift);
    // a·u − b equals L_F V + L_G V μ + (λ/ε)V, the μ-space CLF slack.
    const double mu_space =
        clf.LieF(eta) + clf.LieG(eta).dot(mu) + (clf.rate / clf.epsilon) * clf.Value(eta);
    const double scale = 1.0 + std::abs(mu_space);
    EXPECT_NEAR(row.a.dot(u) - row.b, mu_space, 1e-10 * scale);
    // The min-norm μ mapped to u satisfies the row with δ = 0.
    const Eigen::VectorXd u_min = A.partialPivLu().solve(clf.MinNormMu(eta) - drift);
    EXPECT_LE(row.a.dot(u_min), row.b + 1e-9 * scale);
  }
}

TEST(ClfTest, ClfTrackingCostEqualsSquaredMuNorm) {
  // uᵀAᵀAu + 2(L²f)ᵀAu = ‖Au + L²f‖² − ‖L²f‖² (text after eq. (8)).
  std::mt19937 rng(5);
  Eigen::MatrixXd A(4, 6);
  for (int j = 0; j < 6; ++j) A.col(j) = RandomVector(4, rng);
  const Eigen::VectorXd drift = RandomVector(4, rng);
  const Eigen::VectorXd u = RandomVector(6, rng);
  const double regularisation = 1e-3;
  const ClfCost cost = TrackingCost(A, drift, regularisation);
  const double quadratic = 0.5 * u.dot(cost.H * u) + cost.g.dot(u);
  const double expected =
      (A * u + drift).squaredNorm() - drift.squaredNorm() + 0.5 * regularisation * u.squaredNorm();
  EXPECT_NEAR(quadratic, expected, 1e-12 * (1.0 + std::abs(expected)));
  EXPECT_LT((cost.H - cost.H.transpose()).norm(), 1e-14);
}

TEST(ClfTest, ClfRejectsBadArguments) {
  EXPECT_THROW(ResClf(1, 2, 0.0, Eigen::MatrixXd::Identity(5, 5)), std::invalid_argument);
  EXPECT_THROW(ResClf(1, 2, 0.1, Eigen::MatrixXd::Identity(4, 4)), std::invalid_argument);
  EXPECT_THROW(ResClf(1, 2, 0.1, -Eigen::MatrixXd::Identity(5, 5)), std::invalid_argument);
  const ResClf clf(1, 2, 0.1, Eigen::MatrixXd::Identity(5, 5));
  EXPECT_THROW(clf.Constraint(Eigen::VectorXd::Zero(5), Eigen::MatrixXd::Identity(2, 3),
                              Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
}

}  // namespace
}  // namespace stonewalk
