#include "model/mujoco_adapter.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "control/constrained_dynamics.h"
#include "core/allocation_counter.h"
#include "core/error.h"
#include "test_models.h"

namespace stonewalk {
namespace {

using testing::DataPtr;
using testing::ModelPtr;

// Relative error: ‖actual − expected‖∞ / max(1, ‖expected‖∞).
double RelativeError(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected) {
  return (actual - expected).cwiseAbs().maxCoeff() / std::max(1.0, expected.cwiseAbs().maxCoeff());
}

std::vector<const FrameKinematics*> Frames(const RobotState& state) {
  return {&state.left_sole, &state.right_sole, &state.pelvis, &state.left_hip, &state.right_hip};
}

class AdapterTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model_ = testing::LoadFromString(testing::ModelXml(GetParam()));
    ASSERT_TRUE(model_);
    data_.reset(mj_makeData(model_.get()));
    probe_.reset(mj_makeData(model_.get()));
    adapter_ = std::make_unique<MujocoAdapter>(model_.get());
    state_ = adapter_->MakeState();
    probe_state_ = adapter_->MakeState();
  }

  // Kinematics of the probe data at configuration q with velocity v.
  void ProbeAt(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    Eigen::Map<Eigen::VectorXd>(probe_->qpos, model_->nq) = q;
    Eigen::Map<Eigen::VectorXd>(probe_->qvel, model_->nv) = v;
    mj_fwdPosition(model_.get(), probe_.get());
    mj_fwdVelocity(model_.get(), probe_.get());
    adapter_->ComputeKinematics(probe_.get(), &probe_state_);
  }

  // q ⊕ (dt · v) on the configuration manifold.
  Eigen::VectorXd Integrate(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double dt) {
    Eigen::VectorXd out = q;
    mj_integratePos(model_.get(), out.data(), v.data(), dt);
    return out;
  }

  void ExpectNoWarnings() {
    for (int i = 0; i < mjNWARNING; ++i) EXPECT_EQ(data_->warning[i].number, 0) << i;
  }

  ModelPtr model_;
  DataPtr data_;
  DataPtr probe_;
  std::unique_ptr<MujocoAdapter> adapter_;
  RobotState state_;
  RobotState probe_state_;
};

TEST_P(AdapterTest, FrameJacobianMatchesFiniteDifferenceOfPose) {
  std::mt19937 rng(11);
  const int nv = model_->nv;
  const double step = 1e-6;
  double worst = 0.0;
  for (int trial = 0; trial < 5; ++trial) {
    testing::SetRandomState(model_.get(), data_.get(), &rng);
    mj_forward(model_.get(), data_.get());
    adapter_->Update(data_.get(), &state_);
    const Eigen::VectorXd q = Eigen::Map<Eigen::VectorXd>(data_->qpos, model_->nq);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nv);
    std::vector<Eigen::MatrixXd> numeric(5, Eigen::MatrixXd(6, nv));
    for (int i = 0; i < nv; ++i) {
      const Eigen::VectorXd direction = Eigen::VectorXd::Unit(nv, i);
      ProbeAt(Integrate(q, direction, step), zero);
      const std::vector<FrameKinematics> plus = {probe_state_.left_sole, probe_state_.right_sole,
                                                 probe_state_.pelvis, probe_state_.left_hip,
                                                 probe_state_.right_hip};
      ProbeAt(Integrate(q, direction, -step), zero);
      const std::vector<const FrameKinematics*> minus = Frames(probe_state_);
      for (size_t f = 0; f < plus.size(); ++f) {
        numeric[f].block<3, 1>(0, i) = (plus[f].position - minus[f]->position) / (2 * step);
        // World-frame angular velocity: R(+h) ≈ exp(2h [ω]×) R(−h).
        const Eigen::AngleAxisd relative(plus[f].rotation * minus[f]->rotation.transpose());
        numeric[f].block<3, 1>(3, i) = relative.angle() * relative.axis() / (2 * step);
      }
    }
    const std::vector<const FrameKinematics*> analytic = Frames(state_);
    for (size_t f = 0; f < analytic.size(); ++f) {
      const double error = RelativeError(analytic[f]->jacobian, numeric[f]);
      EXPECT_LT(error, 1e-6) << "frame " << f << " trial " << trial;
      worst = std::max(worst, error);
    }
  }
  std::printf("[%s] worst Jacobian relative error %.3g\n", GetParam().c_str(), worst);
}

