#include "control/step_barriers.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "core/walking_terms.h"

namespace stonewalk {
namespace {

constexpr double kTolerance = 0.025;  // the ±2.5 cm window of eq. (37)

// A step of the paper's case 3 ranges (docs/method.md §1, widened to cover cases 1 and 2): the
// window around (ld, wd), lift-off at minus the previous step's length and its width.
struct RandomStep {
  StepWindow window;
  SwingStart start;
  double length;
  double width;
};

RandomStep MakeRandomStep(std::mt19937& rng) {
  std::uniform_real_distribution<double> length(0.22, 0.50);
  std::uniform_real_distribution<double> width(0.12, 0.33);
  RandomStep step;
  step.length = length(rng);
  step.width = width(rng);
  step.window = {step.length - kTolerance, step.length + kTolerance, step.width - kTolerance,
                 step.width + kTolerance};
  step.start = {-length(rng), width(rng)};
  return step;
}

double MinValue(const StepBarrierValues& values) {
  double m = values[0].value;
  for (const BarrierValue& v : values) m = std::min(m, v.value);
  return m;
}

TEST(StepBarrierTest, LengthBarriersAtTouchdownAreEquivalentToTheWindow) {
  // Eq. (30): at hf = 0 and lf > 0, h1 ≥ 0 and h2 ≥ 0 exactly when lmin ≤ lf ≤ lmax.
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int inside = 0;
  int outside = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const RandomStep step = MakeRandomStep(rng);
    const StepBarriers barriers(step.window, step.start);
    for (int k = 0; k < 200; ++k) {
      const double lf = 1e-3 + 0.8 * unit(rng);
      if (std::abs(lf - step.window.length_min) < 1e-9 ||
          std::abs(lf - step.window.length_max) < 1e-9) {
        continue;
      }
      const StepBarrierValues h = barriers.Evaluate(Eigen::Vector3d(lf, step.width, 0.0));
      const bool in_window = lf >= step.window.length_min && lf <= step.window.length_max;
      EXPECT_EQ(h[0].value >= 0.0 && h[1].value >= 0.0, in_window) << "lf " << lf;
      // Each barrier guards its own side.
      if (lf > step.window.length_max) {
        EXPECT_LT(h[0].value, 0.0);
      }
      if (lf < step.window.length_min) {
        EXPECT_LT(h[1].value, 0.0);
      }
      (in_window ? inside : outside) += 1;
    }
  }
  EXPECT_GT(inside, 2000);
  EXPECT_GT(outside, 2000);
}

TEST(StepBarrierTest, WidthBarriersAtTouchdownImplyTheWindow) {
  // Eq. (36): with lmin ≤ lf ≤ lmax at touchdown, h3 ≥ 0 gives wf ≤ wmax and h4 ≥ 0
  // gives wf ≥ wmin.
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const RandomStep step = MakeRandomStep(rng);
    const StepBarriers barriers(step.window, step.start);
    const StepWindow& w = step.window;
    for (int k = 0; k < 200; ++k) {
      const double lf = w.length_min + (w.length_max - w.length_min) * unit(rng);
      const double wf = w.width_min - 0.1 + (w.width_max - w.width_min + 0.2) * unit(rng);
      const StepBarrierValues h = barriers.Evaluate(Eigen::Vector3d(lf, wf, 0.0));
      if (h[2].value >= 0.0) {
        EXPECT_LE(wf, w.width_max);
      }
      if (h[3].value >= 0.0) {
        EXPECT_GE(wf, w.width_min);
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 40000);
}

double SmoothStep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

// A swing path from lift-off to (ls, ws, 0): smooth forward progress, lateral progress
// that leads it (done at 80 % of the swing, so a widening step clears O4 before the
// window), and a sine arch of height `apex`.
Eigen::Vector3d SwingPath(const SwingStart& start, double ls, double ws, double apex, double s) {
  return {start.length + (ls - start.length) * SmoothStep(s),
          start.width + (ws - start.width) * SmoothStep(s / 0.8), apex * std::sin(kPi * s)};
}

TEST(StepBarrierTest, PathsLandingInsideTheWindowKeepEveryBarrierNonNegative) {
  // Landing anywhere in the central part of the window (±1.25 cm around the stone
  // target; the circles' sag costs part of the outer band, see the header), a swing that
  // clears the O2 dome (apex 1.5–2.5 × its height R2 − d2) keeps h1..h4 ≥ 0 along the
  // whole path. Steps span the paper's cases, including 21 cm width changes.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 1.0;
  for (int trial = 0; trial < 500; ++trial) {
    const RandomStep step = MakeRandomStep(rng);
    const StepBarriers barriers(step.window, step.start);
    const Eigen::Vector3d lift_off(step.start.length, step.start.width, 0.0);
    EXPECT_GT(MinValue(barriers.Evaluate(lift_off)), 0.0) << "lift-off not safe, trial " << trial;
    const double ls = step.length + kTolerance * (unit(rng) - 0.5);
    const double ws = step.width + kTolerance * (unit(rng) - 0.5);
    const double dome = barriers.circle(1).radius + barriers.circle(1).center.y();
    const double apex = (1.5 + unit(rng)) * dome;
    for (int k = 0; k <= 1000; ++k) {
      const Eigen::Vector3d p = SwingPath(step.start, ls, ws, apex, k / 1000.0);
      const double h = MinValue(barriers.Evaluate(p));
      EXPECT_GE(h, 0.0) << "trial " << trial << " s " << k / 1000.0;
      worst = std::min(worst, h);
    }
  }
  std::printf("smallest h along the landing-inside paths: %.4g m\n", worst);
}

TEST(StepBarrierTest, PathsLandingOutsideTheWindowViolateABarrier) {
  // The converse of eq. (30) and (36): a touchdown point ahead of the stance foot but
  // outside [lmin, lmax] × [wmin, wmax] has some h < 0, so a path that stays safe cannot
  // land there.
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int outside = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const RandomStep step = MakeRandomStep(rng);
    const StepBarriers barriers(step.window, step.start);
    const StepWindow& w = step.window;
    for (int k = 0; k < 100; ++k) {
      const double ls = 0.01 + 0.7 * unit(rng);
      const double ws = w.width_min - 0.15 + (w.width_max - w.width_min + 0.3) * unit(rng);
      const bool in_window =
          ls >= w.length_min && ls <= w.length_max && ws >= w.width_min && ws <= w.width_max;
      if (in_window) continue;
      ++outside;
      EXPECT_LT(MinValue(barriers.Evaluate(Eigen::Vector3d(ls, ws, 0.0))), 0.0)
          << "(" << ls << ", " << ws << ") trial " << trial;
    }
  }
  EXPECT_GT(outside, 20000);
}

TEST(StepBarrierTest, CirclesFollowEquations29And35) {
  const StepWindow window;
  const SwingStart start;
  StepBarrierParams params;
  const StepBarriers barriers(window, start, params);
  const double l1 = params.length_circle_offset;
  const double d2 = params.length_dome_depth;
  // Eq. (29): O1 = (−l1, 0), R1 = l1 + lmax; O2 = (lmin/2, −d2), R2 = √(d2² + (lmin/2)²).
  EXPECT_DOUBLE_EQ(barriers.circle(0).center.x(), -l1);
  EXPECT_DOUBLE_EQ(barriers.circle(0).radius, l1 + window.length_max);
  EXPECT_DOUBLE_EQ(barriers.circle(1).center.y(), -d2);
  EXPECT_NEAR(barriers.circle(1).radius, std::hypot(d2, 0.5 * window.length_min), 1e-15);
  // Both pass through the window's ends on the ground.
  const StepBarrierValues at_max = barriers.Evaluate(Eigen::Vector3d(window.length_max, 0.23, 0.0));
  const StepBarrierValues at_min = barriers.Evaluate(Eigen::Vector3d(window.length_min, 0.23, 0.0));
  EXPECT_NEAR(at_max[0].value, 0.0, 1e-15);
  EXPECT_NEAR(at_min[1].value, 0.0, 1e-15);

  // Eq. (35) for a widening step whose tangent radius is below the cap: O3 is tangent to
  // wf = wmax at (lmin, wmax) and passes through the lift-off point (pushed out by the
  // margin), R3 = (l3² + (wmax − w0)²) / (2 (wmax − w0)) with l3 = lmin − l0.
  StepWindow wide = window;
  wide.width_min = 0.30;
  wide.width_max = 0.35;
  const SwingStart narrow_start{-0.366, 0.15};
  params.width_max_radius = 10.0;
  const StepBarriers widening(wide, narrow_start, params);
  const double l3 = wide.length_min - narrow_start.length;
  const double rise = wide.width_max - (narrow_start.width + params.start_margin);
  const double r3 = (l3 * l3 + rise * rise) / (2.0 * rise);
  EXPECT_NEAR(widening.circle(2).radius, r3, 1e-12);
  EXPECT_NEAR(widening.circle(2).center.x(), wide.length_min, 1e-12);
  EXPECT_NEAR(widening.circle(2).center.y(), wide.width_max - r3, 1e-12);
}

TEST(StepBarrierTest, WidthMinCircleShrinksToKeepTheLiftOffOutside) {
  // A short step that widens by 20 cm: with R4 = width_min_radius the lift-off point
  // would lie inside O4, so R4 shrinks until it is start_margin outside, and the arc
  // still crosses wf = wmin width_min_overhang beyond the window's ends.
  const StepWindow window{0.20, 0.25, 0.30, 0.35};
  const SwingStart start{-0.22, 0.12};
  const StepBarrierParams params;
  const StepBarriers barriers(window, start, params);
  const BarrierCircle& o4 = barriers.circle(3);
  EXPECT_LT(o4.radius, params.width_min_radius);
  const Eigen::Vector2d lift_off(start.length, start.width);
  EXPECT_NEAR((lift_off - o4.center).norm() - o4.radius, params.start_margin, 1e-12);
  const double end = window.length_max + params.width_min_overhang;
  EXPECT_NEAR((Eigen::Vector2d(end, window.width_min) - o4.center).norm(), o4.radius, 1e-12);
  // A nominal step keeps the configured radius.
  EXPECT_EQ(StepBarriers(StepWindow(), SwingStart()).circle(3).radius, params.width_min_radius);
}

TEST(StepBarrierTest, GradientAndHessianMatchFiniteDifferences) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double step = 1e-5;
  double worst_gradient = 0.0;
  double worst_hessian = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const RandomStep s = MakeRandomStep(rng);
    const StepBarriers barriers(s.window, s.start);
    const Eigen::Vector3d p(-0.3 + 0.8 * unit(rng), 0.1 + 0.25 * unit(rng), 0.15 * unit(rng));
    const StepBarrierValues h = barriers.Evaluate(p);
    for (int i = 0; i < 4; ++i) {
      for (int axis = 0; axis < 3; ++axis) {
        const Eigen::Vector3d e = step * Eigen::Vector3d::Unit(axis);
        const StepBarrierValues plus = barriers.Evaluate(p + e);
        const StepBarrierValues minus = barriers.Evaluate(p - e);
        const double gradient = (plus[i].value - minus[i].value) / (2 * step);
        const Eigen::Vector3d hessian_column = (plus[i].gradient - minus[i].gradient) / (2 * step);
        worst_gradient = std::max(worst_gradient, std::abs(gradient - h[i].gradient[axis]));
        worst_hessian = std::max(worst_hessian,
                                 (hessian_column - h[i].hessian.col(axis)).cwiseAbs().maxCoeff() /
                                     std::max(1.0, h[i].hessian.cwiseAbs().maxCoeff()));
      }
      EXPECT_LT((h[i].hessian - h[i].hessian.transpose()).cwiseAbs().maxCoeff(), 1e-14);
    }
  }
  EXPECT_LT(worst_gradient, 1e-8);
  EXPECT_LT(worst_hessian, 1e-6);
}

