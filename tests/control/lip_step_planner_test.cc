// The linear-inverted-pendulum step planner (control/lip_step_planner.h): the closed-form
// motion solves c̈ = ω²(c − z), the nominal divergent-component offsets make a periodic
// gait (also with the swing's bias), the planned ZMP offsets, step durations and
// initiation via point reach their goals, and the
// angular-momentum ZMP shift balances the moment about the centre of mass.
#include "control/lip_step_planner.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "control/bezier.h"
#include "core/allocation_counter.h"

namespace stonewalk {
namespace {

Eigen::Vector2d Dcm(const LipGait& gait, const ComState& s) {
  return s.position + s.velocity / gait.omega();
}

// ξ − f at the end of a step from `start` (relative to the stance sole at the origin):
// single support with the ZMP at u, then double support with the ZMP moving to f.
Eigen::Vector2d DcmAfterStep(const LipGait& gait, const ComState& start, const Eigen::Vector2d& u,
                             const Eigen::Vector2d& f) {
  const ComState ss = PropagateLip(gait, start, u, Eigen::Vector2d::Zero(), gait.single_support);
  const ComState ds = PropagateLip(gait, ss, u, (f - u) / gait.double_support, gait.double_support);
  return Dcm(gait, ds) - f;
}

TEST(LipStepPlanner, ClosedFormMotionSolvesThePendulumEquation) {
  const LipGait gait;
  const double w2 = gait.omega() * gait.omega();
  ComState start;
  start.position = {0.03, -0.05};
  start.velocity = {0.5, 0.2};
  const Eigen::Vector2d z0(0.01, 0.02), rate(0.3, -0.4);
  const double h = 1e-4;
  for (double t : {0.0, 0.1, 0.37}) {
    const ComState a = PropagateLip(gait, start, z0, rate, t - h);
    const ComState b = PropagateLip(gait, start, z0, rate, t);
    const ComState c = PropagateLip(gait, start, z0, rate, t + h);
    const Eigen::Vector2d acc = (a.position - 2 * b.position + c.position) / (h * h);
    EXPECT_LT((acc - w2 * (b.position - z0 - rate * t)).norm(), 1e-5) << t;
    EXPECT_LT(((c.position - a.position) / (2 * h) - b.velocity).norm(), 1e-7) << t;
  }
  const ComState zero = PropagateLip(gait, start, z0, rate, 0.0);
  EXPECT_LT((zero.position - start.position).norm(), 1e-15);
  EXPECT_LT((zero.velocity - start.velocity).norm(), 1e-15);
}

TEST(LipStepPlanner, NominalOffsetsMakeAPeriodicGait) {
  const LipGait gait;
  const Eigen::Vector2d f(gait.step_length, -gait.step_width);  // left stance, right foot next
  ComState start;
  start.velocity = {0.4, 0.1};
  start.position = NominalDcmOffset(gait, f) - start.velocity / gait.omega();
  const Eigen::Vector2d end = DcmAfterStep(gait, start, Eigen::Vector2d::Zero(), f);
  EXPECT_LT(
      (end - NominalDcmOffset(gait, Eigen::Vector2d(gait.step_length, gait.step_width))).norm(),
      1e-12);
  // The average speed of that gait is the step length over the step period.
  EXPECT_NEAR(gait.step_length / (gait.single_support + gait.double_support), 0.6, 1e-3);
}

TEST(LipStepPlanner, PlannedOffsetReachesTheNominalOffsetOfTheNextStep) {
  const LipGait gait;
  const Eigen::Vector2d f(0.40, 0.21);  // right stance, left foot next
  ComState start;                       // 1 cm and 0.4 cm off the state that needs no correction
  start.velocity = {0.62, 0.15};
  start.position =
      LiftoffDcmOffset(gait, f) + Eigen::Vector2d(0.01, -0.004) - start.velocity / gait.omega();
  const Eigen::Vector2d u = PlanZmpOffset(gait, start, f);
  ASSERT_GT(u.norm(), 1e-3);
  ASSERT_LT(std::abs(u.x()), gait.zmp_limit.x());
  ASSERT_LT(std::abs(u.y()), gait.zmp_limit.y());
  const Eigen::Vector2d next = NominalDcmOffset(gait, NominalNextStep(gait, f));
  EXPECT_LT((DcmAfterStep(gait, start, u, f) - next).norm(), 1e-12);
  // A bias b at the end of single support is cancelled: the same end with ξ_T moved by b.
  const Eigen::Vector2d b(0.02, -0.01);
  const Eigen::Vector2d ub = PlanZmpOffset(gait, start, f, b);
  const double Ed = std::exp(gait.omega() * gait.double_support);
  EXPECT_LT((DcmAfterStep(gait, start, ub, f) + Ed * b - next).norm(), 1e-12);
  // Far from the gait the offset saturates at the sole's bound.
  start.velocity = {3.0, -2.0};
  const Eigen::Vector2d saturated = PlanZmpOffset(gait, start, f);
  EXPECT_DOUBLE_EQ(std::abs(saturated.x()), gait.zmp_limit.x());
  EXPECT_DOUBLE_EQ(std::abs(saturated.y()), gait.zmp_limit.y());
  // From the lift-off offset no correction is needed.
  ComState ready;
  ready.position = LiftoffDcmOffset(gait, f);
  EXPECT_LT(PlanZmpOffset(gait, ready, f).norm(), 1e-12);
}

TEST(LipStepPlanner, PredictionMatchesThePropagatedStep) {
  const LipGait gait;
  const Eigen::Vector2d f(0.35, -0.25);
  ComState start;
  start.position = {-0.05, 0.06};
  start.velocity = {0.45, -0.12};
  const double Ed = std::exp(gait.omega() * gait.double_support);
  for (const Eigen::Vector2d& u : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.04, -0.02)}) {
    const Eigen::Vector2d b(0.01, 0.03);
    EXPECT_LT((PredictStepEndDcm(gait, start, f, u, b) - (DcmAfterStep(gait, start, u, f) + Ed * b))
                  .norm(),
              1e-12);
  }
  // The planner's offset is the one whose prediction is the next step's nominal offset.
  ComState near;
  near.position = LiftoffDcmOffset(gait, f) + Eigen::Vector2d(0.01, -0.004);
  const Eigen::Vector2d b(0.005, -0.01);
  const Eigen::Vector2d u = PlanZmpOffset(gait, near, f, b);
  ASSERT_LT(std::abs(u.x()), gait.zmp_limit.x());
  ASSERT_LT(std::abs(u.y()), gait.zmp_limit.y());
  EXPECT_LT(
      (PredictStepEndDcm(gait, near, f, u, b) - NominalDcmOffset(gait, NominalNextStep(gait, f)))
          .norm(),
      1e-12);
}

