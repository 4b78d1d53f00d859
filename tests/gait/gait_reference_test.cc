// The controller reads the shipped gait (gait_files/gait_file.h) with the outputs it was designed
// on: at every collocation node of models/durus/gait_nominal.json the controller's
// outputs (control/virtual_constraints.h) equal the optimiser's (gait/gait_outputs.h),
// the swing-sole rows per metre of sole-point separation; δp_hip is the same; the
// controller's Bézier curves at the node's state-based τ reproduce the node's outputs
// and rates; a right stance (the node state mirrored through y = 0) gives the same
// outputs as the left one. The hip velocity curve fitted to the nodes passes through them.
// A bad gait file is an InputError naming the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "control/bezier.h"
#include "control/virtual_constraints.h"
#include "core/error.h"
#include "core/json_file.h"
#include "gait/coordinates.h"
#include "gait/gait_outputs.h"
#include "gait_files/gait_file.h"
#include "model/joint_map.h"
#include "model/model.h"
#include "model/mujoco_adapter.h"
#include "model/symmetry.h"
#include "support/scratch.h"

namespace stonewalk {
namespace {

constexpr double kTolerance = 1e-6;  // the optimiser's constraint tolerance is 1e-8

class GaitReferenceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = LoadModel(DefaultModelPath());
    data_ = MakeData(model_.get());
    map_ = MakeJointMap(model_.get());
    leg_ = gait::ReadLegGeometry(model_.get());
    sole_ = {leg_.foot_half_length, leg_.foot_half_width};
  }

  // The controller's state at (qpos, qvel).
  RobotState StateAt(const MujocoAdapter& adapter, const Eigen::VectorXd& qpos,
                     const Eigen::VectorXd& qvel) {
    Eigen::Map<Eigen::VectorXd>(data_->qpos, model_->nq) = qpos;
    Eigen::Map<Eigen::VectorXd>(data_->qvel, model_->nv) = qvel;
    mj_forward(model_.get(), data_.get());
    MujocoAdapter a = adapter;
    RobotState state = a.MakeState();
    a.Update(data_.get(), &state);
    return state;
  }

  ModelPtr model_;
  DataPtr data_;
  JointMap map_;
  gait::LegGeometry leg_;
  SoleSize sole_;
};

