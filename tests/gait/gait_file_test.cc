// The shipped gait file (models/durus/gait_nominal.json) is a periodic orbit: the plastic
// impact of its pre-impact state, computed here directly from MuJoCo (mj_fullM,
// mj_jacSite), relabelled left <-> right and shifted by one step, is its fixed point. Its
// soles in contact do not slide, the unloaded trailing sole's spring is at rest when it
// lifts off, and the step it lands, sole to sole (MuJoCo's sole sites), is the target step.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <filesystem>
#include <string>
#include <vector>

#include "core/json_file.h"
#include "model/joint_map.h"
#include "model/model.h"
#include "model/symmetry.h"

namespace stonewalk {
namespace {

Eigen::VectorXd Vector(const nlohmann::json& j) {
  const std::vector<double> v = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

class GaitFile : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* path = STONEWALK_SOURCE_DIR "/models/durus/gait_nominal.json";
    // Until `stonewalk gait optimize` has produced the shipped gait there is nothing to check.
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " has not been produced yet";
    gait_ = ReadJson(path);
    model_ = LoadModel(DefaultModelPath());
    data_ = MakeData(model_.get());
    map_ = MakeJointMap(model_.get());
  }

  // Both soles' stacked 12 × nv Jacobian at qpos.
  Eigen::MatrixXd SoleJacobian(const Eigen::VectorXd& qpos) {
    Eigen::Map<Eigen::VectorXd>(data_->qpos, model_->nq) = qpos;
    mj_forward(model_.get(), data_.get());
    Eigen::MatrixXd j(12, model_->nv);
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jp(3, model_->nv), jr(3, model_->nv);
    for (int foot = 0; foot < 2; ++foot) {
      mj_jacSite(model_.get(), data_.get(), jp.data(), jr.data(), map_.sole_site[static_cast<size_t>(foot)]);
      j.middleRows<3>(6 * foot) = jp;
      j.middleRows<3>(6 * foot + 3) = jr;
    }
    return j;
  }

  // Position and rotation of sole site `foot` (0 left, 1 right) at qpos.
  Eigen::Vector3d SolePosition(const Eigen::VectorXd& qpos, int foot,
                               Eigen::Matrix3d* rotation = nullptr) {
    Eigen::Map<Eigen::VectorXd>(data_->qpos, model_->nq) = qpos;
    mj_kinematics(model_.get(), data_.get());
    const int site = map_.sole_site[static_cast<size_t>(foot)];
    if (rotation) {
      *rotation = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data_->site_xmat +
                                                                                 9 * site);
    }
    return Eigen::Map<const Eigen::Vector3d>(data_->site_xpos + 3 * site);
  }

  double Target(const char* key) {
    return gait_["optimizer"]["settings"]["target"][key].get<double>();
  }

  nlohmann::json gait_;
  ModelPtr model_;
  DataPtr data_;
  JointMap map_;
};

TEST_F(GaitFile, OptimiserConverged) {
  const auto& result = gait_["optimizer"]["result"];
  EXPECT_EQ(result["status"], "Solve_Succeeded");
  EXPECT_LT(result["constraint_violation"].get<double>(), 1e-6);
}

TEST_F(GaitFile, ImpactOfTheFinalStateRelabelledIsTheInitialState) {
  const Eigen::VectorXd q_minus = Vector(gait_["pre_impact"]["qpos"]);
  const Eigen::VectorXd v_minus = Vector(gait_["pre_impact"]["qvel"]);
  const int nv = model_->nv;
  const Eigen::MatrixXd j = SoleJacobian(q_minus);
  Eigen::MatrixXd mass(nv, nv);
  mj_fullM(model_.get(), mass.data(), data_->qM);
  // M (q̇⁺ − q̇⁻) = Jᵀ Λ, J q̇⁺ = 0.
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(nv + 12, nv + 12);
  kkt << mass, -j.transpose(), j, Eigen::MatrixXd::Zero(12, 12);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nv + 12);
  rhs.head(nv) = mass * v_minus;
  const Eigen::VectorXd v_plus = kkt.fullPivLu().solve(rhs).head(nv);

  const auto& settings = gait_["optimizer"]["settings"]["target"];
  Eigen::VectorXd q_next = MirrorQpos(map_, q_minus);
  q_next[map_.root_qpos] -= settings["step_length"].get<double>();
  q_next[map_.root_qpos + 1] -= settings["step_width"].get<double>();
  const Eigen::VectorXd v_next = MirrorQvel(map_, v_plus);

  const Eigen::VectorXd q0 = Vector(gait_["fixed_point"]["qpos"]);
  const Eigen::VectorXd v0 = Vector(gait_["fixed_point"]["qvel"]);
  EXPECT_LT((q_next - q0).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((v_next - v0).cwiseAbs().maxCoeff(), 1e-5);
  // After the impact both soles are at rest.
  EXPECT_LT((SoleJacobian(q0) * v0).cwiseAbs().maxCoeff(), 1e-5);
}

