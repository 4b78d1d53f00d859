#include "gait/gait_problem.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "model/model.h"

namespace stonewalk::gait {
namespace {

GaitConfig CoarseConfig() {
  GaitConfig config;
  config.domains.ds_intervals = 4;
  config.domains.ss_intervals = 4;
  return config;
}

class GaitProblemTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = LoadGaitModel(DefaultModelPath()).release();
    problem_ = new GaitProblem(model_, CoarseConfig());
  }
  static void TearDownTestSuite() {
    delete problem_;
    mj_deleteModel(model_);
  }
  static mjModel* model_;
  static GaitProblem* problem_;
};
mjModel* GaitProblemTest::model_ = nullptr;
GaitProblem* GaitProblemTest::problem_ = nullptr;

TEST_F(GaitProblemTest, SparseJacobianMatchesADirectionalCentralDifference) {
  // J d against (g(x + εd) − g(x − εd)) / 2ε along a random direction: checks the block
  // differences, the probed sparsity (a missed nonzero would show) and the assembly.
  GaitProblem& p = *problem_;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::VectorXd x = p.initial_guess(), d(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    x[i] += 0.01 * p.scale()[i] * unit(rng);
    d[i] = p.scale()[i] * unit(rng);
  }
  Eigen::VectorXd values, plus, minus;
  p.Jacobian(x, &values);
  const double eps = 1e-6;
  p.Constraints(x + eps * d, &plus);
  p.Constraints(x - eps * d, &minus);
  const Eigen::VectorXd directional = (plus - minus) / (2 * eps);
  Eigen::VectorXd product = Eigen::VectorXd::Zero(p.num_constraints());
  for (int i = 0; i < p.num_nonzeros(); ++i) {
    product[p.jacobian_rows()[static_cast<size_t>(i)]] +=
        values[i] * d[p.jacobian_cols()[static_cast<size_t>(i)]];
  }
  const double error = (product - directional).cwiseAbs().maxCoeff();
  EXPECT_LT(error, 1e-5 * std::max(1.0, directional.cwiseAbs().maxCoeff()))
      << "max |Jd − Δg/2ε| = " << error;
}

TEST_F(GaitProblemTest, InitialGuessIsWithinBoundsAndCloseToPeriodic) {
  GaitProblem& p = *problem_;
  const Eigen::VectorXd& x = p.initial_guess();
  EXPECT_TRUE(((x - p.lower()).array() >= 0).all());
  EXPECT_TRUE(((p.upper() - x).array() >= 0).all());
  // The pattern is built periodic: its first ds node equals its relabelled last ss node.
  const DomainLayout& ss = p.layout(Domain::kSingleSupport);
  const NodeValues first = p.Node(x, Domain::kDoubleSupport, 0);
  const NodeValues last = p.Node(x, Domain::kSingleSupport, ss.nodes - 1);
  const Coordinates relabelled =
      RelabelPosition(p.map(), last.q, p.config().target.step_length, p.config().target.step_width);
  EXPECT_LT((relabelled - first.q).cwiseAbs().maxCoeff(), 1e-6);
}

TEST_F(GaitProblemTest, VariableNamesFollowTheLayout) {
  const GaitProblem& p = *problem_;
  const DomainLayout& ss = p.layout(Domain::kSingleSupport);
  const DomainLayout& ds = p.layout(Domain::kDoubleSupport);
  EXPECT_EQ(p.VariableName(ss.Node(4) + DomainLayout::kTorque + 2), "ss node 4 torque[2]");
  EXPECT_EQ(p.VariableName(ds.Node(0) + DomainLayout::kQdot + 7), "ds node 0 qdot[7]");
  EXPECT_EQ(p.VariableName(ds.Node(ds.nodes - 1) + ds.node_size - 1),
            "ds node " + std::to_string(ds.nodes - 1) + " wrench[11]");
  EXPECT_EQ(p.VariableName(ss.alpha + 17), "ss alpha[17]");
  EXPECT_EQ(p.VariableName(ds.phase + 1), "ds phase end");
  EXPECT_EQ(p.VariableName(p.impact_velocity() + 3), "impact qdot+[3]");
  EXPECT_EQ(p.VariableName(p.num_variables() - 1), "impact impulse[11]");
}

