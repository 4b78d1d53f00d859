#include "gait/collocation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace stonewalk::gait {
namespace {

// Defects of one interval of the trajectory q_i(t) = f(t + i) sampled at t0, t0 + h/2, t0 + h.
template <typename F, typename DF, typename DDF>
Eigen::VectorXd Defects(double t0, double h, F f, DF df, DDF ddf) {
  const int n = 3;
  auto sample = [&](double t, auto fn) {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = fn(t + i);
    return v;
  };
  Eigen::VectorXd out(4 * n);
  const double tm = t0 + 0.5 * h, t1 = t0 + h;
  HermiteSimpsonDefects(h, sample(t0, f), sample(t0, df), sample(t0, ddf), sample(tm, f),
                        sample(tm, df), sample(tm, ddf), sample(t1, f), sample(t1, df),
                        sample(t1, ddf), out);
  return out;
}

TEST(Collocation, DefectsVanishOnCubics) {
  auto f = [](double t) { return 0.3 - 1.2 * t + 0.7 * t * t - 0.25 * t * t * t; };
  auto df = [](double t) { return -1.2 + 1.4 * t - 0.75 * t * t; };
  auto ddf = [](double t) { return 1.4 - 1.5 * t; };
  EXPECT_LT(Defects(0.2, 0.13, f, df, ddf).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(Collocation, DefectsShrinkAtFourthOrderOnASine) {
  auto f = [](double t) { return std::sin(3.0 * t); };
  auto df = [](double t) { return 3.0 * std::cos(3.0 * t); };
  auto ddf = [](double t) { return -9.0 * std::sin(3.0 * t); };
  const double coarse = Defects(0.1, 0.1, f, df, ddf).cwiseAbs().maxCoeff();
  const double fine = Defects(0.1, 0.05, f, df, ddf).cwiseAbs().maxCoeff();
  EXPECT_GT(coarse, 1e-9);
  // Local errors are O(h^4) (midpoint interpolation) or better: halving h gains ≥ 2^4 / 1.5.
  EXPECT_LT(fine, coarse / 10.0);
}

TEST(Collocation, AccelerationKinkSeesTheZigZagTheDefectsCannot) {
  // A cubic's q̈ is linear: no kink.
  auto f = [](double t) { return 0.3 - 1.2 * t + 0.7 * t * t - 0.25 * t * t * t; };
  auto df = [](double t) { return -1.2 + 1.4 * t - 0.75 * t * t; };
  auto ddf = [](double t) { return 1.4 - 1.5 * t; };
  const double t0 = 0.2, h = 0.13;
  Eigen::VectorXd kink(3);
  const auto at = [](double t, auto fn) { return Eigen::Vector3d(fn(t), fn(t + 1), fn(t + 2)); };
  AccelerationKink(at(t0, ddf), at(t0 + 0.5 * h, ddf), at(t0 + h, ddf), kink);
  EXPECT_LT(kink.cwiseAbs().maxCoeff(), 1e-14);

  // Adding (+A, −A/2, +A) to q̈ at the start, middle and end nodes leaves every defect as
  // it was, and the kink is −3A/2.
  const double a = 40.0;
  Eigen::VectorXd plain(12), zigzag(12);
  HermiteSimpsonDefects(h, at(t0, f), at(t0, df), at(t0, ddf), at(t0 + 0.5 * h, f),
                        at(t0 + 0.5 * h, df), at(t0 + 0.5 * h, ddf), at(t0 + h, f), at(t0 + h, df),
                        at(t0 + h, ddf), plain);
  const Eigen::Vector3d up = Eigen::Vector3d::Constant(a),
                        down = Eigen::Vector3d::Constant(-0.5 * a);
  HermiteSimpsonDefects(h, at(t0, f), at(t0, df), at(t0, ddf) + up, at(t0 + 0.5 * h, f),
                        at(t0 + 0.5 * h, df), at(t0 + 0.5 * h, ddf) + down, at(t0 + h, f),
                        at(t0 + h, df), at(t0 + h, ddf) + up, zigzag);
  EXPECT_LT((zigzag - plain).cwiseAbs().maxCoeff(), 1e-12);
  AccelerationKink(at(t0, ddf) + up, at(t0 + 0.5 * h, ddf) + down, at(t0 + h, ddf) + up, kink);
  EXPECT_NEAR(kink[1], -1.5 * a, 1e-12);
}

TEST(Collocation, SimpsonWeightsIntegratePolynomialsExactly) {
  const int intervals = 5;
  const double duration = 0.7, h = duration / intervals;
  double integral = 0.0, weights = 0.0;
  for (int k = 0; k <= 2 * intervals; ++k) {
    const double t = 0.5 * k * h, w = SimpsonWeight(k, intervals, h);
    integral += w * t * t * t;
    weights += w;
  }
  EXPECT_NEAR(weights, duration, 1e-14);
  EXPECT_NEAR(integral, std::pow(duration, 4) / 4.0, 1e-13);
}

}  // namespace
}  // namespace stonewalk::gait