TEST_P(AdapterTest, JacobianDerivativeTimesVelocityMatchesFiniteDifference) {
  // Along q(t) = q ⊕ t q̇ the velocity q̇ is constant (q̈ = 0), so d/dt (J q̇) = J̇ q̇.
  std::mt19937 rng(12);
  const double step = 1e-4;
  double worst = 0.0;
  for (int trial = 0; trial < 10; ++trial) {
    testing::SetRandomState(model_.get(), data_.get(), &rng);
    mj_forward(model_.get(), data_.get());
    adapter_->Update(data_.get(), &state_);
    const Eigen::VectorXd q = Eigen::Map<Eigen::VectorXd>(data_->qpos, model_->nq);
    const Eigen::VectorXd v = Eigen::Map<Eigen::VectorXd>(data_->qvel, model_->nv);
    ProbeAt(Integrate(q, v, step), v);
    std::vector<Eigen::Matrix<double, 6, 1>> plus;
    for (const FrameKinematics* frame : Frames(probe_state_)) plus.push_back(frame->jacobian * v);
    ProbeAt(Integrate(q, v, -step), v);
    const std::vector<const FrameKinematics*> minus = Frames(probe_state_);
    const std::vector<const FrameKinematics*> analytic = Frames(state_);
    for (size_t f = 0; f < analytic.size(); ++f) {
      const Eigen::Matrix<double, 6, 1> numeric = (plus[f] - minus[f]->jacobian * v) / (2 * step);
      const double error = RelativeError(analytic[f]->jdot_qdot, numeric);
      EXPECT_LT(error, 1e-6) << "frame " << f << " trial " << trial;
      worst = std::max(worst, error);
    }
  }
  std::printf("[%s] worst J̇q̇ relative error %.3g\n", GetParam().c_str(), worst);
}

TEST_P(AdapterTest, DynamicsMatchInverseDynamics) {
  // With constraints disabled, mj_inverse gives qfrc_inverse = M q̈ + C q̇ + G − passive.
  model_->opt.disableflags |= mjDSBL_CONSTRAINT;
  std::mt19937 rng(13);
  std::normal_distribution<double> normal(0.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 10; ++trial) {
    testing::SetRandomState(model_.get(), data_.get(), &rng);
    mj_forward(model_.get(), data_.get());
    adapter_->Update(data_.get(), &state_);
    Eigen::VectorXd qacc(model_->nv);
    for (int i = 0; i < model_->nv; ++i) qacc(i) = 10.0 * normal(rng);
    Eigen::Map<Eigen::VectorXd>(data_->qacc, model_->nv) = qacc;
    mj_inverse(model_.get(), data_.get());
    const Eigen::VectorXd expected = Eigen::Map<Eigen::VectorXd>(data_->qfrc_inverse, model_->nv);
    const RobotDynamics& dyn = state_.dynamics;
    const double error = RelativeError(dyn.M * qacc + dyn.bias, expected);
    EXPECT_LT(error, 1e-9);
    worst = std::max(worst, error);
    EXPECT_LT(RelativeError(dyn.M, dyn.M.transpose()), 1e-15);
  }
  ExpectNoWarnings();
  std::printf("[%s] worst M q̈ + bias vs mj_inverse relative error %.3g\n", GetParam().c_str(),
              worst);
}

TEST_P(AdapterTest, DynamicsReproduceForwardAcceleration) {
  // mj_forward solves M q̈ = B u − bias + qfrc_constraint (contacts, limits included).
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> torque(-100.0, 100.0);
  double worst = 0.0;
  for (int trial = 0; trial < 10; ++trial) {
    testing::SetRandomState(model_.get(), data_.get(), &rng);
    Eigen::VectorXd u(model_->nu);
    for (int a = 0; a < model_->nu; ++a) u(a) = data_->ctrl[a] = torque(rng);
    mj_forward(model_.get(), data_.get());
    adapter_->Update(data_.get(), &state_);
    const RobotDynamics& dyn = state_.dynamics;
    const Eigen::VectorXd qacc = Eigen::Map<Eigen::VectorXd>(data_->qacc, model_->nv);
    const Eigen::VectorXd constraint =
        Eigen::Map<Eigen::VectorXd>(data_->qfrc_constraint, model_->nv);
    const Eigen::VectorXd actuator = Eigen::Map<Eigen::VectorXd>(data_->qfrc_actuator, model_->nv);
    EXPECT_LT(RelativeError(dyn.B * u, actuator), 1e-12);
    const double error = RelativeError(dyn.M * qacc + dyn.bias, dyn.B * u + constraint);
    EXPECT_LT(error, 1e-9);
    worst = std::max(worst, error);
  }
  std::printf("[%s] worst forward-dynamics residual %.3g\n", GetParam().c_str(), worst);
}

