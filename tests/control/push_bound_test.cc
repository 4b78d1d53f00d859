// The pendulum's push bound on fixed footholds (control/push_bound.h): with no CoP range,
// no window and fixed timing nothing is recoverable; with timing alone it is the closed
// form of the fastest steps' fixed point; it grows with the CoP limit and the window; and
// simulated with the pendulum's own exact solution (PropagateLip, with the push as a CoP
// shift), a push at the bound is recovered and one 1 % above it is not, whatever the CoP
// and timing do.
#include "control/push_bound.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace stonewalk {
namespace {

constexpr double kPi = 3.14159265358979323846;

PushBoundSettings Planner() {
  PushBoundSettings s;
  s.gait.single_support = 0.55;
  s.gait.double_support = 0.10;
  return s;
}

// The same on a straight course along x (no width, the tail too), so only x decides.
PushBoundSettings StraightPlanner() {
  PushBoundSettings s = Planner();
  s.gait.step_width = 0.0;
  return s;
}

// The straight course of StraightPlanner(): y stays at rest.
PushCase Straight(const PushBoundSettings& s, double elapsed, Eigen::Vector2d direction) {
  PushCase push;
  push.steps.assign(6, Eigen::Vector2d(s.gait.step_length, 0.0));
  push.elapsed = elapsed;
  push.direction = direction;
  return push;
}

TEST(PushBound, NothingIsRecoverableWithoutCopRangeWindowOrTimingFreedom) {
  PushBoundSettings s = Planner();
  s.gait.zmp_limit = {0.0, 0.0};
  s.window = 0.0;
  s.gait.double_support = 1e-6;  // the double support's hull has no time to act
  s.single_shortest = s.single_longest = s.gait.single_support;
  s.double_shortest = s.double_longest = s.gait.double_support;
  PushCase push;
  push.steps = NominalSteps(s.gait, {s.gait.step_length, -s.gait.step_width}, 6);
  for (int i = 0; i < 8; ++i) {
    push.direction = {std::cos(i * kPi / 4), std::sin(i * kPi / 4)};
    EXPECT_LT(MaxRecoverableImpulse(s, push).impulse, 1e-3) << "direction " << i;
  }
}

// Timing only (a = w = 0, T_d → 0): s' = e^{ωT}s − L, so the forward edge of the viable
// set is the fixed point of the fastest step, L/(e^{ωT−} − 1), and a push at the start of
// single support may take s_1 = e^{ωT−}s_nom − L + J·gain(T−) up to it.
TEST(PushBound, TimingAloneGivesTheFastestStepsFixedPoint) {
  PushBoundSettings s = Planner();
  s.gait.zmp_limit = {0.0, 0.0};
  s.gait.step_width = 0.0;
  s.window = 0.0;
  s.gait.double_support = 1e-6;
  s.double_shortest = s.double_longest = s.gait.double_support;
  s.tail_steps = 30;
  const double w = s.gait.omega(), L = s.gait.step_length;
  const double E = std::exp(w * s.single_shortest);
  const double hi = L / (E - 1.0);
  const PushCase push = Straight(s, 0.0, {1.0, 0.0});
  const double s_nom = NominalDcmOffset(s.gait, push.steps[0]).x();
  const double gain = PushDcmGain(s, push.duration, s.single_shortest + s.gait.double_support);
  const double expected = (hi - (E * s_nom - L)) / gain;
  const PushBound bound = MaxRecoverableImpulse(s, push);
  EXPECT_NEAR(bound.impulse, expected, 1e-4 * expected);
  EXPECT_EQ(bound.limiting_axis, 0);
  EXPECT_NEAR(bound.single_support, s.single_shortest, 1e-9);
  // Backwards the slowest step is the edge: s_1 down to L/(e^{ωT+} − 1).
  const double lo = L / (std::exp(w * s.single_longest) - 1.0);
  const double back_gain = PushDcmGain(s, push.duration, s.single_longest + 1e-6);
  const double back = (std::exp(w * s.single_longest) * s_nom - L - lo) / back_gain;
  EXPECT_NEAR(MaxRecoverableImpulse(s, Straight(s, 0.0, {-1.0, 0.0})).impulse, back, 1e-4 * back);
}

TEST(PushBound, GrowsWithTheCopLimitAndTheWindow) {
  for (double elapsed : {0.0, 0.2, 0.4}) {
    for (const Eigen::Vector2d& e : {Eigen::Vector2d(1, 0), Eigen::Vector2d(-1, 0)}) {
      double previous = -1.0;
      for (double a : {0.0, 0.02, 0.04, 0.08}) {
        PushBoundSettings s = StraightPlanner();
        s.gait.zmp_limit.x() = a;
        const double j = MaxRecoverableImpulse(s, Straight(s, elapsed, e)).impulse;
        EXPECT_GT(j, previous + 0.1) << "a = " << a << ", t_e = " << elapsed;
        previous = j;
      }
      previous = -1.0;
      for (double window : {0.0, 0.025, 0.05}) {
        PushBoundSettings s = StraightPlanner();
        s.window = window;
        const double j = MaxRecoverableImpulse(s, Straight(s, elapsed, e)).impulse;
        EXPECT_GT(j, previous + 0.1) << "w = " << window << ", t_e = " << elapsed;
        previous = j;
      }
    }
  }
}

// A straight course is symmetric about its axis: pushes to the left and right are bounded
// alike. With alternating feet they are not: toward the swing side the next foot's
// hull catches ξ, toward the stance side only the stance sole does.
TEST(PushBound, SidewaysBoundsFollowTheFootholds) {
  const PushBoundSettings straight = StraightPlanner();
  const double left = MaxRecoverableImpulse(straight, Straight(straight, 0.1, {0, 1})).impulse;
  const double right = MaxRecoverableImpulse(straight, Straight(straight, 0.1, {0, -1})).impulse;
  EXPECT_GT(left, 1.0);
  EXPECT_NEAR(left, right, 1e-6 * left);
  const PushBoundSettings s = Planner();
  PushCase push;
  push.steps = NominalSteps(s.gait, {s.gait.step_length, s.gait.step_width}, 6);
  ASSERT_LT(push.steps[0].y(), 0.0);  // stance left, stepping to the right
  push.direction = {0, -1};
  const double toward_swing = MaxRecoverableImpulse(s, push).impulse;
  push.direction = {0, 1};
  const double toward_stance = MaxRecoverableImpulse(s, push).impulse;
  EXPECT_GT(toward_swing, toward_stance);
}

// The pendulum simulated with its exact solution; a push F along x is the CoP shifted by
// −F/(mω²) (ξ̇ = ω(ξ − z) + F/(mω)). Each step holds the CoP at its forward bound (the
// most braking choice, 1. in the header) and picks, among `grid` single- and
// double-support durations, the one leaving ξ least far ahead; no CoP or timing could
// leave it further back. Returns ξ − P_K at the end, over the last foothold.
double MostBrakingRun(const PushBoundSettings& s, const PushCase& push, double impulse, int grid,
                      double step0_single = -1.0, double step0_double = -1.0) {
  const LipGait& g = s.gait;
  const double w = g.omega(), a = g.zmp_limit.x(), aw = a + s.window;
  const double shift = -impulse / push.duration / (s.mass * w * w);
  std::vector<Eigen::Vector2d> steps = push.steps;
  for (const auto& t : NominalSteps(g, steps.back(), s.tail_steps)) steps.push_back(t);
  const auto dcm = [&](const ComState& c) { return c.position.x() + c.velocity.x() / w; };
  const auto hold = [&](ComState c, double z, double t) {
    return PropagateLip(g, c, {z, 0.0}, Eigen::Vector2d::Zero(), t);
  };
  // Step 0 from the nominal ξ at the push (the CoM at rest at ξ: only ξ matters).
  ComState start;
  start.position.x() = NominalDcmOffset(g, steps[0]).x() * std::exp(w * push.elapsed);
  double best = 1e9;
  for (int i = 0; i < grid; ++i) {
    for (int j = 0; j < grid; ++j) {
      double T = s.single_shortest + (s.single_longest - s.single_shortest) * i / (grid - 1);
      double Td = s.double_shortest + (s.double_longest - s.double_shortest) * j / (grid - 1);
      if (step0_single > 0) T = step0_single, Td = step0_double;
      const double rest = T - push.elapsed;
      if (rest < 0 || rest + Td < push.duration) continue;
      ComState c = start;
      const double z_ss = a, z_ds = steps[0].x() + aw;
      // The push: d seconds from the start, through single and double support.
      const double in_ss = std::min(push.duration, rest);
      c = hold(c, z_ss + shift, in_ss);
      c = hold(c, z_ss, rest - in_ss);
      const double in_ds = push.duration - in_ss;
      c = hold(c, z_ds + shift, in_ds);
      c = hold(c, z_ds, Td - in_ds);
      best = std::min(best, dcm(c) - steps[0].x());
    }
  }
  double s_k = best;
  for (size_t k = 1; k < steps.size(); ++k) {
    double next = 1e9;
    for (int i = 0; i < grid; ++i) {
      for (int j = 0; j < grid; ++j) {
        const double T =
            s.single_shortest + (s.single_longest - s.single_shortest) * i / (grid - 1);
        const double Td =
            s.double_shortest + (s.double_longest - s.double_shortest) * j / (grid - 1);
        ComState c;
        c.position.x() = s_k;
        c = hold(hold(c, aw, T), steps[k].x() + aw, Td);
        next = std::min(next, dcm(c) - steps[k].x());
      }
    }
    s_k = next;
  }
  return s_k;
}

TEST(PushBound, PendulumRecoversAtTheBoundAndNotOnePercentAbove) {
  const PushBoundSettings s = StraightPlanner();
  for (double elapsed : {0.0, 0.14, 0.28, 0.41}) {
    const PushCase push = Straight(s, elapsed, {1.0, 0.0});
    const PushBound bound = MaxRecoverableImpulse(s, push);
    ASSERT_GT(bound.impulse, 1.0);
    ASSERT_EQ(bound.limiting_axis, 0);
    const double capture = s.gait.zmp_limit.x() + s.window;  // stop over the last sole
    // At the bound, with its own timing for step 0: ξ ends on the capture region's edge.
    const double at =
        MostBrakingRun(s, push, bound.impulse, 2, bound.single_support, bound.double_support);
    EXPECT_LE(at, capture + 1e-5) << "t_e = " << elapsed;
    // 1 % more: the most braking CoP and the best of 41 × 41 timings per step still end
    // with ξ ahead of every CoP the last sole allows (the pendulum falls forward).
    EXPECT_GT(MostBrakingRun(s, push, 1.01 * bound.impulse, 41), capture + 0.01)
        << "t_e = " << elapsed;
    EXPECT_LT(MostBrakingRun(s, push, 0.99 * bound.impulse, 2, bound.single_support,
                             bound.double_support),
              capture)
        << "t_e = " << elapsed;
  }
}

}  // namespace
}  // namespace stonewalk
