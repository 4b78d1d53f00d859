#include "sim/mujoco_adapter.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "test_models.h"

namespace stonewalk {
namespace {

using testing::DataPtr;
using testing::ModelPtr;

// Relative error: ‖actual − expected‖∞ / max(1, ‖expected‖∞).
double RelativeError(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected) {
  return (actual - expected).cwiseAbs().maxCoeff() /
         std::max(1.0, expected.cwiseAbs().maxCoeff());
}

std::vector<const FrameKinematics*> Frames(const RobotState& state) {
  return {&state.left_sole, &state.right_sole, &state.pelvis, &state.left_hip,
          &state.right_hip};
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
      const std::vector<FrameKinematics> plus = {
          probe_state_.left_sole, probe_state_.right_sole, probe_state_.pelvis,
          probe_state_.left_hip, probe_state_.right_hip};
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
      const Eigen::Matrix<double, 6, 1> numeric =
          (plus[f] - minus[f]->jacobian * v) / (2 * step);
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
  std::printf("[%s] worst M q̈ + bias vs mj_inverse relative error %.3g\n",
              GetParam().c_str(), worst);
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
    const Eigen::VectorXd actuator =
        Eigen::Map<Eigen::VectorXd>(data_->qfrc_actuator, model_->nv);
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
  Eigen::VectorXd generalized = Eigen::VectorXd::Zero(model_->nv);
  for (const auto& [sole, contact] : {std::pair{&state_.left_sole, &state_.left_contact},
                                      std::pair{&state_.right_sole, &state_.right_contact}}) {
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
              GetParam().c_str(), error, state_.left_contact.force.z(),
              state_.right_contact.force.z());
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
