// The CLF-ECBF-QP controller in closed loop with real MuJoCo contact on the DURUS model
// (its own floor, keyframe `stand`), 1 kHz control and 1 ms physics: standing, moving
// the weight onto the left foot in double support, then lifting the right foot in single
// support with a hand-made reference. Also the virtual constraints' Jacobians and J̇q̇
// against central finite differences on random states of the real model.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "control/clf_ecbf_qp.h"
#include "control/constrained_dynamics.h"
#include "control/step_barriers.h"
#include "control/virtual_constraints.h"
#include "model/joint_map.h"
#include "model/model.h"
#include "model/mujoco_adapter.h"
#include "sim/clf_qp_controller.h"
#include "weight_shift_loop.h"

namespace stonewalk {
namespace {

Eigen::Vector3d SolePosition(const mjData* d, int site) {
  return Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * site);
}

// Angle between the sole normal and the world vertical.
double SoleTilt(const mjData* d, int site) {
  return std::acos(std::clamp(d->site_xmat[9 * site + 8], -1.0, 1.0));
}

double NormalForce(const mjModel* m, const mjData* d, int geom) {
  double total = 0.0;
  mjtNum force[6];
  for (int i = 0; i < d->ncon; ++i) {
    if (d->contact[i].geom1 != geom && d->contact[i].geom2 != geom) continue;
    mj_contactForce(m, d, i, force);
    total += force[0];
  }
  return total;
}

bool OnlyFeetTouch(const mjModel* m, const mjData* d, int left_foot, int right_foot) {
  for (int i = 0; i < d->ncon; ++i) {
    const int g1 = d->contact[i].geom1, g2 = d->contact[i].geom2;
    const bool foot = g1 == left_foot || g1 == right_foot || g2 == left_foot || g2 == right_foot;
    if (!foot && (m->geom_bodyid[g1] != 0 || m->geom_bodyid[g2] != 0)) return false;
  }
  return true;
}

TEST(ClosedLoop, StandsShiftsWeightAndLiftsAFootWithClfQp) {
  testing::WeightShiftLoop loop;
  const mjModel* m = loop.model();
  mjData* d = loop.data();
  const JointMap& map = loop.map();
  const WeightShiftSpec& spec = loop.spec();
  const int left_site = map.sole(Foot::kLeft), right_site = map.sole(Foot::kRight);
  const int left_foot = map.foot(Foot::kLeft), right_foot = map.foot(Foot::kRight);
  const Eigen::Vector3d left_start = SolePosition(d, left_site);
  const Eigen::Vector3d right_start = SolePosition(d, right_site);
  const double end_time = 5.0;

  int failures = 0, ticks = 0, touchdowns = 0;
  double max_torque = 0.0, max_torque_excess = 0.0, v_start = -1.0, v_peak = 0.0, v_end = 0.0,
         time_up = 0.0;
  double min_pelvis = 1e9, max_left_tilt = 0.0, max_left_slip = 0.0, liftoff_time = -1.0;
  double late_v_max = 0.0;  // largest V over the last second
  bool up = true;
  TickRecord record;
  while (d->time < end_time - 1e-9) {
    const HybridEvent event = loop.Step(&record);
    if (event == HybridEvent::kLiftoff) liftoff_time = d->time;
    if (event == HybridEvent::kTouchdown) ++touchdowns;
    ++ticks;
    if (std::string(record.qp_status) != "ok") ++failures;
    ASSERT_TRUE(record.ctrl.allFinite());
    max_torque = std::max(max_torque, record.ctrl.cwiseAbs().maxCoeff());
    max_torque_excess = std::max(max_torque_excess, record.torque_excess);
    if (v_start < 0.0) v_start = record.V;
    v_peak = std::max(v_peak, record.V);
    if (d->time > end_time - 1.0) late_v_max = std::max(late_v_max, record.V);
    v_end = record.V;
    const double pelvis_z = d->xpos[3 * map.pelvis_body + 2];
    min_pelvis = std::min(min_pelvis, pelvis_z);
    max_left_tilt = std::max(max_left_tilt, SoleTilt(d, left_site));
    max_left_slip =
        std::max(max_left_slip, (SolePosition(d, left_site) - left_start).head<2>().norm());
    if (pelvis_z < 0.8 || !OnlyFeetTouch(m, d, left_foot, right_foot)) {
      up = false;
      break;
    }
    time_up = d->time;
  }
  const double lift = SolePosition(d, right_site).z() - right_start.z();
  const double right_force = NormalForce(m, d, right_foot);
  std::printf(
      "closed loop: up %.3f s of %.1f, ticks %d, QP failures %d, max |u| %.1f N.m, lift-off at"
      " %.3f s, touchdowns %d\n"
      "  V start %.3g, V peak %.3g, V end %.3g, max V over the last 1 s %.3g, largest output"
      " error at the end %.2g rad\n"
      "  right sole lifted %.1f mm (normal force %.1f N), left sole tilt max %.4f rad,"
      " slip max %.2f mm, min pelvis height %.3f m\n",
      time_up, end_time, ticks, failures, max_torque, liftoff_time, touchdowns, v_start, v_peak,
      v_end, late_v_max,
      loop.controller()
          .output_dynamics()
          ->eta.segment(1, OutputCount(Domain::kSingleSupport))
          .cwiseAbs()
          .maxCoeff(),
      1e3 * lift, right_force, max_left_tilt, 1e3 * max_left_slip, min_pelvis);

  ASSERT_TRUE(up) << "fell at t = " << d->time;
  EXPECT_GE(time_up, end_time - 2 * testing::WeightShiftLoop::kControlPeriod);
  EXPECT_EQ(failures, 0);
  // The QP's own torques, before the clamp to the limits, were inside them.
  EXPECT_LE(max_torque_excess, 1e-6);
  // The trailing foot unloaded during the weight shift (the ds→ss guard fired) and never
  // came down again; it is in the air by a few cm and carries no load.
  EXPECT_GT(liftoff_time, 0.5);
  EXPECT_LT(liftoff_time, spec.shift_time + 0.1);
  EXPECT_EQ(touchdowns, 0);
  EXPECT_GT(lift, 0.02);
  EXPECT_LT(right_force, 1e-6);
  // The stance foot stays flat and in place.
  EXPECT_LT(max_left_tilt, 0.02);
  EXPECT_LT(max_left_slip, 0.005);
  // V converges: after the lift-off transient it decays to a fifth or less (it settles at
  // 0.12 of the peak with 1 ms physics, 0.04 with 0.5 ms), and at the end every
  // relative-degree-2 output is within 5 mrad of its desired value.
  EXPECT_LT(late_v_max, 0.2 * v_peak);
  EXPECT_LT(v_end, 0.2 * v_peak);
  const OutputDynamics* tracking = loop.controller().output_dynamics();
  ASSERT_NE(tracking, nullptr);
  EXPECT_LT(tracking->eta.segment(1, tracking->n2).cwiseAbs().maxCoeff(), 5e-3);
}

// One CLF-ECBF-QP solve with the step barriers on a real single-support state (the foot
// lifted by the closed loop above) and a stepping window ahead: the solution is optimal and
// satisfies, checked independently from the constrained dynamics, every ECBF condition
// Ḃ + (γd − δγ)B ≥ 0 (eqs. (16), (25)), the relaxed CLF condition (10), the torque bounds
// and the stance foot's contact admissibility.
// A real single-support state (the left foot stands, the right foot lifted by the closed
// loop above, at 3 s): its constrained dynamics (stance sole and swing spring held) and
// output dynamics.
struct SingleSupportState {
  SingleSupportState()
      : m(loop.model()),
        state(AdvanceToSingleSupport(loop)),
        single_support(m->nv, m->nu, 7),
        dynamics(Solve(loop.map(), state, &single_support)),
        constraints(loop.map()),
        actual(constraints.MakeOutputs()),
        tracker(loop.reference(), m->nv, m->nu, 0.15),
        outputs(Track(constraints, state, dynamics, &actual, &tracker)) {}

