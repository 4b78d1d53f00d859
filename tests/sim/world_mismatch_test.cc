// The world apart from the controller's model: ApplyModelMismatch changes exactly what
// each [model] key names, by its factor; SensedState hands the controller the state of
// latency_ticks ticks ago, with seeded noise of the stated size on the hinge angles.
#include "sim/world_mismatch.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/joint_map.h"
#include "model/model.h"

namespace stonewalk {
namespace {

TEST(ModelMismatch, ScalesWhatEachKeyNames) {
  const ModelPtr nominal = LoadModel(DefaultModelPath());
  ModelPtr world = LoadModel(DefaultModelPath());
  ModelMismatch mismatch;
  mismatch.mass_scale = 1.15;
  mismatch.friction = 0.5;
  mismatch.spring_stiffness_scale = 0.7;
  mismatch.torque_limit_scale = 0.8;
  ApplyModelMismatch(mismatch, "test", world.get());
  const mjModel* a = nominal.get();
  const mjModel* b = world.get();
  const int torso = mj_name2id(a, mjOBJ_BODY, "torso");
  for (int body = 0; body < a->nbody; ++body) {
    const double factor = body == torso ? 1.15 : 1.0;
    EXPECT_NEAR(b->body_mass[body], factor * a->body_mass[body], 1e-12) << body;
    EXPECT_NEAR(b->body_inertia[3 * body], factor * a->body_inertia[3 * body], 1e-12) << body;
  }
  EXPECT_NEAR(mj_getTotalmass(b) - mj_getTotalmass(a), 0.15 * a->body_mass[torso], 1e-9);
  for (const char* foot : {"left_foot", "right_foot"}) {
    EXPECT_EQ(b->geom_friction[3 * mj_name2id(b, mjOBJ_GEOM, foot)], 0.5);
  }
  for (Joint spring : {kLeftSpring, kRightSpring}) {
    const int joint = mj_name2id(a, mjOBJ_JOINT, kJointNames[spring]);
    EXPECT_NEAR(b->jnt_stiffness[joint], 0.7 * a->jnt_stiffness[joint], 1e-9);
  }
  ASSERT_EQ(a->nu, 15);
  for (int i = 0; i < 2 * a->nu; ++i) {
    EXPECT_NEAR(b->actuator_ctrlrange[i], 0.8 * a->actuator_ctrlrange[i], 1e-12);
  }
}

TEST(SensedState, ReadsTheStateOfLatencyTicksAgo) {
  const ModelPtr model = LoadModel(DefaultModelPath());
  const mjModel* m = model.get();
  DataPtr world = MakeData(m);
  SensingSettings settings;
  settings.latency_ticks = 2;
  SensedState sensed(m, settings, 7);
  for (int tick = 0; tick < 6; ++tick) {
    world->time = 0.001 * tick;
    world->qpos[0] = 0.01 * tick;  // base x
    const mjData* d = sensed.Sense(world.get());
    const int seen = std::max(0, tick - 2);  // the oldest recorded until the buffer fills
    EXPECT_DOUBLE_EQ(d->time, 0.001 * seen) << tick;
    EXPECT_DOUBLE_EQ(d->qpos[0], 0.01 * seen) << tick;
  }
}

TEST(SensedState, JointNoiseHasItsSigmaAndRepeatsWithTheSeed) {
  const ModelPtr model = LoadModel(DefaultModelPath());
  const mjModel* m = model.get();
  DataPtr world = MakeData(m);
  ResetToKeyframe(m, world.get(), "stand");
  SensingSettings settings;
  settings.joint_noise = 0.01;
  SensedState first(m, settings, 42), again(m, settings, 42);
  const int knee = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, kJointNames[kLeftKneePitch])];
  const int spring = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, kJointNames[kLeftSpring])];
  double sum = 0.0, squares = 0.0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double error = first.Sense(world.get())->qpos[knee] - world->qpos[knee];
    EXPECT_EQ(again.Sense(world.get())->qpos[knee] - world->qpos[knee], error) << i;
    sum += error;
    squares += error * error;
  }
  // Mean within 4 standard errors of 0, σ within 5 % (its standard error is 1.1 %).
  EXPECT_NEAR(sum / n, 0.0, 4 * 0.01 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(squares / n), 0.01, 0.0005);
  // The springs (slide joints) are not encoders: no noise.
  EXPECT_EQ(first.Sense(world.get())->qpos[spring], world->qpos[spring]);
}

}  // namespace
}  // namespace stonewalk