TEST_P(AdapterTest, ContactWrenchDynamicsReproduceConstraintForce) {
  // Standing in the floor with limits off, every constraint force is a foot contact, so
  // Σ_feet J_soleᵀ [R F; R N] must equal qfrc_constraint.
  model_->opt.disableflags |= mjDSBL_LIMIT;
  testing::SetStandingState(model_.get(), data_.get(), 0.002);
  adapter_->Update(data_.get(), &state_);
  ContactWrench left, right;
  adapter_->ComputeContactWrench(data_.get(), adapter_->left_sole_site(), &left);
  adapter_->ComputeContactWrench(data_.get(), adapter_->right_sole_site(), &right);
  Eigen::VectorXd generalized = Eigen::VectorXd::Zero(model_->nv);
  for (const auto& [sole, contact] :
       {std::pair{&state_.left_sole, &left}, std::pair{&state_.right_sole, &right}}) {
    EXPECT_EQ(contact->contacts, 4);
    EXPECT_GT(contact->force.z(), 0.0);
    Eigen::Matrix<double, 6, 1> world;
    world << sole->rotation * contact->force, sole->rotation * contact->moment;
    generalized += sole->jacobian.transpose() * world;
  }
  const Eigen::VectorXd expected = Eigen::Map<Eigen::VectorXd>(data_->qfrc_constraint, model_->nv);
  const double error = RelativeError(generalized, expected);
  EXPECT_LT(error, 1e-9);
  ExpectNoWarnings();
  std::printf("[%s] contact wrench vs qfrc_constraint relative error %.3g (Fz %.1f + %.1f N)\n",
              GetParam().c_str(), error, left.force.z(), right.force.z());
}

// Random joint velocities and the base velocity that keeps `sole` still: J_base v_b =
// −J_joints v_j, with J the sole's 6 × nv Jacobian (the first 6 columns are the base's).
void HoldSoleStill(const mjModel* m, mjData* d, int sole_site, std::mt19937* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const int nv = m->nv;
  for (int i = 6; i < nv; ++i) {
    const bool slide = m->jnt_type[m->dof_jntid[i]] == mjJNT_SLIDE;
    d->qvel[i] = (slide ? 0.1 : 1.0) * normal(*rng);
  }
  mj_kinematics(m, d);
  mj_comPos(m, d);
  Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor> jacobian(6, nv);
  mj_jacSite(m, d, jacobian.data(), jacobian.data() + 3 * nv, sole_site);
  const Eigen::VectorXd joints = Eigen::Map<Eigen::VectorXd>(d->qvel + 6, nv - 6);
  const Eigen::Matrix<double, 6, 1> base =
      jacobian.leftCols<6>().fullPivLu().solve(-jacobian.rightCols(nv - 6) * joints);
  Eigen::Map<Eigen::VectorXd>(d->qvel, 6) = base;
}