  static const RobotState& AdvanceToSingleSupport(testing::WeightShiftLoop& loop) {
    TickRecord record;
    while (loop.data()->time < 3.0) loop.Step(&record);
    return loop.controller().state();
  }
  static const ConstrainedDynamicsResult& Solve(const JointMap& map, const RobotState& state,
                                                ConstrainedDynamics* single_support) {
    Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(7, state.qvel.size());
    Eigen::VectorXd jdot_qdot = Eigen::VectorXd::Zero(7);
    jacobian.topRows<6>() = state.left_sole.jacobian;
    jacobian(6, map.dof[kRightSpring]) = 1.0;
    jdot_qdot.head<6>() = state.left_sole.jdot_qdot;
    return single_support->Solve(state.dynamics, jacobian, jdot_qdot);
  }
  static const OutputDynamics& Track(const VirtualConstraints& constraints, const RobotState& state,
                                     const ConstrainedDynamicsResult& dynamics,
                                     ActualOutputs* actual, OutputTracker* tracker) {
    constraints.Evaluate(state, Domain::kSingleSupport, Foot::kLeft, actual);
    return tracker->Update(Domain::kSingleSupport, true, state.time, 2.0, *actual, state.qvel,
                           dynamics);
  }

  testing::WeightShiftLoop loop;
  const mjModel* m;
  const RobotState& state;
  ConstrainedDynamics single_support;
  const ConstrainedDynamicsResult& dynamics;
  VirtualConstraints constraints;
  ActualOutputs actual;
  OutputTracker tracker;
  const OutputDynamics& outputs;
};

TEST(ClfEcbfQp, BarrierClfAndContactRowsHoldAtTheQpSolution) {
  const SingleSupportState ss;
  ASSERT_EQ(ss.loop.context().domain, Domain::kSingleSupport);
  ASSERT_TRUE(ss.dynamics.ok);
  const mjModel* m = ss.m;
  const RobotState& state = ss.state;
  const ConstrainedDynamicsResult& dynamics = ss.dynamics;
  const OutputDynamics& outputs = ss.outputs;

  const Eigen::Matrix3d to_swing = SwingCoordinateMatrix(0.0, false);
  SwingKinematics swing(m->nu);
  ComputeSwingKinematics(state.left_sole, state.right_sole, to_swing, state.qvel, dynamics, &swing);
  StepWindow window;  // the nominal step ahead of the stance foot
  const StepBarriers barriers(window, SwingStart{swing.p.x(), swing.p.y()});

  ClfEcbfQpSettings settings;
  ClfEcbfQp qp(m->nu, settings);
  QpContacts contacts;
  contacts.feet = 1;
  contacts.rotation[0] = state.left_sole.rotation;
  contacts.min_normal_force[0] = 20.0;
  const ClfEcbfQpResult& result =
      qp.Solve(Domain::kSingleSupport, outputs, dynamics, contacts, &barriers, &swing);
  ASSERT_EQ(result.status, QpStatus::kOptimal);
  ASSERT_FALSE(result.fallback);
  const Eigen::VectorXd& u = result.u;
  EXPECT_LE(result.torque_excess, 1e-6);  // the solution itself, before the clamp

  // ECBF rows, from p̈ = drift + input·u.
  const Eigen::Vector3d p_ddot = swing.p_ddot_drift + swing.p_ddot_input * u;
  const StepBarrierValues values = barriers.Evaluate(swing.p);
  const double gamma = settings.ecbf.gamma - result.delta_gamma;
  EXPECT_GE(gamma, -1e-9);
  for (size_t i = 0; i < 4; ++i) {
    const BarrierValue& h = values[i];
    EXPECT_GT(h.value, 0.0) << "h" << i + 1;
    const double h_dot = h.gradient.dot(swing.p_dot);
    const double h_ddot = h.gradient.dot(p_ddot) + swing.p_dot.dot(h.hessian * swing.p_dot);
    const double barrier = h_dot + settings.ecbf.beta * h.value;  // eq. (15)
    EXPECT_NEAR(result.B[i], barrier, 1e-12);
    EXPECT_GE(h_ddot + settings.ecbf.beta * h_dot + gamma * barrier, -1e-6) << "B" << i + 1;
  }

  // CLF row (10) with its relaxation δ.
  const ResClf& clf = qp.clf(Domain::kSingleSupport);
  const Eigen::VectorXd mu = outputs.A * u + outputs.drift;
  const double v_dot = clf.LieF(outputs.eta) + clf.LieG(outputs.eta).dot(mu);
  EXPECT_NEAR(result.V, clf.Value(outputs.eta), 1e-12);
  EXPECT_LE(v_dot, -(clf.rate / clf.epsilon) * result.V + result.delta + 1e-6);

  // The stance sole's predicted wrench is admissible.
  const Eigen::VectorXd lambda = dynamics.force_offset + dynamics.force_gain * u;
  const Eigen::Vector3d f = state.left_sole.rotation.transpose() * lambda.head<3>();
  const Eigen::Vector3d moment = state.left_sole.rotation.transpose() * lambda.segment<3>(3);
  const ContactLimits& c = settings.contact;
  EXPECT_GE(f.z(), 20.0 - 1e-6);
  EXPECT_LE(std::abs(f.x()), c.friction * f.z() + 1e-6);
  EXPECT_LE(std::abs(f.y()), c.friction * f.z() + 1e-6);
  EXPECT_LE(std::abs(moment.y()), c.cop_half_length * f.z() + 1e-6);
  EXPECT_LE(std::abs(moment.x()), c.cop_half_width * f.z() + 1e-6);
  EXPECT_LE(std::abs(moment.z()), c.yaw_moment_arm * f.z() + 1e-6);
}

// The ECBF rows bind on the same state: the swing sole placed 2 cm inside the window's
// wmax wall (h3 = 2 cm, eq. (36)) and moving toward it at 0.35 m/s (the rows read the
// swing kinematics they are given), so B3 = ḣ3 + βh3 = 0.05 m/s and Ḃ3 + γd·B3 ≥ 0 needs
// the sole to brake at ḧ3 ≥ 6 m/s², which the solution without the barrier rows does not
// do. With them every Ḃ + γB ≥ 0 holds at γ = γd − δγ, δγ inside its bounds (γmax = 2γd
// here, so δγ cannot take the whole correction), and a barrier row is active.
TEST(ClfEcbfQp, EcbfRowsBrakeASwingSoleHeadingForItsWindowEdge) {
  const SingleSupportState ss;
  ASSERT_TRUE(ss.dynamics.ok);
  const mjModel* m = ss.m;
  const RobotState& state = ss.state;
  SwingKinematics swing(m->nu);
  ComputeSwingKinematics(state.left_sole, state.right_sole, SwingCoordinateMatrix(0.0, false),
                         state.qvel, ss.dynamics, &swing);
  const StepBarriers barriers(StepWindow{}, SwingStart{swing.p.x(), swing.p.y()});

  // 2 cm inside O3 toward the window's middle length, 2 cm up, moving out along ∇h3.
  const double h3 = 0.02, speed = 0.35;
  const BarrierCircle& o3 = barriers.circle(2);
  const double lf = 0.5 * (barriers.window().length_min + barriers.window().length_max);
  const double reach = o3.radius - h3;
  swing.p = Eigen::Vector3d(
      lf, o3.center.y() + std::sqrt(reach * reach - std::pow(lf - o3.center.x(), 2)), 0.02);
  const StepBarrierValues at = barriers.Evaluate(swing.p);
  ASSERT_NEAR(at[2].value, h3, 1e-9);
  swing.p_dot = -speed * at[2].gradient.normalized();
  for (size_t i = 0; i < 4; ++i) ASSERT_GT(at[i].value, 0.0) << "h" << i + 1;

  ClfEcbfQpSettings settings;
  settings.ecbf.gamma_max = 2.0 * settings.ecbf.gamma;
  const EcbfParams& ecbf = settings.ecbf;
  ClfEcbfQp qp(m->nu, settings);
  QpContacts contacts;
  contacts.feet = 1;
  contacts.rotation[0] = state.left_sole.rotation;
  contacts.position[0] = state.left_sole.position;
  contacts.min_normal_force[0] = 20.0;
  // Ḃ + γB of barrier i under torques u, from p̈ = drift + input·u (eqs. (15), (16)).
  const auto condition = [&](size_t i, const Eigen::VectorXd& u, double gamma) {
    const BarrierValue& h = at[i];
    const Eigen::Vector3d p_ddot = swing.p_ddot_drift + swing.p_ddot_input * u;
    const double h_dot = h.gradient.dot(swing.p_dot);
    const double h_ddot = h.gradient.dot(p_ddot) + swing.p_dot.dot(h.hessian * swing.p_dot);
    return h_ddot + ecbf.beta * h_dot + gamma * (h_dot + ecbf.beta * h.value);
  };

  const Eigen::VectorXd free_u =
      qp.Solve(Domain::kSingleSupport, ss.outputs, ss.dynamics, contacts, nullptr, nullptr).u;
  ASSERT_LT(condition(2, free_u, ecbf.gamma), -1.0) << "the state does not need the rows";

  const ClfEcbfQpResult& kept =
      qp.Solve(Domain::kSingleSupport, ss.outputs, ss.dynamics, contacts, &barriers, &swing);
  ASSERT_EQ(kept.status, QpStatus::kOptimal);
  ASSERT_FALSE(kept.fallback);
  EXPECT_GE(kept.delta_gamma, ecbf.gamma - ecbf.gamma_max - 1e-9);
  EXPECT_LE(kept.delta_gamma, ecbf.gamma + 1e-9);
  const double gamma = ecbf.gamma - kept.delta_gamma;
  std::printf(
      "h3 = %.3f m, B3 = %.3f m/s: Ḃ3 + γB3 = %.2f m/s² without the rows, %.2g with"
      " them (δγ = %.2f /s, %d active)\n",
      at[2].value, at[2].gradient.dot(swing.p_dot) + ecbf.beta * at[2].value,
      condition(2, free_u, ecbf.gamma), condition(2, kept.u, gamma), kept.delta_gamma,
      kept.barriers_active);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_GE(condition(i, kept.u, gamma), -1e-6) << "Ḃ + γB of h" << i + 1;
  }
  EXPECT_GE(kept.barriers_active, 1);
  EXPECT_LE(kept.torque_excess, 1e-6);
}