TEST_F(GaitFile, SolesInContactRestFlatAtTheirPlacesAtEveryNode) {
  // Left stance: its sole at the origin in both domains, the trailing right sole of double
  // support one step behind. A sole that slid would lengthen or narrow the step for free.
  const Eigen::Vector3d trailing(-Target("step_length"), -Target("step_width"), 0.0);
  for (const char* domain : {"ds", "ss"}) {
    const auto& nodes = gait_["domains"][domain]["nodes"]["qpos"];
    ASSERT_GT(nodes.size(), 2u);
    for (size_t k = 0; k < nodes.size(); ++k) {
      const Eigen::VectorXd qpos = Vector(nodes[k]);
      Eigen::Matrix3d rotation;
      EXPECT_LT(SolePosition(qpos, 0, &rotation).norm(), 1e-6) << domain << " node " << k;
      EXPECT_LT((rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-6)
          << domain << " node " << k;
      if (std::string(domain) == "ds") {
        EXPECT_LT((SolePosition(qpos, 1, &rotation) - trailing).norm(), 1e-6) << "ds node " << k;
        EXPECT_LT((rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-6)
            << "ds node " << k;
      }
    }
  }
}

TEST_F(GaitFile, TrailingSpringIsAtRestWhenItsSoleLiftsOff) {
  // At the end of double support the trailing (right) sole carries no load, so its spring
  // is not compressed; at most the sole's weight stretches it past the stop (m g / k).
  const auto& ds = gait_["domains"]["ds"]["nodes"];
  const auto& wrench = ds["wrench"].back();
  for (int i = 6; i < 12; ++i) EXPECT_NEAR(wrench[static_cast<size_t>(i)].get<double>(), 0.0, 1e-6) << i;
  const int spring = map_.qpos[kRightSpring];
  const double compression = ds["qpos"].back()[static_cast<size_t>(spring)].get<double>();
  EXPECT_LE(compression, 1e-9);
  EXPECT_GE(compression, -1e-3);
  // In single support that spring stays inside its range [0, 35 mm], less the same 1 mm.
  for (const auto& qpos : gait_["domains"]["ss"]["nodes"]["qpos"]) {
    const double q = qpos[static_cast<size_t>(spring)].get<double>();
    EXPECT_GE(q, -1e-3 - 1e-9);
    EXPECT_LE(q, 0.035 + 1e-9);
  }
}

TEST_F(GaitFile, LandedSoleIsTheTargetStepFromTheStanceSole) {
  // The paper's nominal step (docs/method.md §1), measured sole to sole at touchdown; the speed is
  // one step length per step time.
  const Eigen::VectorXd q_minus = Vector(gait_["pre_impact"]["qpos"]);
  const Eigen::Vector3d step = SolePosition(q_minus, 1) - SolePosition(q_minus, 0);
  EXPECT_NEAR(step.x(), 0.366, 1e-6);
  EXPECT_NEAR(-step.y(), 0.233, 1e-6);
  EXPECT_NEAR(step.z(), 0.0, 1e-6);
  EXPECT_NEAR(step.x() / gait_["step_time"].get<double>(), 0.6, 1e-3);
  EXPECT_NEAR(Target("step_length"), 0.366, 1e-12);
  EXPECT_NEAR(Target("step_width"), 0.233, 1e-12);
}

TEST_F(GaitFile, StepMatchesTheTargets) {
  const auto& achieved = gait_["achieved"];
  EXPECT_NEAR(achieved["step_length"].get<double>(), 0.366, 1e-6);
  EXPECT_NEAR(achieved["step_width"].get<double>(), 0.233, 1e-4);
  EXPECT_NEAR(achieved["speed"].get<double>(), 0.6, 1e-3);
  EXPECT_LE(achieved["max_abs_torque"].get<double>(), 250.0 + 1e-6);
  // Bézier coefficients: 7th order, 9 outputs in ds and 14 in ss.
  EXPECT_EQ(gait_["domains"]["ds"]["alpha"].size(), 9u);
  EXPECT_EQ(gait_["domains"]["ss"]["alpha"].size(), 14u);
  EXPECT_EQ(gait_["domains"]["ss"]["alpha"][0].size(), 8u);
}

}  // namespace
}  // namespace stonewalk
