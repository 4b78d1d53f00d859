// The planned references (sim/planned_steps.h) from the DURUS model standing: a plan
// spread over many ticks is the plan made at once, bit for bit; the part of a plan still
// ahead is the plan from then on; the hold reference starts at the measured outputs and
// their rates.
#include "sim/planned_steps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "model/joint_map.h"
#include "model/model.h"
#include "model/mujoco_adapter.h"

namespace stonewalk {
namespace {

class PlannedStepsTest : public ::testing::Test {
 protected:
  PlannedStepsTest()
      : model_(LoadModel(DefaultModelPath())),
        data_(MakeData(model_.get())),
        adapter_(model_.get()),
        state_(adapter_.MakeState()),
        settings_(DefaultWalkingControllerSettings()),
        constraints_(MakeJointMap(model_.get()), settings_.controller.legs) {
    ResetToKeyframe(model_.get(), data_.get(), "stand");
    mj_forward(model_.get(), data_.get());
    adapter_.Update(data_.get(), &state_);
    context_.stance = Foot::kRight;
    context_.domain = Domain::kDoubleSupport;
    context_.target = state_.left_sole.position.head<2>() + Eigen::Vector2d(0.30, 0.0);
    context_.has_next_target = true;
    context_.next_target = state_.right_sole.position.head<2>() + Eigen::Vector2d(0.60, 0.0);
  }

  // Advances `planner` with `budget` per call until it is ready; returns the calls made.
  // No call takes more than its budget and one pose's end, or the swing timing alone.
  static int AdvanceUntilReady(PlannedSteps* planner, int budget) {
    for (int calls = 1; calls <= 100000; ++calls) {
      const int before = planner->work();
      const bool ready = planner->Advance(budget);
      if (budget > 0) {
        EXPECT_LE(planner->work() - before,
                  std::max(budget + PlannedSteps::kPoseEndUnits, PlannedSteps::kSwingTimingUnits));
      }
      if (ready) return calls;
    }
    ADD_FAILURE() << "the plan never became ready";
    return 0;
  }

  static void ExpectSameReference(const GaitReference& a, const GaitReference& b) {
    for (size_t i = 0; i < 2; ++i) {
      const DomainReference& x = a.domains[i];
      const DomainReference& y = b.domains[i];
      EXPECT_TRUE(x.alpha == y.alpha) << "domain " << i;
      EXPECT_TRUE(x.hip_path == y.hip_path) << "domain " << i;
      EXPECT_EQ(x.duration, y.duration);
      EXPECT_EQ(x.hip_start, y.hip_start);
      EXPECT_EQ(x.hip_end, y.hip_end);
    }
  }