TEST_P(AdapterTest, ConstrainedDynamicsKeepTheFeetStill) {
  // q̈ = a_q + B_q u satisfies J q̈ + J̇q̇ = 0 for every u (one foot and both feet), and
  // with λ = a_λ + B_λ u it solves M q̈ + H = B u + Jᵀλ (paper §II-B).
  std::mt19937 rng(15);
  std::normal_distribution<double> normal(0.0, 1.0);
  ConstrainedDynamics single(model_->nv, model_->nu, 6);
  ConstrainedDynamics both(model_->nv, model_->nu, 12);
  double worst_constraint = 0.0;
  double worst_newton = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    testing::SetRandomState(model_.get(), data_.get(), &rng);
    mj_forward(model_.get(), data_.get());
    adapter_->Update(data_.get(), &state_);
    const RobotDynamics& dyn = state_.dynamics;
    Eigen::MatrixXd stacked(12, model_->nv);
    stacked << state_.left_sole.jacobian, state_.right_sole.jacobian;
    Eigen::VectorXd stacked_jdot(12);
    stacked_jdot << state_.left_sole.jdot_qdot, state_.right_sole.jdot_qdot;
    const SoleKinematics& stance = trial % 2 ? state_.left_sole : state_.right_sole;
    const ConstrainedDynamicsResult ss = single.Solve(dyn, stance);
    const ConstrainedDynamicsResult ds = both.Solve(dyn, state_.left_sole, state_.right_sole);
    ASSERT_TRUE(ss.ok && ds.ok);
    EXPECT_EQ(ss.dropped_constraints, 0);
    EXPECT_EQ(ds.dropped_constraints, 0);
    for (int sample = 0; sample < 3; ++sample) {
      const Eigen::VectorXd u =
          100.0 * Eigen::VectorXd::NullaryExpr(model_->nu, [&] { return normal(rng); });
      const Eigen::VectorXd qacc_ss = ss.qacc_offset + ss.qacc_gain * u;
      const Eigen::VectorXd qacc_ds = ds.qacc_offset + ds.qacc_gain * u;
      const Eigen::VectorXd force_ss = ss.force_offset + ss.force_gain * u;
      const Eigen::VectorXd force_ds = ds.force_offset + ds.force_gain * u;
      // Scale of the terms that cancel in J q̈ + J̇q̇.
      const auto constraint_error = [](const Eigen::MatrixXd& J, const Eigen::VectorXd& jdot,
                                       const Eigen::VectorXd& qacc) {
        const double scale =
            1.0 + (J.cwiseAbs() * qacc.cwiseAbs()).maxCoeff() + jdot.cwiseAbs().maxCoeff();
        return (J * qacc + jdot).cwiseAbs().maxCoeff() / scale;
      };
      const auto newton_error = [&dyn, &u](const Eigen::MatrixXd& J, const Eigen::VectorXd& qacc,
                                           const Eigen::VectorXd& force) {
        return RelativeError(dyn.M * qacc + dyn.bias, dyn.B * u + J.transpose() * force);
      };
      const double e1 = constraint_error(stance.jacobian, stance.jdot_qdot, qacc_ss);
      const double e2 = constraint_error(stacked, stacked_jdot, qacc_ds);
      const double e3 = newton_error(stance.jacobian, qacc_ss, force_ss);
      const double e4 = newton_error(stacked, qacc_ds, force_ds);
      EXPECT_LT(e1, 1e-10);
      EXPECT_LT(e2, 1e-10);
      EXPECT_LT(e3, 1e-10);
      EXPECT_LT(e4, 1e-10);
      worst_constraint = std::max({worst_constraint, e1, e2});
      worst_newton = std::max({worst_newton, e3, e4});
    }
  }
  std::printf("[%s] worst J q̈ + J̇q̇ %.3g, worst Newton residual %.3g (relative)\n",
              GetParam().c_str(), worst_constraint, worst_newton);
}

