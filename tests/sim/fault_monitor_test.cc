// The fault monitor's non-finite checks on the DURUS model: a NaN or infinite state is
// found before anything reads it, MuJoCo's own reset of a diverged state is not
// mistaken for a fresh start, and a non-finite torque never reaches d->ctrl. Its slip
// check: a loaded sole that slides more than slip_distance is reported, one that moves
// less (or moves unloaded) is not.
#include "sim/fault_monitor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "model/model.h"
#include "sim/contact_monitor.h"

namespace stonewalk {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// MuJoCo's warnings, captured (instead of its stdout and MUJOCO_LOG.TXT).
std::string g_warnings;
void CaptureWarning(const char* message) { g_warnings += std::string(message) + "\n"; }

class NonFinite : public ::testing::Test {
 protected:
  void SetUp() override {
    mju_user_warning = CaptureWarning;
    g_warnings.clear();
    model_ = LoadModel(DefaultModelPath());
    data_ = MakeData(model_.get());
    ResetToKeyframe(model_.get(), data_.get(), "stand");
    mj_forward(model_.get(), data_.get());
  }
  void TearDown() override { mju_user_warning = nullptr; }
  const mjModel* m() const { return model_.get(); }
  mjData* d() { return data_.get(); }

  ModelPtr model_;
  DataPtr data_;
};

TEST_F(NonFinite, FiniteStateIsNoFault) {
  FaultMonitor faults(m());
  EXPECT_EQ(faults.CheckState(m(), d(), 0), nullptr);
  const double t = d()->time;
  mj_step(m(), d());
  EXPECT_EQ(faults.CheckStep(m(), d(), t, 0), nullptr);
  EXPECT_TRUE(faults.events().empty());
  EXPECT_EQ(g_warnings, "");
}

TEST_F(NonFinite, NanVelocityIsFoundAfterForward) {
  FaultMonitor faults(m());
  d()->time = 0.25;
  d()->qvel[6] = kNan;
  mj_forward(m(), d());
  const FaultEvent* fault = faults.CheckState(m(), d(), 3);
  ASSERT_NE(fault, nullptr);
  EXPECT_EQ(fault->kind, "non_finite_state");
  EXPECT_EQ(fault->detail, "qvel[6] = nan");
  EXPECT_DOUBLE_EQ(fault->t, 0.25);
  EXPECT_EQ(fault->step, 3);
  EXPECT_EQ(faults.ToJson()["ticks"]["non_finite_state"], 1);
}

TEST_F(NonFinite, InfinitePositionIsFoundFirst) {
  FaultMonitor faults(m());
  d()->qpos[2] = -kInf;
  const FaultEvent* fault = faults.CheckState(m(), d(), 0);
  ASSERT_NE(fault, nullptr);
  EXPECT_EQ(fault->detail, "qpos[2] = -inf");
}

// MuJoCo's mj_step meets a bad qvel (NaN, or beyond 1e10), warns, and resets the data to
// qpos0 at time 0: the state is finite again, but the run must not go on from there.
TEST_F(NonFinite, MujocoResetOfADivergedStateIsAFault) {
  for (const double bad : {kNan, 1e12}) {
    SCOPED_TRACE(bad);
    SetUp();
    FaultMonitor faults(m());
    d()->time = 0.5;
    d()->qvel[7] = bad;
    mj_step(m(), d());
    EXPECT_DOUBLE_EQ(d()->time, m()->opt.timestep) << "MuJoCo no longer resets";
    EXPECT_NE(g_warnings.find("Nan, Inf or huge value in QVEL at DOF 7"), std::string::npos)
        << g_warnings;
    for (int i = 0; i < m()->nv; ++i) ASSERT_TRUE(std::isfinite(d()->qvel[i]));
    const FaultEvent* fault = faults.CheckStep(m(), d(), 0.5, 2);
    ASSERT_NE(fault, nullptr);
    EXPECT_EQ(fault->kind, "non_finite_state");
    EXPECT_EQ(fault->detail, "MuJoCo reset the simulation: bad qvel at 7");
    EXPECT_DOUBLE_EQ(fault->t, 0.5);
    EXPECT_EQ(fault->step, 2);
  }
}

TEST_F(NonFinite, NonFiniteTorqueIsSentAsZeroAndReported) {
  FaultMonitor faults(m());
  TickRecord record;
  for (int i = 0; i < m()->nu; ++i) record.ctrl[i] = 10.0 + i;
  record.ctrl[0] = kNan;
  record.ctrl[4] = kInf;
  record.ctrl[14] = -kInf;
  faults.SendTorque(m(), record, d(), 1);
  for (int i = 0; i < m()->nu; ++i) {
    ASSERT_TRUE(std::isfinite(d()->ctrl[i])) << i;
    const bool bad = i == 0 || i == 4 || i == 14;
    EXPECT_DOUBLE_EQ(d()->ctrl[i], bad ? 0.0 : 10.0 + i) << i;
  }
  // One event per step (the first actuator), three entries counted.
  ASSERT_EQ(faults.events().size(), 1u);
  EXPECT_EQ(faults.events()[0].kind, "non_finite_torque");
  EXPECT_EQ(faults.events()[0].detail, mj_id2name(m(), mjOBJ_ACTUATOR, 0));
  EXPECT_EQ(faults.ToJson()["ticks"]["non_finite_torque"], 3);
}

// The whole robot moved sideways by hand (base x), the left sole loaded throughout: 8 mm
// from where its load began is no slip, 12 mm is; an unloaded sole moving is none.
TEST_F(NonFinite, LoadedSoleSlidingPastTheDistanceIsASlip) {
  FaultMonitor faults(m());
  ContactSummary contacts;
  contacts.feet[static_cast<size_t>(Foot::kLeft)].normal_force = 400.0;
  StepContext context;
  TickRecord record;
  record.qp_status = "ok";
  const double x0 = d()->qpos[0];
  const auto check_at = [&](double dx) {
    d()->qpos[0] = x0 + dx;
    mj_forward(m(), d());
    faults.Check(m(), d(), contacts, context, record);
  };
  check_at(0.0);
  check_at(0.008);
  for (const FaultEvent& e : faults.events()) EXPECT_NE(e.kind, "foot_slip") << e.detail;
  check_at(0.012);
  ASSERT_FALSE(faults.events().empty());
  EXPECT_EQ(faults.events().back().kind, "foot_slip");
  EXPECT_EQ(faults.events().back().detail, "left sole slid 12.0 mm");
  EXPECT_NEAR(faults.ToJson()["max_stance_slide_m"]["left"].get<double>(), 0.012, 1e-9);
  // The right sole moved as much, unloaded: not a stance slide.
  EXPECT_EQ(faults.ToJson()["max_stance_slide_m"]["right"].get<double>(), 0.0);
}

// The whole robot turned by hand about the vertical (its base quaternion), the left sole
// loaded throughout: 0.04 rad from its heading when its load began is no twist, 0.06 rad
// is one; the right sole turned as much unloaded is not a stance twist.
TEST_F(NonFinite, LoadedSoleTurningPastTheAngleIsATwist) {
  FaultMonitor faults(m());
  ContactSummary contacts;
  contacts.feet[static_cast<size_t>(Foot::kLeft)].normal_force = 400.0;
  StepContext context;
  TickRecord record;
  record.qp_status = "ok";
  const auto check_at = [&](double yaw) {
    d()->qpos[3] = std::cos(0.5 * yaw);
    d()->qpos[4] = d()->qpos[5] = 0.0;
    d()->qpos[6] = std::sin(0.5 * yaw);
    mj_forward(m(), d());
    faults.Check(m(), d(), contacts, context, record);
  };
  check_at(0.0);
  check_at(0.04);
  for (const FaultEvent& e : faults.events()) EXPECT_NE(e.kind, "foot_twist") << e.detail;
  EXPECT_NEAR(faults.ToJson()["max_stance_twist_rad"]["left"].get<double>(), 0.04, 1e-6);
  check_at(-0.06);
  ASSERT_FALSE(faults.events().empty());
  EXPECT_EQ(faults.events().back().kind, "foot_twist");
  EXPECT_EQ(faults.events().back().detail, "left sole turned 3.4°");
  EXPECT_NEAR(faults.ToJson()["max_stance_twist_rad"]["left"].get<double>(), 0.06, 1e-6);
  EXPECT_EQ(faults.ToJson()["max_stance_twist_rad"]["right"].get<double>(), 0.0);
}

// Real contact: the standing robot on frictionless soles, pushed sideways with 100 N at
// the pelvis, slides; the monitor sees the loaded soles go past 1 cm within 0.3 s.
TEST_F(NonFinite, PushedRobotOnFrictionlessSolesSlips) {
  for (const char* foot : {"left_foot", "right_foot"}) {
    const int geom = mj_name2id(m(), mjOBJ_GEOM, foot);
    ASSERT_GE(geom, 0);
    model_->geom_friction[3 * geom] = 0.0;
  }
  const ContactMonitor contact_monitor(m());
  FaultMonitor faults(m());
  StepContext context;
  TickRecord record;
  record.qp_status = "ok";
  const int pelvis = mj_name2id(m(), mjOBJ_BODY, "pelvis");
  ASSERT_GE(pelvis, 0);
  while (d()->time < 0.3) {
    d()->xfrc_applied[6 * pelvis + 1] = 100.0;
    mj_step(m(), d());
    faults.Check(m(), d(), contact_monitor.Read(m(), d()), context, record);
  }
  bool slipped = false;
  for (const FaultEvent& e : faults.events()) slipped = slipped || e.kind == "foot_slip";
  EXPECT_TRUE(slipped) << faults.ToJson().dump();
  const nlohmann::json slide = faults.ToJson()["max_stance_slide_m"];
  EXPECT_GT(std::max(slide["left"].get<double>(), slide["right"].get<double>()), 0.01);
}

}  // namespace
}  // namespace stonewalk
