// Checks of a gait (the JSON `stonewalk gait optimize` writes) recomputed from its stored
// states with MuJoCo, never read from what the optimiser wrote about itself: the plastic
// impact of its pre-impact state (mj_fullM, mj_jacSite), relabelled left <-> right and
// shifted by one step, is its fixed point; its soles in contact rest flat at their places;
// the unloaded trailing sole's spring is at rest when it lifts off; the step it lands,
// sole to sole, and its speed are the targets; every node's torques and contact wrenches
// are inside the optimiser's bounds. Used on the shipped gait file (gait_file_test.cc) and
// on a gait optimised by the tests (gait_optimizer_test.cc).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "model/joint_map.h"
#include "model/model.h"
#include "model/symmetry.h"

namespace stonewalk::test {

struct GaitTargets {
  double step_length = 0.366;  // [m]
  double step_width = 0.233;   // [m]
  double speed = 0.6;          // [m/s]
};

// The bounds of models/durus/gait_config.toml that every node must keep.
struct GaitBounds {
  double torque = 250.0;  // [N·m]
  double friction = 0.6;
  double cop_margin = 0.8;         // of the sole's half-sizes
  double yaw_moment = 0.05;        // [m]
  double min_normal_force = 20.0;  // stance sole [N]
};

// The state a periodic gait must start from, given the state before its impact: the plastic
// impact M (q̇⁺ − q̇⁻) = Jᵀ Λ with J q̇⁺ = 0 on both soles (`sole_jacobian` J, 12 × nv, and
// `mass` M at q_minus), relabelled left <-> right and moved back by one step.
inline std::pair<Eigen::VectorXd, Eigen::VectorXd> NextStepStart(
    const JointMap& map, const Eigen::MatrixXd& mass, const Eigen::MatrixXd& sole_jacobian,
    const Eigen::VectorXd& q_minus, const Eigen::VectorXd& v_minus, double step_length,
    double step_width) {
  const Eigen::Index nv = mass.rows();
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(nv + 12, nv + 12);
  kkt << mass, -sole_jacobian.transpose(), sole_jacobian, Eigen::MatrixXd::Zero(12, 12);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nv + 12);
  rhs.head(nv) = mass * v_minus;
  const Eigen::VectorXd v_plus = kkt.fullPivLu().solve(rhs).head(nv);
  Eigen::VectorXd q_next = MirrorQpos(map, q_minus);
  q_next[map.root_qpos] -= step_length;
  q_next[map.root_qpos + 1] -= step_width;
  return {q_next, MirrorQvel(map, v_plus)};
}

class GaitChecks {
 public:
  explicit GaitChecks(nlohmann::json gait)
      : gait_(std::move(gait)),
        model_(LoadModel(DefaultModelPath())),
        data_(MakeData(model_.get())),
        map_(MakeJointMap(model_.get())) {}

  static Eigen::VectorXd Vector(const nlohmann::json& j) {
    const std::vector<double> v = j.get<std::vector<double>>();
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  }