// The constrained dynamics of one flat foot against MuJoCo's own forward dynamics of
// the robot re-rooted at that foot (FootRootedXml: the foot welded to the world, no
// soft constraint), on random states with the foot still and random torques: the
// joint accelerations and the contact wrench λ.
TEST(ConstrainedDynamicsTest, WeldedFootDynamicsMatchMujocoForward) {
  ModelPtr model = testing::LoadFromString(testing::DurusXml());
  ASSERT_TRUE(model);
  const mjModel* m = model.get();
  for (int i = 0; i < 6; ++i) {
    ASSERT_EQ(m->dof_armature[i], 0.0);
    ASSERT_EQ(m->dof_damping[i], 0.0);
  }
  DataPtr data(mj_makeData(m));
  MujocoAdapter adapter(m);
  RobotState state = adapter.MakeState();
  ConstrainedDynamics dynamics(m->nv, m->nu, 6);
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> torque(-100.0, 100.0);
  double worst = 0.0;
  double worst_wrench = 0.0;
  for (int trial = 0; trial < 10; ++trial) {
    const char* sole = trial % 2 ? "left_sole" : "right_sole";
    const int site = mj_name2id(m, mjOBJ_SITE, sole);
    testing::SetRandomState(m, data.get(), &rng);
    HoldSoleStill(m, data.get(), site, &rng);
    Eigen::VectorXd u(m->nu);
    for (int a = 0; a < m->nu; ++a) u(a) = torque(rng);
    mj_forward(m, data.get());
    adapter.Update(data.get(), &state);
    const SoleKinematics& stance = trial % 2 ? state.left_sole : state.right_sole;
    ASSERT_LT((stance.jacobian * state.qvel).norm(), 1e-9);
    const ConstrainedDynamicsResult& result = dynamics.Solve(state.dynamics, stance);
    ASSERT_TRUE(result.ok);
    const Eigen::VectorXd qacc = result.qacc_offset + result.qacc_gain * u;

    ModelPtr welded = testing::LoadFromString(testing::FootRootedXml(m, data.get(), sole));
    ASSERT_TRUE(welded);
    DataPtr welded_data(mj_makeData(welded.get()));
    ASSERT_EQ(welded->nv, m->nv - 6);
    ASSERT_EQ(welded->nu, m->nu);
    mju_zero(welded_data->qpos, welded->nq);
    // Joint velocities by name; the welded model's joints are ordered differently.
    std::vector<int> dof_in_original(welded->nv);
    for (int j = 0; j < welded->njnt; ++j) {
      const int original = mj_name2id(m, mjOBJ_JOINT, mj_id2name(welded.get(), mjOBJ_JOINT, j));
      ASSERT_GE(original, 0);
      dof_in_original[welded->jnt_dofadr[j]] = m->jnt_dofadr[original];
    }
    for (int i = 0; i < welded->nv; ++i) welded_data->qvel[i] = data->qvel[dof_in_original[i]];
    for (int a = 0; a < m->nu; ++a) welded_data->ctrl[a] = u(a);
    mj_forward(welded.get(), welded_data.get());
    Eigen::VectorXd expected(welded->nv), actual(welded->nv);
    for (int i = 0; i < welded->nv; ++i) {
      expected(i) = welded_data->qacc[i];
      actual(i) = qacc(dof_in_original[i]);
    }
    const double error = RelativeError(actual, expected);
    EXPECT_LT(error, 1e-6) << "trial " << trial;
    worst = std::max(worst, error);

    // λ is the wrench the world exerts on the foot, about the sole centre: in the welded
    // model that is the root body's cfrc_int (taken about the subtree centre of mass).
    mj_rnePostConstraint(welded.get(), welded_data.get());
    const char* foot_body = mj_id2name(m, mjOBJ_BODY, m->site_bodyid[site]);
    const int root = mj_name2id(welded.get(), mjOBJ_BODY, foot_body);
    ASSERT_EQ(welded->body_parentid[root], 0);
    const Eigen::Map<const Eigen::Vector3d> torque(welded_data->cfrc_int + 6 * root);
    const Eigen::Map<const Eigen::Vector3d> force(welded_data->cfrc_int + 6 * root + 3);
    const Eigen::Map<const Eigen::Vector3d> com(welded_data->subtree_com + 3 * root);
    Eigen::Matrix<double, 6, 1> expected_wrench;
    expected_wrench << force, torque + (com - stance.position).cross(force);
    const Eigen::VectorXd wrench = result.force_offset + result.force_gain * u;
    const double wrench_error = RelativeError(wrench, expected_wrench);
    EXPECT_LT(wrench_error, 1e-6) << "trial " << trial;
    worst_wrench = std::max(worst_wrench, wrench_error);
  }
  std::printf(
      "[durus] welded-foot mj_forward vs constrained dynamics, worst relative error: "
      "q̈ %.3g, λ %.3g\n",
      worst, worst_wrench);
}

TEST_P(AdapterTest, DynamicsUpdateAndConstrainedSolveDoNotAllocate) {
  // The control tick's MuJoCo-to-Eigen path: Update, then the single- and double-support
  // constrained dynamics, on sized objects.
  std::mt19937 rng(17);
  ConstrainedDynamics single(model_->nv, model_->nu, 6);
  ConstrainedDynamics both(model_->nv, model_->nu, 12);
  testing::SetStandingState(model_.get(), data_.get(), 0.002);
  adapter_->Update(data_.get(), &state_);
  single.Solve(state_.dynamics, state_.left_sole);
  both.Solve(state_.dynamics, state_.left_sole, state_.right_sole);
  long allocations = 0;
  int ok = 0;
  for (int trial = 0; trial < 20; ++trial) {
    testing::SetRandomState(model_.get(), data_.get(), &rng);
    mj_forward(model_.get(), data_.get());
    const long before = HeapAllocations();
    adapter_->Update(data_.get(), &state_);
    ok += single.Solve(state_.dynamics, state_.right_sole).ok;
    ok += both.Solve(state_.dynamics, state_.left_sole, state_.right_sole).ok;
    allocations += HeapAllocations() - before;
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(ok, 40);
  // The counter does see allocations: sizing a new state makes some.
  const long before = HeapAllocations();
  const RobotState fresh = adapter_->MakeState();
  EXPECT_GT(HeapAllocations() - before, 0);
  EXPECT_EQ(fresh.qvel.size(), model_->nv);
}

TEST_P(AdapterTest, MissingSiteIsAnInputError) {
  ModelPtr bare = testing::LoadFromString(
      "<mujoco><worldbody><body name='pelvis'><freejoint/>"
      "<geom size='0.1'/></body></worldbody></mujoco>");
  ASSERT_TRUE(bare);
  EXPECT_THROW(MujocoAdapter adapter(bare.get()), InputError);
}

INSTANTIATE_TEST_SUITE_P(Models, AdapterTest, ::testing::Values("inline", "durus"));

}  // namespace
}  // namespace stonewalk