// With a bias b every step (y mirrored with the stance), the offset NominalDcmOffset gives
// for it makes the gait periodic with u = 0: the step ends at the next step's offset.
TEST(LipStepPlanner, BiasedNominalOffsetsMakeAPeriodicGait) {
  const LipGait gait;
  const Eigen::Vector2d f(0.40, -0.21);  // left stance, right foot next
  const Eigen::Vector2d b(0.14, 0.05);
  ComState start;
  start.velocity = {0.5, 0.1};
  start.position = NominalDcmOffset(gait, f, b) - start.velocity / gait.omega();
  const Eigen::Vector2d next_step(f.x(), -f.y());
  const Eigen::Vector2d end = PredictStepEndDcm(gait, start, f, Eigen::Vector2d::Zero(), b);
  EXPECT_LT((end - NominalDcmOffset(gait, next_step, Eigen::Vector2d(b.x(), -b.y()))).norm(),
            1e-12);
}

// PlanStep with one candidate is PlanZmpOffset. When the offset saturates, the duration it
// picks misses the goal by less than the nominal duration would, and stays in range.
TEST(LipStepPlanner, StepTimingTakesUpWhatTheSaturatedOffsetCannot) {
  const LipGait gait;
  const Eigen::Vector2d f(0.30, 0.233);  // right stance, left foot next
  const Eigen::Vector2d next_step = NominalNextStep(gait, f);
  ComState start;  // 4 mm off the state that needs no correction
  start.position = LiftoffDcmOffset(gait, f) + Eigen::Vector2d(0.004, -0.002);
  const StepTiming fixed{gait.single_support, gait.single_support, 1, 0.0};
  const StepPlan one = PlanStep(gait, start, f, Eigen::Vector2d::Zero(), fixed, next_step);
  EXPECT_EQ(one.zmp_offset, PlanZmpOffset(gait, start, f));
  EXPECT_EQ(one.single_support, gait.single_support);

  start.position.x() += 0.08;  // ξ 8 cm further ahead: u_x saturates
  const StepTiming adaptive{0.40, 0.65, 26, 0.04};
  const StepPlan timed = PlanStep(gait, start, f, Eigen::Vector2d::Zero(), adaptive, next_step);
  EXPECT_GE(timed.single_support, adaptive.shortest - 1e-12);
  EXPECT_LE(timed.single_support, adaptive.longest + 1e-12);
  EXPECT_NE(timed.single_support, gait.single_support);
  const auto miss = [&](const StepPlan& plan) {
    LipGait g = gait;
    g.single_support = plan.single_support;
    return (PredictStepEndDcm(g, start, f, plan.zmp_offset) - NominalDcmOffset(gait, next_step))
        .norm();
  };
  const StepPlan nominal = PlanStep(gait, start, f, Eigen::Vector2d::Zero(), fixed, next_step);
  EXPECT_DOUBLE_EQ(std::abs(nominal.zmp_offset.x()), gait.zmp_limit.x());
  EXPECT_LT(miss(timed), 0.5 * miss(nominal));
}