// The joint-limit rows on the same state: the swing knee given a lower limit 1 cm below
// where it is and a velocity of 2 rad/s toward it (the row reads the velocity it is
// given) needs ḧ ≥ 40 − 1 rad/s², which the solution without the rows does not have;
// with them it holds and every other row still does. A joint farther from its limit than
// the activation distance changes nothing.
TEST(ClfEcbfQp, JointLimitRowsKeepTheirBarrierConditionAtTheQpSolution) {
  const SingleSupportState ss;
  ASSERT_TRUE(ss.dynamics.ok);
  const mjModel* m = ss.m;
  const ConstrainedDynamicsResult& dynamics = ss.dynamics;
  const int dof = ss.loop.map().dof[kRightKneePitch];
  const double q = ss.state.qpos(ss.loop.map().qpos[kRightKneePitch]);

  ClfEcbfQpSettings settings;
  ClfEcbfQp qp(m->nu, settings);
  QpContacts contacts;
  contacts.feet = 1;
  contacts.rotation[0] = ss.state.left_sole.rotation;
  contacts.position[0] = ss.state.left_sole.position;
  contacts.min_normal_force[0] = 20.0;
  const Eigen::VectorXd free_u =
      qp.Solve(Domain::kSingleSupport, ss.outputs, dynamics, contacts, nullptr, nullptr).u;

  const JointLimitParams& p = settings.joint_limits;
  const double h = 0.01, h_dot = -2.0;
  const auto condition = [&](const Eigen::VectorXd& u) {
    const double h_ddot = dynamics.qacc_offset(dof) + dynamics.qacc_gain.row(dof).dot(u);
    return h_ddot + (p.beta + p.gamma) * h_dot + p.beta * p.gamma * h;
  };
  ASSERT_LT(condition(free_u), -1.0);

  JointLimits limits;
  limits.count = 1;
  limits.joints[0] = {dof, q, h_dot, q - h, q + 10.0};
  const ClfEcbfQpResult& kept =
      qp.Solve(Domain::kSingleSupport, ss.outputs, dynamics, contacts, nullptr, nullptr, &limits);
  ASSERT_EQ(kept.status, QpStatus::kOptimal);
  EXPECT_GE(condition(kept.u), -1e-6);
  const Eigen::VectorXd lambda = dynamics.force_offset + dynamics.force_gain * kept.u;
  EXPECT_GE((ss.state.left_sole.rotation.transpose() * lambda.head<3>()).z(), 20.0 - 1e-6);

  limits.joints[0] = {dof, q, h_dot, q - (p.activation + 0.01), q + 10.0};
  const ClfEcbfQpResult& far =
      qp.Solve(Domain::kSingleSupport, ss.outputs, dynamics, contacts, nullptr, nullptr, &limits);
  ASSERT_EQ(far.status, QpStatus::kOptimal);
  EXPECT_LT((far.u - free_u).cwiseAbs().maxCoeff(), 1e-6);
}