  ModelPtr model_;
  DataPtr data_;
  MujocoAdapter adapter_;
  RobotState state_;
  WalkingControllerSettings settings_;
  VirtualConstraints constraints_;
  StepContext context_;
};

TEST_F(PlannedStepsTest, APlanSpreadOverTicksIsThePlanMadeAtOnce) {
  PlannedSteps at_once(model_.get(), settings_, constraints_);
  PlannedSteps spread(model_.get(), settings_, constraints_);
  at_once.BeginStart(state_, Foot::kRight, context_);
  spread.BeginStart(state_, Foot::kRight, context_);
  EXPECT_EQ(AdvanceUntilReady(&at_once, 0), 1);
  const int calls = AdvanceUntilReady(&spread, 7);
  EXPECT_EQ(spread.work(), at_once.work());
  EXPECT_GE(calls, at_once.work() / (7 + PlannedSteps::kPoseEndUnits));
  EXPECT_GT(at_once.work(), 12 * 2);  // 12 poses of more than one iteration each
  ExpectSameReference(at_once.ReferenceFrom(0.0), spread.ReferenceFrom(0.0));

  // A swing (two passes and the step timing between them) from the same state.
  StepContext swing = context_;
  swing.domain = Domain::kSingleSupport;
  at_once.BeginSwing(state_, Foot::kRight, swing);
  spread.BeginSwing(state_, Foot::kRight, swing);
  EXPECT_EQ(AdvanceUntilReady(&at_once, 0), 1);
  EXPECT_GE(AdvanceUntilReady(&spread, 7), at_once.work() / (7 + PlannedSteps::kPoseEndUnits));
  EXPECT_EQ(spread.work(), at_once.work());
  EXPECT_GT(at_once.work(), 24 * 2 + PlannedSteps::kSwingTimingUnits);
  ExpectSameReference(at_once.ReferenceFrom(0.0), spread.ReferenceFrom(0.0));
}

TEST_F(PlannedStepsTest, TheReferenceFromLaterOnIsTheRestOfThePlan) {
  PlannedSteps planner(model_.get(), settings_, constraints_);
  planner.BeginStart(state_, Foot::kRight, context_);
  ASSERT_TRUE(planner.Advance(0));
  const GaitReference whole = planner.ReferenceFrom(0.0);
  const DomainReference& full = whole.domains[static_cast<size_t>(Domain::kDoubleSupport)];
  const double elapsed = 0.012;
  const GaitReference rest = planner.ReferenceFrom(elapsed);
  const DomainReference& tail = rest.domains[static_cast<size_t>(Domain::kDoubleSupport)];
  EXPECT_NEAR(tail.duration, full.duration - elapsed, 1e-12);
  // At each time t after the split both give the same desired outputs and δp_hip.
  const Bezier a(full.alpha), b(tail.alpha);
  const Bezier hip_a(full.hip_path), hip_b(tail.hip_path);
  for (double t : {elapsed, 0.1, 0.5, full.duration}) {
    const double s = t / full.duration, u = (t - elapsed) / tail.duration;
    EXPECT_LT((a.Evaluate(s).value - b.Evaluate(u).value).cwiseAbs().maxCoeff(), 1e-12)
        << "t " << t;
    EXPECT_NEAR(hip_a.Evaluate(s).value[0], hip_b.Evaluate(u).value[0], 1e-12);
  }
  EXPECT_NEAR(tail.hip_start, hip_a.Evaluate(elapsed / full.duration).value[0], 1e-12);
}

TEST_F(PlannedStepsTest, TheHoldStartsAtTheMeasuredOutputsAndTheirRates) {
  // A moving robot: every joint and the base at a random velocity.
  std::mt19937 random(3);
  std::uniform_real_distribution<double> uniform(-0.5, 0.5);
  for (int i = 0; i < model_->nv; ++i) data_->qvel[i] = uniform(random);
  mj_forward(model_.get(), data_.get());
  adapter_.Update(data_.get(), &state_);
  PlannedSteps planner(model_.get(), settings_, constraints_);
  for (Domain domain : {Domain::kDoubleSupport, Domain::kSingleSupport}) {
    ActualOutputs actual = constraints_.MakeOutputs();
    constraints_.Evaluate(state_, domain, Foot::kRight, &actual);
    const GaitReference& hold = planner.HoldReference(state_, domain, Foot::kRight);
    const DomainReference& ref = hold.domains[static_cast<size_t>(domain)];
    const int rows = OutputCount(domain);
    const BezierValue start = Bezier(ref.alpha).Evaluate(0.0);
    const Eigen::VectorXd rate = actual.jacobian.topRows(rows) * state_.qvel;
    EXPECT_GT(rate.cwiseAbs().maxCoeff(), 0.05);  // the outputs do move
    for (int r = 0; r < rows; ++r) {
      EXPECT_NEAR(start.value[r], actual.value[r], 1e-12) << "row " << r;
      EXPECT_NEAR(start.first[r] / ref.duration, rate[r], 1e-9) << "row " << r;
    }
    const BezierValue hip = Bezier(ref.hip_path).Evaluate(0.0);
    EXPECT_NEAR(hip.value[0], actual.hip_position, 1e-12);
    EXPECT_NEAR(hip.first[0] / ref.duration, actual.hip_jacobian.dot(state_.qvel), 1e-9);
  }
}

}  // namespace
}  // namespace stonewalk
