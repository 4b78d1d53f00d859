// The step barriers' frame (ClfQpControllerSettings::barrier_frame_at_entry) on the real
// DURUS model: after the single support's first tick the whole robot is turned by 0.1 rad
// about the vertical through its stance sole centre, as a loaded sole twisting on its
// stone turns it. With the frame moving with the stance sole the swing sole's barrier
// values do not change (the robot turned rigidly); with the frame kept from the domain's
// entry they are the barriers of eqs. (31), (36) at the swing sole's new place seen from
// the stance sole's old centre and heading: the window stays on its stone.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cmath>

#include "control/step_barriers.h"
#include "model/joint_map.h"
#include "model/model.h"
#include "sim/clf_qp_controller.h"
#include "sim/planned_steps.h"
#include "support/rigid_turn.h"

namespace stonewalk {
namespace {

struct TurnedTicks {
  std::array<double, 4> before, after;  // h1..h4 at entry and after the turn
  Eigen::Vector3d stance, swing_before, swing_after;
  double stance_yaw = 0.0;
  Eigen::Vector2d target;
};

TurnedTicks TickTurningTheRobot(bool frame_at_entry, double turn) {
  ModelPtr model = LoadModel(DefaultModelPath());
  const mjModel* m = model.get();
  DataPtr data = MakeData(m);
  mjData* d = data.get();
  ResetToKeyframe(m, d, "stand");
  mj_forward(m, d);
  const JointMap map = MakeJointMap(m);
  const int stance_site = map.sole(Foot::kLeft), swing_site = map.sole(Foot::kRight);
  ClfQpControllerSettings settings;
  settings.barrier_frame_at_entry = frame_at_entry;
  ClfQpController controller(m, ZeroPlannedReference(), settings);

  TurnedTicks out;
  out.stance = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * stance_site);
  out.swing_before = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * swing_site);
  const mjtNum* r = d->site_xmat + 9 * stance_site;
  out.stance_yaw = std::atan2(r[3], r[0]);
  out.target = out.stance.head<2>() + Eigen::Vector2d(0.30, -0.233);
  StepContext context;
  context.domain = Domain::kSingleSupport;
  context.stance = Foot::kLeft;
  context.target = out.target;
  context.tolerance = 0.025;
  TickRecord record;
  controller.Tick(d, context, record);
  out.before = record.h;

  // Turn the free body about the vertical through the stance sole centre.
  test::TurnFreeBodyAbout(d, out.stance,
                          Eigen::Quaterniond(Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ())));
  d->time += 0.001;
  mj_forward(m, d);
  out.swing_after = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * swing_site);
  controller.Tick(d, context, record);
  out.after = record.h;
  return out;
}

TEST(BarrierFrame, MovingWithTheStanceSoleTheTurnChangesNoBarrier) {
  const TurnedTicks t = TickTurningTheRobot(false, 0.1);
  for (size_t i = 0; i < 4; ++i) {
    ASSERT_TRUE(std::isfinite(t.before[i])) << "h" << i + 1;
    EXPECT_NEAR(t.after[i], t.before[i], 1e-9) << "h" << i + 1;
  }
}

TEST(BarrierFrame, KeptFromTheEntryTheBarriersSeeTheSwingSoleWhereItIsInTheWorld) {
  const TurnedTicks t = TickTurningTheRobot(true, 0.1);
  // The barriers the controller built at entry (ClfQpControllerSettings' defaults: no
  // window margin, StepBarrierParams{}), rebuilt here from the entry's stance sole.
  const Eigen::Matrix3d to_swing = SwingCoordinateMatrix(t.stance_yaw, false);
  const Eigen::Vector3d start = to_swing * (t.swing_before - t.stance);
  const Eigen::Vector3d target =
      to_swing * Eigen::Vector3d(t.target.x() - t.stance.x(), t.target.y() - t.stance.y(), 0.0);
  const StepWindow window{target.x() - 0.025, target.x() + 0.025, target.y() - 0.025,
                          target.y() + 0.025};
  const StepBarriers barriers(window, SwingStart{start.x(), start.y()});
  const StepBarrierValues before = barriers.Evaluate(start);
  const StepBarrierValues after = barriers.Evaluate(to_swing * (t.swing_after - t.stance));
  double change = 0.0;
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(t.before[i], before[i].value, 1e-9) << "h" << i + 1;
    EXPECT_NEAR(t.after[i], after[i].value, 1e-9) << "h" << i + 1;
    change = std::max(change, std::abs(t.after[i] - t.before[i]));
  }
  // The swing sole, 0.23 m beside the stance sole, moved about 0.1 × 0.23 m forward.
  EXPECT_GT(change, 0.01);
}

}  // namespace
}  // namespace stonewalk
