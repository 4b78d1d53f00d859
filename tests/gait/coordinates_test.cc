#include "gait/coordinates.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "gait/gait_outputs.h"
#include "gait/impact.h"
#include "gait/robot_evaluator.h"
#include "model/model.h"
#include "model/symmetry.h"

namespace stonewalk::gait {
namespace {

class GaitRobot : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = LoadGaitModel(DefaultModelPath());
    map_ = MakeJointMap(model_.get());
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int i = 0; i < kCoordinates; ++i) {
      q_[i] = 0.3 * unit(rng);
      rate_[i] = unit(rng);
      acc_[i] = 2.0 * unit(rng);
    }
    q_[2] = 1.0;
    for (Joint spring : {kLeftSpring, kRightSpring}) q_[CoordinateOf(spring)] = 0.01;
  }
  ModelPtr model_;
  JointMap map_;
  Coordinates q_, rate_, acc_;
};

TEST_F(GaitRobot, CoordinatesRoundTripThroughMujoco) {
  const Eigen::VectorXd qpos = ToQpos(map_, q_);
  EXPECT_NEAR(qpos.segment<4>(map_.root_qpos + 3).norm(), 1.0, 1e-14);
  EXPECT_LT((FromQpos(map_, qpos) - q_).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((FromQvel(map_, qpos, ToQvel(map_, q_, rate_)) - rate_).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(GaitRobot, QvelIsTheQuaternionRateAndQaccItsDerivative) {
  // Along c(t) = q + t·rate + t²/2·acc, MuJoCo's integration of qvel must reproduce qpos(t),
  // and qacc must be the derivative of qvel.
  const double dt = 1e-6;
  auto at = [&](double t) { return Coordinates(q_ + t * rate_ + 0.5 * t * t * acc_); };
  auto rate_at = [&](double t) { return Coordinates(rate_ + t * acc_); };
  Eigen::VectorXd qpos = ToQpos(map_, at(0.0));
  const Eigen::VectorXd qvel = ToQvel(map_, at(0.0), rate_at(0.0));
  Eigen::VectorXd next = qpos;
  mj_integratePos(model_.get(), next.data(), qvel.data(), dt);
  EXPECT_LT((next - ToQpos(map_, at(dt))).cwiseAbs().maxCoeff(), 1e-10);
  const Eigen::VectorXd derivative =
      (ToQvel(map_, at(dt), rate_at(dt)) - ToQvel(map_, at(-dt), rate_at(-dt))) / (2 * dt);
  EXPECT_LT((derivative - ToQacc(map_, at(0.0), rate_at(0.0), acc_)).cwiseAbs().maxCoeff(), 1e-6);
}

TEST_F(GaitRobot, RelabellingTwiceIsTheIdentityShiftedByTwoSteps) {
  const double length = 0.366, width = 0.233;
  const Coordinates once = RelabelPosition(map_, q_, length, width);
  const Coordinates twice = RelabelPosition(map_, once, length, width);
  Coordinates expected = q_;
  expected[0] -= 2 * length;
  EXPECT_LT((twice - expected).cwiseAbs().maxCoeff(), 1e-12);
  const Coordinates rate_twice = RelabelRate(map_, once, RelabelRate(map_, q_, rate_));
  EXPECT_LT((rate_twice - rate_).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(GaitRobot, RelabellingMapsTheRightSoleOntoTheLeftOne) {
  RobotEvaluator robot(model_.get());
  const Coordinates zero = Coordinates::Zero();
  const Eigen::Vector3d right = robot.Evaluate(q_.data(), zero.data()).right_sole.position;
  const Coordinates relabelled = RelabelPosition(map_, q_, right.x(), -right.y());
  const Eigen::Vector3d left = robot.Evaluate(relabelled.data(), zero.data()).left_sole.position;
  EXPECT_LT((left - Eigen::Vector3d(0.0, 0.0, right.z())).norm(), 1e-12);
}

TEST_F(GaitRobot, PlasticImpactStopsBothSolesAndLosesEnergy) {
  RobotEvaluator robot(model_.get());
  const RobotState& s = robot.Evaluate(q_.data(), rate_.data());
  Eigen::MatrixXd j(12, model_->nv);
  j << s.left_sole.jacobian, s.right_sole.jacobian;
  const ImpactResult impact = PlasticImpact(s.dynamics.M, j, s.qvel);
  EXPECT_LT((j * impact.qvel_plus).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((s.dynamics.M * (impact.qvel_plus - s.qvel) - j.transpose() * impact.impulse)
                .cwiseAbs()
                .maxCoeff(),
            1e-9);
  const double before = 0.5 * s.qvel.dot(s.dynamics.M * s.qvel);
  const double after = 0.5 * impact.qvel_plus.dot(s.dynamics.M * impact.qvel_plus);
  EXPECT_LT(after, before);
}

TEST_F(GaitRobot, OutputRatesAreTheTimeDerivativesOfTheOutputs) {
  RobotEvaluator robot(model_.get());
  const LegGeometry leg = ReadLegGeometry(model_.get());
  EXPECT_NEAR(leg.thigh, 0.44, 1e-12);
  EXPECT_NEAR(leg.ankle, 0.10, 1e-12);
  const double dt = 1e-6;
  Eigen::VectorXd y, ydot, y_plus, y_minus, unused;
  const Coordinates plus = q_ + dt * rate_, minus = q_ - dt * rate_;
  ActualOutputs(Domain::kSingleSupport, Foot::kLeft, leg, q_, rate_,
                robot.Evaluate(q_.data(), rate_.data()), &y, &ydot);
  ActualOutputs(Domain::kSingleSupport, Foot::kLeft, leg, plus, rate_,
                robot.Evaluate(plus.data(), rate_.data()), &y_plus, &unused);
  ActualOutputs(Domain::kSingleSupport, Foot::kLeft, leg, minus, rate_,
                robot.Evaluate(minus.data(), rate_.data()), &y_minus, &unused);
  EXPECT_EQ(y.size(), kSingleSupportOutputs);
  EXPECT_LT((ydot - (y_plus - y_minus) / (2 * dt)).cwiseAbs().maxCoeff(), 1e-7);
}

}  // namespace
}  // namespace stonewalk::gait
