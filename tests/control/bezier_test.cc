#include "control/bezier.h"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "control/virtual_constraints.h"
#include "core/allocation_counter.h"

namespace stonewalk {
namespace {

TEST(BezierTest, CubicMatchesHandComputedValues) {
  // α = (0, 1, 3, 2): b(s) = 3s(1−s)² + 9s²(1−s) + 2s³ = 3s + 3s² − 4s³.
  Bezier curve(Eigen::RowVector4d(0.0, 1.0, 3.0, 2.0));
  for (double s : {0.0, 0.25, 0.5, 0.8, 1.0}) {
    const BezierValue b = curve.Evaluate(s);
    EXPECT_NEAR(b.value[0], 3 * s + 3 * s * s - 4 * s * s * s, 1e-14);
    EXPECT_NEAR(b.first[0], 3 + 6 * s - 12 * s * s, 1e-13);
    EXPECT_NEAR(b.second[0], 6 - 24 * s, 1e-12);
  }
}

TEST(BezierTest, SeventhOrderMatchesHandComputedValues) {
  // α_k = k² (k = 0..7) at s = 1/2: every basis weight is C(7,k)/128, so
  // b = Σ C(7,k) k² / 128 = 7·8·2⁵ / 128 = 14 (Σ C(n,k)k² = n(n+1)2^(n−2)).
  Eigen::RowVectorXd alpha(8);
  for (int k = 0; k < 8; ++k) alpha[k] = k * k;
  // Second row: α_k = 1 for all k, so b ≡ 1 (partition of unity).
  Eigen::MatrixXd coefficients(2, 8);
  coefficients << alpha, Eigen::RowVectorXd::Ones(8);
  const BezierValue b = Bezier(coefficients).Evaluate(0.5);
  EXPECT_NEAR(b.value[0], 14.0, 1e-13);
  // Differences Δα_k = 2k+1: b′(½) = 7 Σ C(6,k)(2k+1)/64 = 7·(2·3 + 1) = 49.
  EXPECT_NEAR(b.first[0], 49.0, 1e-12);
  // Second differences are all 2: b″ = 7·6·2 = 84.
  EXPECT_NEAR(b.second[0], 84.0, 1e-11);
  EXPECT_NEAR(b.value[1], 1.0, 1e-14);
  EXPECT_NEAR(b.first[1], 0.0, 1e-13);
  EXPECT_NEAR(b.second[1], 0.0, 1e-12);
}

TEST(BezierTest, EndpointProperties) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-2.0, 2.0);
  for (int order : {1, 3, 7}) {
    Eigen::MatrixXd a(5, order + 1);
    for (int i = 0; i < a.size(); ++i) a(i) = uniform(rng);
    const Bezier curve(a);
    const BezierValue start = curve.Evaluate(0.0);
    const BezierValue end = curve.Evaluate(1.0);
    const double m = order;
    EXPECT_LT((start.value - a.col(0)).norm(), 1e-14);
    EXPECT_LT((end.value - a.col(order)).norm(), 1e-14);
    EXPECT_LT((start.first - m * (a.col(1) - a.col(0))).norm(), 1e-13);
    EXPECT_LT((end.first - m * (a.col(order) - a.col(order - 1))).norm(), 1e-13);
    if (order >= 2) {
      const Eigen::VectorXd second_start = m * (m - 1) * (a.col(2) - 2 * a.col(1) + a.col(0));
      EXPECT_LT((start.second - second_start).norm(), 1e-12);
    } else {
      EXPECT_EQ(start.second.norm(), 0.0);
    }
  }
}

