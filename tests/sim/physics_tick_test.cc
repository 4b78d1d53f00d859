// PhysicsTick (src/sim/physics_tick.h) against the loop it replaces, mj_forward then
// mj_step per physics step, on the DURUS model standing and falling on its floor under
// changing torques and pushes: every tick's state must be bit-identical, and the
// shortcut must be taken on most ticks (or it saves nothing).
#include "sim/physics_tick.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "model/model.h"

namespace stonewalk {
namespace {

// The torques and the pelvis push of tick k: enough to make the robot stagger and fall.
void Drive(const mjModel* m, mjData* d, int k, int pelvis) {
  for (int i = 0; i < m->nu; ++i) d->ctrl[i] = 60.0 * std::sin(0.004 * k + 0.7 * i);
  d->xfrc_applied[6 * pelvis + 1] = (k / 200) % 2 ? 120.0 : -80.0;
}

bool SameState(const mjModel* m, const mjData* a, const mjData* b) {
  return a->time == b->time && std::memcmp(a->qpos, b->qpos, sizeof(mjtNum) * m->nq) == 0 &&
         std::memcmp(a->qvel, b->qvel, sizeof(mjtNum) * m->nv) == 0 &&
         std::memcmp(a->qacc_warmstart, b->qacc_warmstart, sizeof(mjtNum) * m->nv) == 0;
}

void ExpectBitIdentical(int integrator) {
  ModelPtr model = LoadModel(DefaultModelPath());
  mjModel* m = model.get();
  m->opt.integrator = integrator;
  DataPtr reference = MakeData(m), fast = MakeData(m);
  ResetToKeyframe(m, reference.get(), "stand");
  ResetToKeyframe(m, fast.get(), "stand");
  const int pelvis = mj_name2id(m, mjOBJ_BODY, "pelvis");
  PhysicsTick physics(m);
  int contact_ticks = 0;
  for (int k = 0; k < 1500; ++k) {
    mj_forward(m, reference.get());
    Drive(m, reference.get(), k, pelvis);
    for (int s = 0; s < 2; ++s) mj_step(m, reference.get());

    physics.Forward(fast.get());
    contact_ticks += fast->ncon > 0;
    Drive(m, fast.get(), k, pelvis);
    physics.Step(fast.get(), 2);
    ASSERT_TRUE(SameState(m, reference.get(), fast.get())) << "tick " << k;
  }
  EXPECT_GT(contact_ticks, 500);  // the comparison covered contact
  EXPECT_GT(physics.shortcut_steps(), 1000);
}

TEST(PhysicsTick, EulerStepsBitIdenticalToForwardThenStep) { ExpectBitIdentical(mjINT_EULER); }

TEST(PhysicsTick, Rk4StepsBitIdenticalToForwardThenStep) { ExpectBitIdentical(mjINT_RK4); }

}  // namespace
}  // namespace stonewalk