// With the centre-of-mass outputs released (ReleaseCentreOfMassOutputs) and the stance
// sole's centre of pressure tracked, the QP's predicted wrench puts the centre of
// pressure at each target inside the sole, and the released rows no longer enter V.
TEST(ClfEcbfQp, TrackedCentreOfPressureIsWhereTheSoleWrenchActs) {
  const SingleSupportState ss;
  ASSERT_EQ(ss.loop.context().domain, Domain::kSingleSupport);
  ASSERT_TRUE(ss.dynamics.ok);
  const mjModel* m = ss.m;
  const RobotState& state = ss.state;
  const ConstrainedDynamicsResult& dynamics = ss.dynamics;
  const OutputDynamics& outputs = ss.outputs;
  OutputDynamics released(outputs.n2, m->nu);
  ReleaseCentreOfMassOutputs(outputs, &released);
  EXPECT_EQ(released.A.row(0).norm(), 0.0);
  EXPECT_EQ(released.A.row(1 + kStanceAnkleRoll).norm(), 0.0);
  EXPECT_EQ(released.A.row(1 + kStanceKnee), outputs.A.row(1 + kStanceKnee));

  ClfEcbfQp qp(m->nu);
  for (const Eigen::Vector2d& target :
       {Eigen::Vector2d(0.03, -0.01), Eigen::Vector2d(-0.04, 0.015)}) {
    QpContacts contacts;
    contacts.feet = 1;
    contacts.rotation[0] = state.left_sole.rotation;
    contacts.position[0] = state.left_sole.position;
    contacts.min_normal_force[0] = 20.0;
    contacts.track_cop = true;
    contacts.cop = target;
    contacts.cop_weight = 1.0;
    const ClfEcbfQpResult& result =
        qp.Solve(Domain::kSingleSupport, released, dynamics, contacts, nullptr, nullptr);
    ASSERT_EQ(result.status, QpStatus::kOptimal);
    const Eigen::VectorXd lambda = dynamics.force_offset + dynamics.force_gain * result.u;
    const Eigen::Vector3d f = state.left_sole.rotation.transpose() * lambda.head<3>();
    const Eigen::Vector3d moment = state.left_sole.rotation.transpose() * lambda.segment<3>(3);
    // A pressure resultant f_z at (px, py) has sole-frame moment (py f_z, −px f_z).
    EXPECT_NEAR(-moment.y() / f.z(), target.x(), 1e-3);
    EXPECT_NEAR(moment.x() / f.z(), target.y(), 1e-3);
  }
}

