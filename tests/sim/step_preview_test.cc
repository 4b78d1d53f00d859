// The library's one step of preview (WalkingControllerSettings::gait_step_preview,
// sim/gait_steps.h): at the start of a gait step the single support's nominal ξ at its end
// is moved across by what the next step's width asks for, from the shipped library's
// gaits. A next step as wide as this one asks for nothing; a narrower one for ξ nearer the
// landing sole (a periodic walk of narrower steps sways less), by less than the change of
// width; a wider one the other way; switched off, nothing.
#include <gtest/gtest.h>

#include <cmath>

#include "control/virtual_constraints.h"
#include "model/joint_map.h"
#include "model/model.h"
#include "model/mujoco_adapter.h"
#include "sim/gait_steps.h"
#include "sim/walking_settings.h"

namespace stonewalk {
namespace {

class StepPreviewTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = LoadModel(DefaultModelPath());
    data_ = MakeData(model_.get());
    ResetToKeyframe(model_.get(), data_.get(), "stand");
    mj_forward(model_.get(), data_.get());
    MujocoAdapter adapter(model_.get());
    state_ = adapter.MakeState();
    adapter.Update(data_.get(), &state_);
  }

  // The preview's shift (left-stance frame) at the first gait step, the right foot
  // standing: the left sole lands `width_now` left of the right one and the step after it
  // `width_next` to the right of that.
  Eigen::Vector2d Shift(double width_now, double width_next, bool preview = true) {
    WalkingControllerSettings settings = DefaultWalkingControllerSettings();
    settings.reference = ReferenceKind::kLibrary;
    settings.gait_step_preview = preview;
    const VirtualConstraints constraints(MakeJointMap(model_.get()));
    GaitSteps steps(model_.get(), settings, constraints);
    StepContext context;
    context.stance = Foot::kRight;
    context.step = settings.gait_entry_steps;
    context.target = state_.right_sole.position.head<2>() + Eigen::Vector2d(0.366, width_now);
    context.has_next_target = true;
    context.next_target = context.target + Eigen::Vector2d(0.366, -width_next);
    steps.BeginStep(state_, Foot::kRight, context, Domain::kDoubleSupport);
    return steps.preview_shift();
  }

  ModelPtr model_;
  DataPtr data_;
  RobotState state_;
};

TEST_F(StepPreviewTest, AsksForWhatTheNextWidthChanges) {
  const Eigen::Vector2d same = Shift(0.233, 0.233);
  EXPECT_NEAR(same.norm(), 0.0, 1e-12);
  const Eigen::Vector2d narrower = Shift(0.30, 0.15);
  const Eigen::Vector2d wider = Shift(0.15, 0.30);
  std::printf("preview shift across: narrower %.4f m, wider %.4f m\n", narrower.y(), wider.y());
  EXPECT_EQ(narrower.x(), 0.0);  // across only
  // ξ moves toward the landing sole (−y in the left-stance frame) for a narrower next step,
  // by more than a twentieth and less than half of the 15 cm change of width.
  EXPECT_LT(narrower.y(), -0.05 * 0.15);
  EXPECT_GT(narrower.y(), -0.5 * 0.15);
  EXPECT_GT(wider.y(), 0.05 * 0.15);
  EXPECT_LT(wider.y(), 0.5 * 0.15);
  EXPECT_NEAR(Shift(0.30, 0.15, false).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace stonewalk