TEST_F(GaitReferenceTest, ControllerOutputsMatchTheOptimisersAtEveryNode) {
  const GaitFile gait = ReadGaitFile(DefaultGaitPath(), sole_, model_->nq, model_->nv);
  // The file's lengths are the model's and the controller's.
  const LegLengths controller_legs;
  EXPECT_NEAR(gait.legs.ankle, leg_.ankle, 1e-12);
  EXPECT_NEAR(gait.legs.calf, leg_.calf, 1e-12);
  EXPECT_NEAR(gait.legs.thigh, leg_.thigh, 1e-12);
  EXPECT_NEAR(controller_legs.ankle, leg_.ankle, 1e-12);
  EXPECT_NEAR(controller_legs.calf, leg_.calf, 1e-12);
  EXPECT_NEAR(controller_legs.thigh, leg_.thigh, 1e-12);

  const VirtualConstraints constraints(map_, gait.legs);
  const MujocoAdapter adapter(model_.get());
  ActualOutputs actual = constraints.MakeOutputs();
  ActualOutputs mirrored = constraints.MakeOutputs();
  const double separation[3] = {2 * sole_.half_width, 2 * sole_.half_length, 2 * sole_.half_length};
  int checked = 0;
  for (Domain domain : {Domain::kDoubleSupport, Domain::kSingleSupport}) {
    const auto d = static_cast<size_t>(domain);
    const Domain gd =
        domain == Domain::kDoubleSupport ? Domain::kDoubleSupport : Domain::kSingleSupport;
    const DomainReference& ref = gait.reference.domains[d];
    const Bezier curve(ref.alpha);
    const int n = OutputCount(domain);
    for (size_t k = 0; k < gait.nodes[d].t.size(); ++k) {
      SCOPED_TRACE(std::string(ToString(gd)) + " node " + std::to_string(k));
      const Eigen::VectorXd& qpos = gait.nodes[d].qpos[k];
      const Eigen::VectorXd& qvel = gait.nodes[d].qvel[k];
      const RobotState state = StateAt(adapter, qpos, qvel);
      constraints.Evaluate(state, domain, Foot::kLeft, &actual);
      const gait::Coordinates c = gait::FromQpos(map_, qpos);
      const gait::Coordinates rate = gait::FromQvel(map_, qpos, qvel);
      Eigen::VectorXd y, ydot;
      gait::ActualOutputs(gd, Foot::kLeft, leg_, c, rate, state, &y, &ydot);
      ASSERT_EQ(y.size(), n);
      const Eigen::VectorXd rates = actual.jacobian.topRows(n) * qvel;
      for (int i = 0; i < n; ++i) {
        const double scale = i >= kSwingFootRoll ? separation[i - kSwingFootRoll] : 1.0;
        EXPECT_NEAR(actual.value(i), y(i) / scale, kTolerance) << gait::OutputName(i);
        EXPECT_NEAR(rates(i), ydot(i) / scale, kTolerance) << gait::OutputName(i);
      }
      EXPECT_NEAR(actual.hip_position, gait::HipPosition(leg_, Foot::kLeft, c), 1e-12);
      EXPECT_NEAR(actual.hip_jacobian.dot(qvel), gait::HipVelocity(leg_, Foot::kLeft, rate), 1e-12);

      // The Bézier at the state-based τ (paper §II-C) is the node's outputs; at a domain's
      // first node also their rates. The optimiser leaves the swing-sole rows free at
      // lift-off (ss node 0), where the sole is still on the ground.
      const double span = ref.hip_end - ref.hip_start;
      const double tau = (actual.hip_position - ref.hip_start) / span;
      EXPECT_GT(tau, -kTolerance);
      EXPECT_LT(tau, 1.0 + kTolerance);
      Eigen::VectorXd b(n), b1(n), b2(n);
      curve.Evaluate(std::clamp(tau, 0.0, 1.0), b, b1, b2);
      const int rows = domain == Domain::kSingleSupport && k == 0 ? kSwingFootRoll : n;
      for (int i = 0; i < rows; ++i) {
        EXPECT_NEAR(b(i), actual.value(i), 1e-5) << gait::OutputName(i);
        if (k == 0) {
          EXPECT_NEAR(b1(i) * actual.hip_jacobian.dot(qvel) / span, rates(i), 1e-5)
              << gait::OutputName(i);
        }
      }

      // Relabelling: the mirrored state on a right stance foot has the same outputs.
      const RobotState mirror = StateAt(adapter, MirrorQpos(map_, qpos), MirrorQvel(map_, qvel));
      constraints.Evaluate(mirror, domain, Foot::kRight, &mirrored);
      for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(mirrored.value(i), actual.value(i), 1e-9) << gait::OutputName(i);
      }
      EXPECT_NEAR(mirrored.hip_position, actual.hip_position, 1e-12);
      ++checked;
    }
  }
  EXPECT_GE(checked, 10);
}

TEST_F(GaitReferenceTest, ScalesTheSwingFootRowsToPerMetre) {
  const nlohmann::json file = ReadJson(DefaultGaitPath());
  const GaitFile gait = ReadGaitFile(DefaultGaitPath(), sole_, model_->nq, model_->nv);
  EXPECT_EQ(gait.reference.phase, PhaseSource::kHipPosition);
  EXPECT_DOUBLE_EQ(gait.reference.vd, file["vd"].get<double>());
  const auto& ss = file["domains"]["ss"]["alpha"];
  const Eigen::MatrixXd& alpha = gait.reference.domains[1].alpha;
  for (int k = 0; k < 8; ++k) {
    EXPECT_DOUBLE_EQ(alpha(kSwingKnee, k), ss[kSwingKnee][k].get<double>());
    EXPECT_NEAR(alpha(kSwingFootRoll, k) * 2 * sole_.half_width,
                ss[kSwingFootRoll][k].get<double>(), 1e-15);
    EXPECT_NEAR(alpha(kSwingFootPitch, k) * 2 * sole_.half_length,
                ss[kSwingFootPitch][k].get<double>(), 1e-15);
  }
}