// In double support the tracked centre of pressure is that of both soles together: with
// the centre-of-mass outputs released, the predicted wrenches' net moment about each
// target between the feet has no horizontal part (to 1 mm of lever on the total weight).
// The passive springs fix each sole's normal force at an instant, so the targets are
// ones each sole's own centre of pressure can reach: measured, halfway into the weight
// shift the net one reaches 32–66 % of the way from the left sole to the right.
TEST(ClfEcbfQp, TrackedCentreOfPressureInDoubleSupportIsWhereBothSolesWrenchesAct) {
  testing::WeightShiftLoop loop;
  TickRecord record;
  while (loop.data()->time < 0.5) loop.Step(&record);
  ASSERT_EQ(loop.context().domain, Domain::kDoubleSupport);
  const mjModel* m = loop.model();
  const RobotState& state = loop.controller().state();
  ConstrainedDynamics double_support(m->nv, m->nu, 12);
  const ConstrainedDynamicsResult& dynamics =
      double_support.Solve(state.dynamics, state.left_sole, state.right_sole);
  ASSERT_TRUE(dynamics.ok);
  VirtualConstraints constraints(loop.map());
  ActualOutputs actual = constraints.MakeOutputs();
  constraints.Evaluate(state, Domain::kDoubleSupport, Foot::kLeft, &actual);
  OutputTracker tracker(loop.reference(), m->nv, m->nu, 0.15);
  const OutputDynamics& outputs =
      tracker.Update(Domain::kDoubleSupport, true, state.time, 0.0, actual, state.qvel, dynamics);
  OutputDynamics released(outputs.n2, m->nu);
  ReleaseCentreOfMassOutputs(outputs, &released);

  ClfEcbfQp qp(m->nu);
  const Eigen::Vector3d left = state.left_sole.position, right = state.right_sole.position;
  for (const Eigen::Vector2d& at :
       {Eigen::Vector2d(0.4, 0.02), Eigen::Vector2d(0.5, -0.03), Eigen::Vector2d(0.6, 0.0)}) {
    // at: the share of the way from the left sole to the right, and a forward offset [m]
    const double share = at.x();
    const Eigen::Vector3d target =
        left + share * (right - left) + Eigen::Vector3d(at.y(), 0.0, 0.0);
    QpContacts contacts;
    contacts.feet = 2;
    contacts.rotation = {state.left_sole.rotation, state.right_sole.rotation};
    contacts.position = {left, right};
    contacts.track_cop = true;
    contacts.cop = (state.left_sole.rotation.transpose() * (target - left)).head<2>();
    contacts.cop_weight = 1.0;
    const ClfEcbfQpResult& result =
        qp.Solve(Domain::kDoubleSupport, released, dynamics, contacts, nullptr, nullptr);
    ASSERT_EQ(result.status, QpStatus::kOptimal) << share;
    const Eigen::VectorXd lambda = dynamics.force_offset + dynamics.force_gain * result.u;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    double normal = 0.0;
    for (int foot = 0; foot < 2; ++foot) {
      const Eigen::Vector3d f = lambda.segment<3>(6 * foot);
      moment += lambda.segment<3>(6 * foot + 3) + (contacts.position[foot] - target).cross(f);
      normal += f.z();
    }
    EXPECT_GT(normal, 0.5 * mj_getTotalmass(m) * -m->opt.gravity[2]) << share;
    EXPECT_LT(std::abs(moment.x()), 1e-3 * normal) << share;
    EXPECT_LT(std::abs(moment.y()), 1e-3 * normal) << share;
  }
}