TEST_F(GaitProblemTest, ObjectiveGradientMatchesCentralDifferences) {
  GaitProblem& p = *problem_;
  const Eigen::VectorXd x = p.initial_guess();
  const Eigen::VectorXd grad = p.ObjectiveGradient(x);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> pick(0, p.num_variables() - 1);
  for (int trial = 0; trial < 50; ++trial) {
    const int i = pick(rng);
    const double h = 1e-6 * p.scale()[i];
    Eigen::VectorXd a = x, b = x;
    a[i] += h;
    b[i] -= h;
    EXPECT_NEAR(grad[i], (p.Objective(a) - p.Objective(b)) / (2 * h),
                1e-6 * std::max(1.0, std::abs(grad[i])));
  }
}

TEST(GaitProblemBounds, OrdinaryWalkBoundsFollowTheConfig) {
  // The pelvis band advances at vd: centred half a step behind the stance sole at the
  // first ds node and, one step time T = L/vd later, half a step ahead at impact.
  ModelPtr model = LoadGaitModel(DefaultModelPath());
  GaitConfig config = CoarseConfig();
  config.bounds.pelvis_forward_band = 0.03;
  config.bounds.pelvis_lateral_band = 0.04;
  config.bounds.waist_angle = 0.05;
  config.bounds.pelvis_yaw = 0.02;
  config.bounds.joint_rate = 8.0;
  config.bounds.pelvis_vertical_rate = 0.3;
  config.bounds.pelvis_height_max = 0.96;
  config.bounds.pelvis_height_min = 0.94;
  config.bounds.pelvis_pitch = 0.03;
  const GaitProblem p(model.get(), config);
  const double half_step = 0.5 * config.target.step_length,
               half_width = 0.5 * config.target.step_width;
  const int first = p.layout(Domain::kDoubleSupport).Node(0);
  const DomainLayout& ss = p.layout(Domain::kSingleSupport);
  const int last = ss.Node(ss.nodes - 1);
  EXPECT_NEAR(p.lower()[first], -half_step - 0.03, 1e-12);
  EXPECT_NEAR(p.upper()[first], -half_step + 0.03, 1e-12);
  EXPECT_NEAR(p.lower()[last], half_step - 0.03, 1e-9);
  EXPECT_NEAR(p.upper()[last], half_step + 0.03, 1e-9);
  EXPECT_NEAR(p.lower()[last + 1], -half_width - 0.04, 1e-12);
  EXPECT_NEAR(p.upper()[last + 1], -half_width + 0.04, 1e-12);
  EXPECT_DOUBLE_EQ(p.upper()[last + kBaseYaw], 0.02);
  EXPECT_DOUBLE_EQ(p.upper()[first + 2], 0.96);  // pelvis height, every node
  EXPECT_DOUBLE_EQ(p.upper()[last + 2], 0.96);
  EXPECT_DOUBLE_EQ(p.lower()[first + 2], 0.94);
  EXPECT_DOUBLE_EQ(p.lower()[last + 2], 0.94);
  EXPECT_DOUBLE_EQ(p.lower()[last + kBasePitch], -0.03);
  EXPECT_DOUBLE_EQ(p.upper()[last + kBasePitch], 0.03);
  EXPECT_DOUBLE_EQ(p.upper()[last + kBaseRoll], config.bounds.torso_angle);  // roll keeps its own
  for (Joint joint : {kWaistYaw, kWaistRoll, kWaistPitch}) {
    EXPECT_DOUBLE_EQ(p.lower()[last + CoordinateOf(joint)], -0.05);
    EXPECT_DOUBLE_EQ(p.upper()[last + CoordinateOf(joint)], 0.05);
  }
  EXPECT_DOUBLE_EQ(p.upper()[last + DomainLayout::kQdot + CoordinateOf(kLeftKneePitch)], 8.0);
  EXPECT_DOUBLE_EQ(p.upper()[last + DomainLayout::kQdot + 2], 0.3);
  // The spring is passive: its rate keeps the wide bound.
  EXPECT_DOUBLE_EQ(p.upper()[last + DomainLayout::kQdot + CoordinateOf(kLeftSpring)], 20.0);
  // The initial guess's pattern moves the pelvis exactly this way, so it satisfies them.
  const Eigen::VectorXd& x = p.initial_guess();
  EXPECT_NEAR(x[first], -half_step, 1e-9);
  EXPECT_NEAR(x[last], half_step, 1e-9);
}

}  // namespace
}  // namespace stonewalk::gait
