// The stance sole's velocity damping (ClfQpControllerSettings::stance_damping) on the real
// DURUS model. The robot stands on its left sole, tipped by 0.05 rad and turning at
// ω = (0.4, −0.3, 0.5) rad/s with the sole centre moving at 0.1 m/s. Under the QP's
// holonomic constraint the sole's acceleration is the same for every torque u: zero
// without damping, −k [v; ω] with it, so a tipping or turning sole is brought to rest.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>

#include "model/joint_map.h"
#include "model/model.h"
#include "sim/clf_qp_controller.h"
#include "sim/planned_steps.h"
#include "support/rigid_turn.h"

namespace stonewalk {
namespace {

constexpr double kTip = 0.05;

struct SoleAccelerations {
  Eigen::Matrix<double, 6, 1> with_qp_torques, with_zero_torques;
  Eigen::Matrix<double, 6, 1> velocity;  // [v; ω] of the stance sole
};

SoleAccelerations TickOnATurningSole(double damping) {
  ModelPtr model = LoadModel(DefaultModelPath());
  const mjModel* m = model.get();
  DataPtr data = MakeData(m);
  mjData* d = data.get();
  ResetToKeyframe(m, d, "stand");
  // Tip the whole robot about the world x axis through the left sole centre and set it
  // turning: the free joint's velocity is world-linear, body-local angular in MuJoCo.
  mj_forward(m, d);
  const JointMap map = MakeJointMap(m);
  const Eigen::Vector3d sole =
      Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * map.sole(Foot::kLeft));
  test::TurnFreeBodyAbout(d, sole,
                          Eigen::Quaterniond(Eigen::AngleAxisd(kTip, Eigen::Vector3d::UnitX())));
  const Eigen::Map<const Eigen::Vector3d> root(d->qpos);
  const Eigen::Quaterniond q(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6]);
  const Eigen::Vector3d omega_world(0.4, -0.3, 0.5);
  Eigen::Map<Eigen::Vector3d>(d->qvel) =
      Eigen::Vector3d(0.1, 0.0, 0.0) + omega_world.cross(Eigen::Vector3d(root) - sole);
  Eigen::Map<Eigen::Vector3d>(d->qvel + 3) = q.toRotationMatrix().transpose() * omega_world;
  mj_forward(m, d);

  ClfQpControllerSettings settings;
  settings.stance_damping = damping;
  ClfQpController controller(m, ZeroPlannedReference(), settings);
  StepContext context;
  context.domain = Domain::kSingleSupport;
  context.stance = Foot::kLeft;
  context.target = sole.head<2>() + Eigen::Vector2d(0.30, -0.233);
  context.tolerance = 0.025;
  TickRecord record;
  controller.Tick(d, context, record);

  const ConstrainedDynamicsResult& dynamics = *controller.constrained_dynamics();
  const SoleKinematics& left = controller.state().left_sole;
  const Eigen::VectorXd u = record.ctrl;
  SoleAccelerations out;
  out.with_qp_torques =
      left.jacobian * (dynamics.qacc_offset + dynamics.qacc_gain * u) + left.jdot_qdot;
  out.with_zero_torques = left.jacobian * dynamics.qacc_offset + left.jdot_qdot;
  out.velocity = left.jacobian * controller.state().qvel;
  return out;
}

TEST(StanceDamping, WithoutItTheHeldSoleDoesNotAccelerate) {
  const SoleAccelerations a = TickOnATurningSole(0.0);
  EXPECT_GT(a.velocity.tail<3>().norm(), 0.6);  // the sole really turns
  EXPECT_LT(a.with_qp_torques.norm(), 1e-6);
  EXPECT_LT(a.with_zero_torques.norm(), 1e-6);
}

TEST(StanceDamping, TheHeldSoleIsBroughtToRest) {
  const double damping = 30.0;
  const SoleAccelerations a = TickOnATurningSole(damping);
  const Eigen::Matrix<double, 6, 1> expected = -damping * a.velocity;
  EXPECT_LT((a.with_qp_torques - expected).norm(), 1e-6 * expected.norm());
  EXPECT_LT((a.with_zero_torques - expected).norm(), 1e-6 * expected.norm());
}

}  // namespace
}  // namespace stonewalk