TEST(BezierTest, DerivativesMatchCentralDifferences) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd a(14, 8);
  for (int i = 0; i < a.size(); ++i) a(i) = uniform(rng);
  const Bezier curve(a);
  const double step = 1e-5;
  for (double s : {0.05, 0.3, 0.5, 0.77, 0.95}) {
    const BezierValue b = curve.Evaluate(s);
    const BezierValue plus = curve.Evaluate(s + step);
    const BezierValue minus = curve.Evaluate(s - step);
    EXPECT_LT((b.first - (plus.value - minus.value) / (2 * step)).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_LT((b.second - (plus.first - minus.first) / (2 * step)).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST(BezierTest, InPlaceEvaluationMatches) {
  Eigen::MatrixXd a(3, 8);
  for (int i = 0; i < a.size(); ++i) a(i) = std::sin(1.0 + i);
  const Bezier curve(a);
  Eigen::VectorXd value(3), first(3), second(3);
  curve.Evaluate(0.4, value, first, second);
  const BezierValue b = curve.Evaluate(0.4);
  EXPECT_EQ((value - b.value).norm(), 0.0);
  EXPECT_EQ((first - b.first).norm(), 0.0);
  EXPECT_EQ((second - b.second).norm(), 0.0);
}

TEST(BezierTest, TailIsThePartOfTheCurveAfterTheSplit) {
  // The right part of a subdivision at s0, reparametrised: b_tail(u) = b(s0 + u (1 − s0)),
  // with its derivatives scaled by (1 − s0) and (1 − s0)² (chain rule).
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd alpha(3, 8);
  for (Eigen::Index i = 0; i < alpha.size(); ++i) alpha(i) = uniform(random);
  for (double s0 : {0.0, 0.013, 0.37, 0.9}) {
    Eigen::MatrixXd tail = alpha;
    BezierTail(s0, &tail);
    const Bezier whole(alpha), part(tail);
    for (double u : {0.0, 0.2, 0.5, 0.77, 1.0}) {
      const BezierValue a = whole.Evaluate(s0 + u * (1.0 - s0));
      const BezierValue b = part.Evaluate(u);
      for (int r = 0; r < 3; ++r) {
        EXPECT_NEAR(b.value[r], a.value[r], 1e-13) << "s0 " << s0 << " u " << u;
        EXPECT_NEAR(b.first[r], (1.0 - s0) * a.first[r], 1e-12);
        EXPECT_NEAR(b.second[r], (1.0 - s0) * (1.0 - s0) * a.second[r], 1e-11);
      }
    }
  }
  // A row of inline storage (the hip path's type) takes the same subdivision.
  BezierRow row = alpha.row(0);
  BezierTail(0.37, &row);
  Eigen::MatrixXd first = alpha.topRows(1);
  BezierTail(0.37, &first);
  for (int k = 0; k < 8; ++k) EXPECT_EQ(row(k), first(0, k));
}

TEST(BezierTest, SaturatePhaseClampsToUnitInterval) {
  EXPECT_EQ(SaturatePhase(-0.2), 0.0);
  EXPECT_EQ(SaturatePhase(0.35), 0.35);
  EXPECT_EQ(SaturatePhase(1.4), 1.0);
}

TEST(BezierTest, RejectsBadCoefficients) {
  EXPECT_THROW(Bezier(Eigen::MatrixXd(2, 1)), std::invalid_argument);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(1, 4);
  a(0, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Bezier{a}, std::invalid_argument);
}

TEST(BezierTest, SetCoefficientsReplacesInPlaceAndKeepsTheOldOnBadInput) {
  Eigen::MatrixXd a(3, 8), b(3, 8);
  for (int i = 0; i < a.size(); ++i) {
    a(i) = std::sin(1.0 + i);
    b(i) = std::cos(2.0 + i);
  }
  Bezier curve(a);
  const long before = HeapAllocations();
  curve.SetCoefficients(b);
  EXPECT_EQ(HeapAllocations() - before, 0);
  EXPECT_EQ(curve.coefficients(), b);
  Eigen::MatrixXd bad = a;
  bad(1, 4) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(curve.SetCoefficients(bad), std::invalid_argument);
  EXPECT_THROW(curve.SetCoefficients(Eigen::MatrixXd(3, 1)), std::invalid_argument);
  EXPECT_EQ(curve.coefficients(), b);
  curve.SetCoefficients(Eigen::MatrixXd::Ones(2, 4));  // another size is allowed
  EXPECT_EQ(curve.order(), 3);
}

TEST(BezierFitterTest, EqualsEigensLeastSquaresSolveBitForBitWithoutAllocating) {
  // The walking controller's fits: 12 samples at i/11, 10 and 15 rows.
  const int samples = 12, order = 7;
  Eigen::VectorXd s(samples);
  for (int i = 0; i < samples; ++i) s(i) = static_cast<double>(i) / (samples - 1);
  Eigen::MatrixXd basis(samples, order + 1);
  for (int i = 0; i < samples; ++i) {
    for (int k = 0; k <= order; ++k) {
      basis(i, k) = Bezier(Eigen::RowVectorXd::Unit(order + 1, k)).Evaluate(s(i)).value(0);
    }
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int rows : {10, 15}) {
    Eigen::MatrixXd values(rows, samples);
    for (int i = 0; i < values.size(); ++i) values(i) = uniform(rng);
    BezierFitter fitter(s, order, rows);
    Eigen::MatrixXd fit(rows, order + 1);
    const long before = HeapAllocations();
    fitter.Fit(values, &fit);
    EXPECT_EQ(HeapAllocations() - before, 0) << rows << " rows";
    EXPECT_EQ(fit, FitBezier(s, values, order));
    // FitBezier's earlier form: Eigen's solve on the factored basis (a unit Bézier's
    // value is its basis function exactly).
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(basis);
    const Eigen::MatrixXd direct = qr.solve(values.transpose()).transpose();
    EXPECT_EQ(fit, direct) << rows << " rows";
  }
  EXPECT_THROW(BezierFitter(s.head(5), order, 3), std::invalid_argument);
  EXPECT_THROW(BezierFitter(Eigen::VectorXd::Zero(samples), order, 3), std::invalid_argument);
  BezierFitter fitter(s, order, 3);
  Eigen::MatrixXd fit;
  EXPECT_THROW(fitter.Fit(Eigen::MatrixXd::Zero(4, samples), &fit), std::invalid_argument);
  Eigen::MatrixXd nan_values = Eigen::MatrixXd::Zero(3, samples);
  nan_values(2, 5) = std::nan("");
  EXPECT_THROW(fitter.Fit(nan_values, &fit), std::invalid_argument);
}

}  // namespace
}  // namespace stonewalk