// The Jacobians and J̇q̇ of the virtual constraints (both domains, both stance feet) equal
// central differences along q(t) = q ⊕ t q̇ (for which q̈ = 0): dy/dt = J q̇ and
// d(J q̇)/dt = J̇q̇.
TEST(VirtualConstraints, OutputJacobianAndJdotQdotMatchFiniteDifferences) {
  ModelPtr model = LoadModel(DefaultModelPath());
  const mjModel* m = model.get();
  DataPtr data = MakeData(m);
  mjData* d = data.get();
  const JointMap map = MakeJointMap(m);
  MujocoAdapter adapter(m);
  RobotState state = adapter.MakeState();
  VirtualConstraints constraints(map);
  ActualOutputs plus = constraints.MakeOutputs(), minus = constraints.MakeOutputs(),
                at = constraints.MakeOutputs();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double step = 1e-5;

  const auto evaluate = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& v, Domain dom,
                            Foot side, ActualOutputs* out) {
    Eigen::Map<Eigen::VectorXd>(d->qpos, m->nq) = q;
    Eigen::Map<Eigen::VectorXd>(d->qvel, m->nv) = v;
    mj_forward(m, d);
    adapter.Update(d, &state);
    constraints.Evaluate(state, dom, side, out);
  };
  double worst_jacobian = 0.0, worst_jdot = 0.0;
  for (int trial = 0; trial < 6; ++trial) {
    ResetToKeyframe(m, d, "stand");
    Eigen::VectorXd q = Eigen::Map<Eigen::VectorXd>(d->qpos, m->nq);
    for (int j = 0; j < kJointCount; ++j) q(map.qpos[static_cast<size_t>(j)]) += 0.3 * unit(rng);
    Eigen::Quaterniond orientation(1.0, 0.2 * unit(rng), 0.2 * unit(rng), 0.2 * unit(rng));
    orientation.normalize();
    q.segment<4>(3) << orientation.w(), orientation.x(), orientation.y(), orientation.z();
    Eigen::VectorXd v(m->nv);
    for (int i = 0; i < m->nv; ++i) v(i) = unit(rng);
    const Domain dom = trial % 2 ? Domain::kSingleSupport : Domain::kDoubleSupport;
    const Foot side = trial % 4 < 2 ? Foot::kLeft : Foot::kRight;

    Eigen::VectorXd q_plus = q, q_minus = q;
    mj_integratePos(m, q_plus.data(), v.data(), step);
    mj_integratePos(m, q_minus.data(), v.data(), -step);
    evaluate(q, v, dom, side, &at);
    evaluate(q_plus, v, dom, side, &plus);
    const double hip_plus = plus.hip_position;
    const Eigen::VectorXd y_plus = plus.value.head(at.count);
    const Eigen::VectorXd rate_plus = plus.jacobian.topRows(at.count) * v;
    evaluate(q_minus, v, dom, side, &minus);
    const Eigen::VectorXd y_minus = minus.value.head(at.count);
    const Eigen::VectorXd rate_minus = minus.jacobian.topRows(at.count) * v;

    const Eigen::VectorXd analytic_rate = at.jacobian.topRows(at.count) * v;
    const Eigen::VectorXd numeric_rate = (y_plus - y_minus) / (2 * step);
    const double scale = std::max(1.0, analytic_rate.cwiseAbs().maxCoeff());
    worst_jacobian =
        std::max(worst_jacobian, (analytic_rate - numeric_rate).cwiseAbs().maxCoeff() / scale);
    EXPECT_NEAR(at.hip_jacobian.dot(v), (hip_plus - minus.hip_position) / (2 * step), 1e-6);
    const Eigen::VectorXd numeric_jdot = (rate_plus - rate_minus) / (2 * step);
    const double jdot_scale = std::max(1.0, numeric_jdot.cwiseAbs().maxCoeff());
    worst_jdot =
        std::max(worst_jdot,
                 (at.jdot_qdot.head(at.count) - numeric_jdot).cwiseAbs().maxCoeff() / jdot_scale);
  }
  std::printf("virtual constraints: worst J q̇ error %.3g, worst J̇q̇ error %.3g (relative)\n",
              worst_jacobian, worst_jdot);
  EXPECT_LT(worst_jacobian, 1e-6);
  EXPECT_LT(worst_jdot, 1e-6);
}