TEST(LipStepPlanner, InitiationViaPointBringsTheDcmToItsGoal) {
  const LipGait gait;
  ComState rest;  // standing between the feet, 0.1165 m beside the stance sole
  rest.position = {0.0, 0.1165};
  const Eigen::Vector2d goal = LiftoffDcmOffset(gait, Eigen::Vector2d(0.366, 0.233));
  const double first = 0.5, second = 0.5;
  const Eigen::Vector2d via = PlanInitiationZmp(gait, rest, first, second, goal);
  const ComState a = PropagateLip(gait, rest, rest.position, (via - rest.position) / first, first);
  const ComState b = PropagateLip(gait, a, via, -via / second, second);
  EXPECT_LT((Dcm(gait, b) - goal).norm(), 1e-12);
  // The ZMP first moves away from where ξ must go (toward the other foot, and backward).
  EXPECT_GT(via.y(), rest.position.y());
  EXPECT_LT(via.x(), 0.0);
}

TEST(LipStepPlanner, PiecewiseLinearZmpMatchesTheClosedForm) {
  const LipGait gait;
  ComState start;
  start.position = {0.02, 0.01};
  start.velocity = {0.3, -0.2};
  const std::vector<Eigen::Vector2d> zmp = {{0.0, 0.0}, {0.01, 0.0}, {0.02, 0.0}, {0.03, 0.0}};
  const std::vector<ComState> states = PropagateLipThrough(gait, start, zmp, 0.1);
  ASSERT_EQ(states.size(), 4u);
  const ComState direct = PropagateLip(gait, start, zmp[0], Eigen::Vector2d(0.1, 0.0), 0.3);
  EXPECT_LT((states[3].position - direct.position).norm(), 1e-12);
  EXPECT_LT((states[3].velocity - direct.velocity).norm(), 1e-12);

  // Into a caller's vector: the same states, and no allocation once it has the size.
  std::vector<ComState> into(zmp.size());
  const long before = HeapAllocations();
  PropagateLipThrough(gait, start, zmp, 0.1, &into);
  EXPECT_EQ(HeapAllocations() - before, 0);
  for (size_t i = 0; i < states.size(); ++i) {
    EXPECT_EQ(into[i].position, states[i].position) << i;
    EXPECT_EQ(into[i].velocity, states[i].velocity) << i;
  }
}

TEST(LipStepPlanner, AngularMomentumShiftBalancesTheMomentAboutTheCentreOfMass) {
  const double mass = 79.5, g = 9.81;
  const Eigen::Vector3d rate(12.0, -30.0, 4.0);
  const Eigen::Vector2d shift = AngularMomentumZmpShift(rate, mass, g);
  // The ground force (0, 0, m g) at the shifted ZMP, r = (shift, −height) from the centre
  // of mass, has the moment r × F whose horizontal part is the momentum rate.
  const Eigen::Vector3d r(shift.x(), shift.y(), -1.0);
  const Eigen::Vector3d moment = r.cross(Eigen::Vector3d(0.0, 0.0, mass * g));
  EXPECT_NEAR(moment.x(), rate.x(), 1e-12);
  EXPECT_NEAR(moment.y(), rate.y(), 1e-12);
}

TEST(FitBezier, SamplesOfABezierGiveItsCoefficientsBack) {
  Eigen::MatrixXd alpha = Eigen::MatrixXd::Random(3, 8);
  const Bezier curve(alpha);
  Eigen::VectorXd s = Eigen::VectorXd::LinSpaced(12, 0.0, 1.0);
  Eigen::MatrixXd values(3, 12);
  for (int i = 0; i < 12; ++i) values.col(i) = curve.Evaluate(s(i)).value;
  EXPECT_LT((FitBezier(s, values, 7) - alpha).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_THROW(FitBezier(s.head(5), values.leftCols(5), 7), std::invalid_argument);
  EXPECT_THROW(FitBezier(Eigen::VectorXd::Zero(12), values, 7), std::invalid_argument);
}

}  // namespace
}  // namespace stonewalk