  // M (q̇⁺ − q̇⁻) = Jᵀ Λ with J q̇⁺ = 0 (both soles), relabelled and moved back one step,
  // gives the stored fixed point; after the impact both soles are at rest.
  void ExpectImpactGivesTheFixedPoint(const GaitTargets& target) {
    const Eigen::VectorXd q_minus = Vector(gait_["pre_impact"]["qpos"]);
    const Eigen::VectorXd v_minus = Vector(gait_["pre_impact"]["qvel"]);
    const int nv = model_->nv;
    const Eigen::MatrixXd j = SoleJacobian(q_minus);
    Eigen::MatrixXd mass(nv, nv);
    mj_fullM(model_.get(), mass.data(), data_->qM);
    const auto [q_next, v_next] =
        NextStepStart(map_, mass, j, q_minus, v_minus, target.step_length, target.step_width);
    const Eigen::VectorXd q0 = Vector(gait_["fixed_point"]["qpos"]);
    const Eigen::VectorXd v0 = Vector(gait_["fixed_point"]["qvel"]);
    EXPECT_LT((q_next - q0).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LT((v_next - v0).cwiseAbs().maxCoeff(), 1e-5);
    EXPECT_LT((SoleJacobian(q0) * v0).cwiseAbs().maxCoeff(), 1e-5);
    // The impact is of the step's last state, and the step begins at the fixed point.
    const nlohmann::json& ss = gait_["domains"]["ss"]["nodes"];
    EXPECT_LT((Vector(ss["qpos"].back()) - q_minus).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((Vector(ss["qvel"].back()) - v_minus).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::VectorXd first = Vector(gait_["domains"]["ds"]["nodes"]["qpos"].front());
    EXPECT_LT((first - q0).cwiseAbs().maxCoeff(), 1e-6);
  }

  // Left stance: its sole at the origin, flat, in both domains; the trailing right sole of
  // double support one step behind. A sole that slid would lengthen or narrow the step.
  void ExpectSolesRestFlatInPlace(const GaitTargets& target) {
    const Eigen::Vector3d trailing(-target.step_length, -target.step_width, 0.0);
    for (const char* domain : {"ds", "ss"}) {
      const nlohmann::json& nodes = gait_["domains"][domain]["nodes"]["qpos"];
      ASSERT_GT(nodes.size(), 2u) << domain;
      for (size_t k = 0; k < nodes.size(); ++k) {
        const Eigen::VectorXd qpos = Vector(nodes[k]);
        Eigen::Matrix3d rotation;
        EXPECT_LT(SolePosition(qpos, 0, &rotation).norm(), 1e-6) << domain << " node " << k;
        EXPECT_LT((rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-6)
            << domain << " node " << k;
        if (std::string(domain) != "ds") continue;
        EXPECT_LT((SolePosition(qpos, 1, &rotation) - trailing).norm(), 1e-6) << "ds node " << k;
        EXPECT_LT((rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-6)
            << "ds node " << k;
      }
    }
  }

  // At the end of double support the trailing (right) sole carries no load, so its spring
  // is not compressed; at most the sole's weight stretches it past the stop (m g / k). In
  // single support that spring stays inside its range [0, 35 mm], less the same 1 mm.
  void ExpectTrailingSpringAtRestAtLiftOff() {
    const nlohmann::json& ds = gait_["domains"]["ds"]["nodes"];
    const nlohmann::json& wrench = ds["wrench"].back();
    ASSERT_EQ(wrench.size(), 12u);
    for (size_t i = 6; i < 12; ++i) EXPECT_NEAR(wrench[i].get<double>(), 0.0, 1e-6) << i;
    const size_t spring = static_cast<size_t>(map_.qpos[kRightSpring]);
    const double compression = ds["qpos"].back()[spring].get<double>();
    EXPECT_LE(compression, 1e-9);
    EXPECT_GE(compression, -1e-3);
    const nlohmann::json& ss = gait_["domains"]["ss"]["nodes"]["qpos"];
    ASSERT_GT(ss.size(), 2u);
    for (const nlohmann::json& qpos : ss) {
      EXPECT_GE(qpos[spring].get<double>(), -1e-3 - 1e-9);
      EXPECT_LE(qpos[spring].get<double>(), 0.035 + 1e-9);
    }
  }

  // The step landed, sole to sole (MuJoCo's sole sites) at the pre-impact state, and the
  // speed as that length over the step's time from the nodes' own clocks.
  void ExpectLandedStepIsTheTarget(const GaitTargets& target) {
    const Eigen::VectorXd q_minus = Vector(gait_["pre_impact"]["qpos"]);
    const Eigen::Vector3d step = SolePosition(q_minus, 1) - SolePosition(q_minus, 0);
    EXPECT_NEAR(step.x(), target.step_length, 1e-6);
    EXPECT_NEAR(-step.y(), target.step_width, 1e-6);
    EXPECT_NEAR(step.z(), 0.0, 1e-6);
    const nlohmann::json& ss_qpos = gait_["domains"]["ss"]["nodes"]["qpos"];
    EXPECT_LT((Vector(ss_qpos.back()) - q_minus).cwiseAbs().maxCoeff(), 1e-9)
        << "the pre-impact state is not the last single-support node";
    double step_time = 0.0;
    for (const char* domain : {"ds", "ss"}) {
      const nlohmann::json& t = gait_["domains"][domain]["nodes"]["t"];
      step_time += Scalar(t.back()) - Scalar(t.front());
    }
    EXPECT_NEAR(step.x() / step_time, target.speed, 1e-3);
  }

  // Every node's torques, and the wrench of every sole in contact (sole frame = world:
  // the soles are flat and unyawed), inside the bounds: normal force, friction pyramid,
  // centre of pressure within cop_margin of the sole, yaw moment.
  void ExpectNodesInsideTheirBounds(const GaitBounds& bounds) {
    const int foot = map_.foot(Foot::kLeft);
    const double cx = bounds.cop_margin * model_->geom_size[3 * foot];
    const double cy = bounds.cop_margin * model_->geom_size[3 * foot + 1];
    constexpr double kTol = 1e-6;
    int checked = 0;
    for (const char* domain : {"ds", "ss"}) {
      const nlohmann::json& nodes = gait_["domains"][domain]["nodes"];
      const bool ds = std::string(domain) == "ds";
      ASSERT_EQ(nodes["ctrl"].size(), nodes["wrench"].size()) << domain;
      for (size_t k = 0; k < nodes["ctrl"].size(); ++k) {
        SCOPED_TRACE(std::string(domain) + " node " + std::to_string(k));
        const Eigen::VectorXd u = Vector(nodes["ctrl"][k]);
        ASSERT_EQ(u.size(), model_->nu);
        EXPECT_LE(u.cwiseAbs().maxCoeff(), bounds.torque + kTol);
        const Eigen::VectorXd w = Vector(nodes["wrench"][k]);
        ASSERT_EQ(w.size(), ds ? 12 : 6);
        const bool lift_off = ds && k + 1 == nodes["ctrl"].size();
        for (int sole = 0; sole < w.size() / 6; ++sole) {
          if (lift_off && sole == 1) continue;  // ExpectTrailingSpringAtRestAtLiftOff
          const Eigen::Matrix<double, 6, 1> f = w.segment<6>(6 * sole);
          const double fz = f[2];
          EXPECT_GE(fz, (ds && sole == 1 ? 0.0 : bounds.min_normal_force) - kTol)
              << "sole " << sole;
          EXPECT_LE(std::abs(f[0]), bounds.friction * fz + kTol) << "sole " << sole;
          EXPECT_LE(std::abs(f[1]), bounds.friction * fz + kTol) << "sole " << sole;
          EXPECT_LE(std::abs(f[4]), cx * fz + kTol) << "sole " << sole;
          EXPECT_LE(std::abs(f[3]), cy * fz + kTol) << "sole " << sole;
          EXPECT_LE(std::abs(f[5]), bounds.yaw_moment * fz + kTol) << "sole " << sole;
          ++checked;
        }
      }
    }
    EXPECT_GT(checked, 10);
  }

  const nlohmann::json& gait() const { return gait_; }

 private:
  static double Scalar(const nlohmann::json& j) {
    return j.is_array() ? j.at(0).get<double>() : j.get<double>();
  }

  // Both soles' stacked 12 × nv Jacobian at qpos (mj_forward also fills qM).
  Eigen::MatrixXd SoleJacobian(const Eigen::VectorXd& qpos) {
    Eigen::Map<Eigen::VectorXd>(data_->qpos, model_->nq) = qpos;
    mj_forward(model_.get(), data_.get());
    Eigen::MatrixXd j(12, model_->nv);
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jp(3, model_->nv), jr(3, model_->nv);
    for (int foot = 0; foot < 2; ++foot) {
      mj_jacSite(model_.get(), data_.get(), jp.data(), jr.data(),
                 map_.sole_site[static_cast<size_t>(foot)]);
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

  nlohmann::json gait_;
  ModelPtr model_;
  DataPtr data_;
  JointMap map_;
};

}  // namespace stonewalk::test