// Relabelling: the outputs of a right-stance state equal those of its mirror image with
// a left stance foot.
TEST(VirtualConstraints, RightStanceOutputsEqualMirroredLeftStanceOutputs) {
  ModelPtr model = LoadModel(DefaultModelPath());
  const mjModel* m = model.get();
  DataPtr data = MakeData(m);
  mjData* d = data.get();
  const JointMap map = MakeJointMap(m);
  MujocoAdapter adapter(m);
  RobotState state = adapter.MakeState();
  VirtualConstraints constraints(map);
  ActualOutputs right = constraints.MakeOutputs(), left = constraints.MakeOutputs();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-0.3, 0.3);
  ResetToKeyframe(m, d, "stand");
  for (int j = 0; j < kJointCount; ++j) d->qpos[map.qpos[static_cast<size_t>(j)]] += unit(rng);
  mj_forward(m, d);
  adapter.Update(d, &state);
  constraints.Evaluate(state, Domain::kSingleSupport, Foot::kRight, &right);
  // Mirror: swap the legs, negate roll and yaw joints and the base's y, qx, qz.
  Eigen::VectorXd q = Eigen::Map<Eigen::VectorXd>(d->qpos, m->nq), mirrored = q;
  for (int j = 0; j < kJointCount; ++j) {
    const Joint joint = static_cast<Joint>(j);
    Joint image = joint;
    if (j >= kLeftHipYaw && j < kRightHipYaw) image = static_cast<Joint>(j + kLegJointCount);
    if (j >= kRightHipYaw) image = static_cast<Joint>(j - kLegJointCount);
    const std::string name = kJointNames[static_cast<size_t>(j)];
    const double sign =
        name.find("roll") != std::string::npos || name.find("yaw") != std::string::npos ? -1.0
                                                                                        : 1.0;
    mirrored(map.qpos[static_cast<size_t>(image)]) = sign * q(map.qpos[static_cast<size_t>(joint)]);
  }
  mirrored(1) = -q(1);
  mirrored(4) = -q(4);
  mirrored(6) = -q(6);
  Eigen::Map<Eigen::VectorXd>(d->qpos, m->nq) = mirrored;
  mj_forward(m, d);
  adapter.Update(d, &state);
  constraints.Evaluate(state, Domain::kSingleSupport, Foot::kLeft, &left);
  EXPECT_LT((left.value - right.value).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(left.hip_position, right.hip_position, 1e-12);
}

}  // namespace
}  // namespace stonewalk