TEST_F(GaitReferenceTest, FittedHipVelocityPassesThroughTheNodes) {
  GaitFile gait = ReadGaitFile(DefaultGaitPath(), sole_, model_->nq, model_->nv);
  FitHipVelocity(map_, &gait);
  const VirtualConstraints constraints(map_, gait.legs);
  const MujocoAdapter adapter(model_.get());
  ActualOutputs actual = constraints.MakeOutputs();
  double worst = 0.0, lowest = 1e9, highest = -1e9;
  for (Domain domain : {Domain::kDoubleSupport, Domain::kSingleSupport}) {
    const auto d = static_cast<size_t>(domain);
    const DomainReference& ref = gait.reference.domains[d];
    const Bezier curve(Eigen::MatrixXd(ref.hip_velocity));
    for (size_t k = 0; k < gait.nodes[d].t.size(); ++k) {
      const RobotState state = StateAt(adapter, gait.nodes[d].qpos[k], gait.nodes[d].qvel[k]);
      constraints.Evaluate(state, domain, Foot::kLeft, &actual);
      const double tau = (actual.hip_position - ref.hip_start) / (ref.hip_end - ref.hip_start);
      const double rate = actual.hip_jacobian.dot(gait.nodes[d].qvel[k]);
      worst = std::max(worst, std::abs(curve.Evaluate(std::clamp(tau, 0.0, 1.0)).value(0) - rate));
      lowest = std::min(lowest, rate);
      highest = std::max(highest, rate);
    }
  }
  std::printf("hip velocity at the nodes %.3f..%.3f m/s, largest fit residual %.4f m/s\n", lowest,
              highest, worst);
  // A 7th-order least-squares fit of 9 and 11 nodes: within a sixth of the range it covers.
  EXPECT_LT(worst, (highest - lowest) / 6.0);
  // The optimiser kept it within its band about vd, not at vd.
  EXPECT_GE(lowest, gait.reference.vd - 0.3 - 1e-6);
  EXPECT_LE(highest, gait.reference.vd + 0.3 + 1e-6);
}

// Writes `file` with `edit` applied to the shipped gait and expects an InputError naming
// the path and `key`.
void ExpectBadGait(const SoleSize& sole, int nq, int nv, const std::string& key,
                   const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json j = ReadJson(DefaultGaitPath());
  edit(j);
  const auto path = test::ScratchPath("bad-gait.json");
  std::ofstream(path) << j.dump();
  try {
    ReadGaitFile(path.string(), sole, nq, nv);
    ADD_FAILURE() << "no error for " << key;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.key(), key) << e.what();
  }
  std::filesystem::remove(path);
}

TEST_F(GaitReferenceTest, BadFilesNameTheKey) {
  const int nq = model_->nq, nv = model_->nv;
  ExpectBadGait(sole_, nq, nv, "domains.ss.alpha",
                [](nlohmann::json& j) { j["domains"]["ss"].erase("alpha"); });
  ExpectBadGait(sole_, nq, nv, "domains.ds.alpha[2][3]",
                [](nlohmann::json& j) { j["domains"]["ds"]["alpha"][2][3] = "x"; });
  ExpectBadGait(sole_, nq, nv, "domains.ss.alpha[0]",
                [](nlohmann::json& j) { j["domains"]["ss"]["alpha"][0].erase(0); });
  ExpectBadGait(sole_, nq, nv, "domains.ss.outputs[9]",
                [](nlohmann::json& j) { j["domains"]["ss"]["outputs"][9] = "swing_leg_roll"; });
  ExpectBadGait(sole_, nq, nv, "domains.ds.hip_position",
                [](nlohmann::json& j) { j["domains"]["ds"]["hip_position"]["end"] = -1.0; });
  ExpectBadGait(sole_, nq, nv, "format", [](nlohmann::json& j) { j["format"] = "other"; });
  ExpectBadGait(sole_, nq, nv, "domains.ss.nodes.qpos[1]",
                [](nlohmann::json& j) { j["domains"]["ss"]["nodes"]["qpos"][1].erase(0); });
  ExpectBadGait(sole_, nq, nv, "vd", [](nlohmann::json& j) { j.erase("vd"); });
  EXPECT_THROW(ReadGaitFile("/nonexistent/gait.json", sole_, nq, nv), InputError);
}

}  // namespace
}  // namespace stonewalk