TEST(StepBarrierTest, SwingCoordinatesMirrorTheRightFoot) {
  const double yaw = 0.3;
  const Eigen::Vector3d forward(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d left(-std::sin(yaw), std::cos(yaw), 0.0);
  const Eigen::Vector3d offset = 0.36 * forward + 0.23 * left + 0.05 * Eigen::Vector3d::UnitZ();
  // A left swing foot 0.23 m to the stance foot's left, and a right one 0.23 m to its
  // right, both have wf = +0.23.
  const Eigen::Vector3d left_swing = SwingCoordinateMatrix(yaw, true) * offset;
  const Eigen::Vector3d right_swing =
      SwingCoordinateMatrix(yaw, false) *
      (0.36 * forward - 0.23 * left + 0.05 * Eigen::Vector3d::UnitZ());
  EXPECT_LT((left_swing - Eigen::Vector3d(0.36, 0.23, 0.05)).norm(), 1e-15);
  EXPECT_LT((right_swing - Eigen::Vector3d(0.36, 0.23, 0.05)).norm(), 1e-15);
  EXPECT_NEAR(std::abs(SwingCoordinateMatrix(yaw, true).determinant()), 1.0, 1e-15);
}

TEST(StepBarrierTest, PositionBarrierInputIsTheChainRule) {
  BarrierValue h;
  h.value = 0.1;
  h.gradient = Eigen::Vector3d(1.0, -2.0, 0.5);
  h.hessian << 2, 1, 0, 1, 3, 0, 0, 0, 1;
  const Eigen::Vector3d p_dot(0.5, 0.1, -0.2);
  const Eigen::Vector3d p_ddot_drift(1.0, 0.0, -9.81);
  Eigen::MatrixXd p_ddot_input(3, 2);
  p_ddot_input << 1, 0, 0, 1, 1, 1;
  const EcbfInput input = PositionBarrierInput(h, p_dot, p_ddot_drift, p_ddot_input);
  EXPECT_DOUBLE_EQ(input.h_dot, 0.5 - 0.2 - 0.1);
  // ∇h·p̈_drift + ṗᵀ∇²h ṗ = (1 − 4.905) + (0.55 + 0.08 + 0.04) = −3.235.
  EXPECT_NEAR(input.h_ddot_drift, -3.235, 1e-14);
  EXPECT_NEAR(input.h_ddot_input(0), 1.5, 1e-15);
  EXPECT_NEAR(input.h_ddot_input(1), -1.5, 1e-15);
  EXPECT_THROW(PositionBarrierInput(h, p_dot, p_ddot_drift, Eigen::MatrixXd::Zero(2, 2)),
               std::invalid_argument);
}

TEST(StepBarrierTest, RejectsBadWindowsAndParameters) {
  const SwingStart start;
  StepWindow empty;
  empty.length_max = empty.length_min;
  EXPECT_THROW(StepBarriers(empty, start), std::invalid_argument);
  StepWindow backward;
  backward.length_min = -0.1;
  EXPECT_THROW(StepBarriers(backward, start), std::invalid_argument);
  EXPECT_THROW(StepBarriers(StepWindow(), SwingStart{0.5, 0.2}), std::invalid_argument);
  StepBarrierParams params;
  params.length_dome_depth = 0.0;
  EXPECT_THROW(StepBarriers(StepWindow(), start, params), std::invalid_argument);
}

}  // namespace
}  // namespace stonewalk
