// The foot springs under load (docs/method.md §3): standing on a flat
// floor under the joint-hold controller, each spring's compression equals the force
// it carries divided by its stiffness, and the two sole forces carry the robot.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "model/joint_map.h"
#include "model/model.h"
#include "sim/joint_hold_controller.h"

namespace stonewalk {
namespace {

// Normal force (N) from every contact that involves `geom`, read with mj_contactForce.
double NormalForceOn(const mjModel* m, const mjData* d, int geom) {
  double total = 0.0;
  for (int c = 0; c < d->ncon; ++c) {
    if (d->contact[c].geom1 != geom && d->contact[c].geom2 != geom) continue;
    mjtNum wrench[6];
    mj_contactForce(m, d, c, wrench);
    total += wrench[0];  // contact frame: x is the normal
  }
  return total;
}

TEST(FootSpring, DeflectionMatchesCarriedForceOverStiffness) {
  ModelPtr model = LoadModel(DefaultModelPath());
  const mjModel* m = model.get();
  DataPtr data = MakeData(m);
  mjData* d = data.get();
  const JointMap map = MakeJointMap(m);
  ResetToKeyframe(m, d, "stand");
  // Start from unloaded springs with the soles just touching the floor, so the
  // deflection is produced by the simulation.
  d->qpos[map.root_qpos + 2] += d->qpos[map.qpos[kLeftSpring]];
  d->qpos[map.qpos[kLeftSpring]] = 0.0;
  d->qpos[map.qpos[kRightSpring]] = 0.0;
  mj_forward(m, d);

  JointHoldController controller(m, "stand", JointHoldSettings{});
  StepContext context;
  TickRecord record;
  const double settle_time = 2.0;
  while (d->time < settle_time) {
    controller.Tick(d, context, record);
    for (int a = 0; a < m->nu; ++a) d->ctrl[a] = record.ctrl[a];
    mj_step(m, d);
  }
  for (int w = 0; w < mjNWARNING; ++w) EXPECT_EQ(d->warning[w].number, 0) << "warning " << w;
  mj_forward(m, d);  // contacts and forces for the final state

  double robot_mass = 0.0;
  for (int b = 1; b < m->nbody; ++b) robot_mass += m->body_mass[b];
  const double g = -m->opt.gravity[2];
  double total_force = 0.0;
  for (Foot side : {Foot::kLeft, Foot::kRight}) {
    SCOPED_TRACE(ToString(side));
    const Joint spring_joint = LegJointOf(side, kSpring);
    const int spring = mj_name2id(m, mjOBJ_JOINT, kJointNames[spring_joint]);
    const double stiffness = m->jnt_stiffness[spring];
    const double deflection =
        d->qpos[map.qpos[spring_joint]] - m->qpos_spring[map.qpos[spring_joint]];
    const double velocity = d->qvel[map.dof[spring_joint]];
    const double force = NormalForceOn(m, d, map.foot(side));
    // The spring carries the sole's load minus the sole plate's own weight.
    const double sole_weight = m->body_subtreemass[map.foot_body[side == Foot::kLeft ? 0 : 1]] * g;
    const double predicted = (force - sole_weight) / stiffness;
    std::printf(
        "%s: normal force %.2f N, deflection %.3f mm, F/k %.3f mm, (F - m_sole g)/k %.3f mm\n",
        ToString(side), force, 1e3 * deflection, 1e3 * force / stiffness, 1e3 * predicted);
    EXPECT_GT(force, 0.25 * robot_mass * g);  // both feet bear a real share
    EXPECT_NEAR(deflection, force / stiffness, 0.10 * force / stiffness);
    EXPECT_NEAR(deflection, predicted, 0.10 * predicted);
    // Settled: spring at rest, inside its travel (not on the bumper).
    EXPECT_LT(std::abs(velocity), 1e-3);
    EXPECT_GT(deflection, 0.0);
    EXPECT_LT(d->qpos[map.qpos[spring_joint]], m->jnt_range[2 * spring + 1]);
    total_force += force;
  }
  std::printf("sum of sole forces %.2f N, weight %.2f N\n", total_force, robot_mass * g);
  EXPECT_NEAR(total_force, robot_mass * g, 0.02 * robot_mass * g);
  // Still standing at the keyframe's height.
  EXPECT_NEAR(d->qpos[map.root_qpos + 2], m->key_qpos[map.root_qpos + 2], 0.01);
}

// Dropped from 0.2 m onto the floor (2 m/s at touchdown, ~160 J against the springs'
// 2 x 28 J of travel) the springs bottom out on the bumper, which holds them within
// 2 mm of the 35 mm stop.
TEST(FootSpring, BumperStopsTheSpringAtItsTravel) {
  ModelPtr model = LoadModel(DefaultModelPath());
  const mjModel* m = model.get();
  DataPtr data = MakeData(m);
  mjData* d = data.get();
  const JointMap map = MakeJointMap(m);
  ResetToKeyframe(m, d, "stand");
  d->qpos[map.root_qpos + 2] += 0.2;
  d->qpos[map.qpos[kLeftSpring]] = 0.0;
  d->qpos[map.qpos[kRightSpring]] = 0.0;
  mj_forward(m, d);
  JointHoldController controller(m, "stand", JointHoldSettings{});
  StepContext context;
  TickRecord record;
  const int spring = mj_name2id(m, mjOBJ_JOINT, "left_spring");
  const double travel = m->jnt_range[2 * spring + 1];
  double deepest = 0.0;
  while (d->time < 0.6) {
    controller.Tick(d, context, record);
    for (int a = 0; a < m->nu; ++a) d->ctrl[a] = record.ctrl[a];
    mj_step(m, d);
    deepest = std::max({deepest, d->qpos[map.qpos[kLeftSpring]], d->qpos[map.qpos[kRightSpring]]});
  }
  std::printf("deepest spring compression %.2f mm (travel %.1f mm)\n", 1e3 * deepest, 1e3 * travel);
  EXPECT_GT(deepest, travel - 0.002);  // the drop reaches the bumper
  EXPECT_LT(deepest, travel + 0.002);  // and the bumper holds
}

}  // namespace
}  // namespace stonewalk
