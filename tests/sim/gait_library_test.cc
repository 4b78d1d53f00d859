// The shipped gait library (models/durus/gait_library.json) and its interpolation
// (gait_files/gait_library.h): at a grid node the interpolated gait is that node's gait; halfway
// between neighbours it is still a periodic orbit through the impact (within a stated
// tolerance, since a blend of two orbits is not itself an orbit) whose outputs are
// continuous from ds into ss; a step outside the grid and a malformed file are refused
// with messages that name what is wrong.
#include "gait_files/gait_library.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <filesystem>
#include <fstream>
#include <string>

#include "control/bezier.h"
#include "core/error.h"
#include "core/json_file.h"
#include "gait/gait_checks.h"
#include "model/joint_map.h"
#include "model/model.h"
#include "model/symmetry.h"
#include "support/scratch.h"

namespace stonewalk {
namespace {

constexpr SoleSize kSole{0.12, 0.05};

class GaitLibraryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = LoadModel(DefaultModelPath());
    data_ = MakeData(model_.get());
    map_ = MakeJointMap(model_.get());
    library_ = ReadGaitLibrary(DefaultGaitLibraryPath(), kSole, model_->nq, model_->nv);
  }

  GaitFile Interpolate(double length, double width) const {
    GaitFile gait = library_.gaits.front();
    InterpolateGait(library_, BlendFor(library_, length, width), &gait);
    return gait;
  }

  // Both soles' stacked 12 × nv Jacobian at qpos, and the mass matrix.
  Eigen::MatrixXd SoleJacobian(const Eigen::VectorXd& qpos, Eigen::MatrixXd* mass = nullptr) {
    Eigen::Map<Eigen::VectorXd>(data_->qpos, model_->nq) = qpos;
    mj_forward(model_.get(), data_.get());
    Eigen::MatrixXd j(12, model_->nv);
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> position(3, model_->nv),
        rotation(3, model_->nv);
    for (int foot = 0; foot < 2; ++foot) {
      mj_jacSite(model_.get(), data_.get(), position.data(), rotation.data(),
                 map_.sole_site[static_cast<size_t>(foot)]);
      j.middleRows<3>(6 * foot) = position;
      j.middleRows<3>(6 * foot + 3) = rotation;
    }
    if (mass) {
      mass->resize(model_->nv, model_->nv);
      mj_fullM(model_.get(), mass->data(), data_->qM);
    }
    return j;
  }

  // The plastic impact of the last ss node, relabelled and shifted by the gait's step:
  // the largest difference from the first ds node's qpos and qvel.
  std::pair<double, double> PeriodicityError(const GaitFile& gait) {
    const GaitNodes& ss = gait.nodes[static_cast<size_t>(Domain::kSingleSupport)];
    const GaitNodes& ds = gait.nodes[static_cast<size_t>(Domain::kDoubleSupport)];
    const Eigen::VectorXd& q_minus = ss.qpos.back();
    const Eigen::VectorXd& v_minus = ss.qvel.back();
    Eigen::MatrixXd mass;
    const Eigen::MatrixXd j = SoleJacobian(q_minus, &mass);
    const auto [q_next, v_next] =
        test::NextStepStart(map_, mass, j, q_minus, v_minus, gait.step_length, gait.step_width);
    return {(q_next - ds.qpos.front()).cwiseAbs().maxCoeff(),
            (v_next - ds.qvel.front()).cwiseAbs().maxCoeff()};
  }

  ModelPtr model_;
  DataPtr data_;
  JointMap map_;
  GaitLibrary library_;
};

TEST_F(GaitLibraryTest, CoversThePapersRanges) {
  // Paper cases 1-3 (docs/method.md §1): lengths 22-50 cm, widths 12-33 cm.
  EXPECT_LE(library_.step_lengths.front(), 0.22 + 1e-9);
  EXPECT_GE(library_.step_lengths.back(), 0.50 - 1e-9);
  EXPECT_LE(library_.step_widths.front(), 0.12 + 1e-9);
  EXPECT_GE(library_.step_widths.back(), 0.33 - 1e-9);
  EXPECT_NEAR(library_.vd, 0.6, 1e-12);
  EXPECT_EQ(library_.gaits.size(), library_.step_lengths.size() * library_.step_widths.size());
}

TEST_F(GaitLibraryTest, InterpolatedGaitAtAGridNodeIsThatNodesGait) {
  for (size_t i = 0; i < library_.step_lengths.size(); ++i) {
    for (size_t j = 0; j < library_.step_widths.size(); ++j) {
      const GaitFile& node = library_.at(i, j);
      const GaitFile gait = Interpolate(library_.step_lengths[i], library_.step_widths[j]);
      for (size_t d = 0; d < 2; ++d) {
        EXPECT_LT((gait.reference.domains[d].alpha - node.reference.domains[d].alpha)
                      .cwiseAbs()
                      .maxCoeff(),
                  1e-12);
        EXPECT_NEAR(gait.reference.domains[d].hip_start, node.reference.domains[d].hip_start,
                    1e-12);
        EXPECT_NEAR(gait.reference.domains[d].hip_end, node.reference.domains[d].hip_end, 1e-12);
        EXPECT_NEAR(gait.reference.domains[d].duration, node.reference.domains[d].duration, 1e-12);
        for (size_t k = 0; k < node.nodes[d].qpos.size(); ++k) {
          EXPECT_LT((gait.nodes[d].qpos[k] - node.nodes[d].qpos[k]).cwiseAbs().maxCoeff(), 1e-12);
        }
      }
      EXPECT_NEAR(gait.step_time, node.step_time, 1e-12);
      EXPECT_NEAR(gait.step_length, node.step_length, 1e-12);
    }
  }
}

TEST_F(GaitLibraryTest, EveryGridGaitIsPeriodicThroughTheImpact) {
  // The optimiser's own orbit: the impact map of its pre-impact node, relabelled, is its
  // first node (to the collocation's tolerance).
  for (const GaitFile& gait : library_.gaits) {
    const auto [position, velocity] = PeriodicityError(gait);
    EXPECT_LT(position, 1e-6) << gait.step_length << " x " << gait.step_width;
    EXPECT_LT(velocity, 1e-5) << gait.step_length << " x " << gait.step_width;
  }
}

TEST_F(GaitLibraryTest, EveryGridGaitKeepsItsSolesFlatAndLandsItsGridStep) {
  // Left stance at the origin in both domains, the trailing right sole of ds one step
  // behind, both flat; at the end of ss the swing sole is down at (L, −W).
  const auto sole = [&](const Eigen::VectorXd& qpos, int foot, Eigen::Matrix3d* rotation) {
    Eigen::Map<Eigen::VectorXd>(data_->qpos, model_->nq) = qpos;
    mj_kinematics(model_.get(), data_.get());
    const int site = map_.sole_site[static_cast<size_t>(foot)];
    *rotation =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data_->site_xmat + 9 * site);
    return Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(data_->site_xpos + 3 * site));
  };
  for (size_t i = 0; i < library_.step_lengths.size(); ++i) {
    for (size_t j = 0; j < library_.step_widths.size(); ++j) {
      const GaitFile& gait = library_.at(i, j);
      const Eigen::Vector3d trailing(-library_.step_lengths[i], -library_.step_widths[j], 0.0);
      Eigen::Matrix3d rotation;
      for (size_t d = 0; d < 2; ++d) {
        for (const Eigen::VectorXd& qpos : gait.nodes[d].qpos) {
          EXPECT_LT(sole(qpos, 0, &rotation).norm(), 1e-6);
          EXPECT_LT((rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-6);
          if (d == 0) {
            EXPECT_LT((sole(qpos, 1, &rotation) - trailing).norm(), 1e-6);
          }
        }
      }
      const Eigen::Vector3d landed = sole(gait.nodes[1].qpos.back(), 1, &rotation);
      EXPECT_NEAR(landed.x(), library_.step_lengths[i], 1e-6);
      EXPECT_NEAR(-landed.y(), library_.step_widths[j], 1e-6);
      EXPECT_NEAR(landed.z(), 0.0, 1e-6);
      EXPECT_NEAR(gait.step_length / gait.step_time, library_.vd, 1e-3);
    }
  }
}

TEST_F(GaitLibraryTest, MidpointGaitIsSmoothAndNearlyPeriodic) {
  // Halfway between grid nodes on both axes: a blend of four orbits. Positions blend and
  // relabel linearly, so the relabelled pre-impact pose is the first node's (to the
  // quaternion's renormalisation); the impact map is not linear, and the post-impact
  // velocities miss the first node's by up to 0.05 m/s or rad/s (measured 0.010-0.027 on
  // the shipped library; the grid's own orbits close to 1e-5). Every output is continuous
  // from the end of ds into the start of ss, as on the grid.
  const Domain ds = Domain::kDoubleSupport, ss = Domain::kSingleSupport;
  for (size_t i = 0; i + 1 < library_.step_lengths.size(); ++i) {
    for (size_t j = 0; j + 1 < library_.step_widths.size(); ++j) {
      const double length = 0.5 * (library_.step_lengths[i] + library_.step_lengths[i + 1]);
      const double width = 0.5 * (library_.step_widths[j] + library_.step_widths[j + 1]);
      const GaitFile gait = Interpolate(length, width);
      EXPECT_NEAR(gait.step_length, length, 1e-3);
      EXPECT_NEAR(gait.step_width, width, 1e-3);
      const auto [position, velocity] = PeriodicityError(gait);
      EXPECT_LT(position, 1e-4) << length << " x " << width;
      EXPECT_LT(velocity, 0.05) << length << " x " << width;
      const Bezier ds_curve(gait.reference.domains[static_cast<size_t>(ds)].alpha);
      const Bezier ss_curve(gait.reference.domains[static_cast<size_t>(ss)].alpha);
      const Eigen::VectorXd ds_end = ds_curve.Evaluate(1.0).value;
      const Eigen::VectorXd ss_start = ss_curve.Evaluate(0.0).value;
      // The ds outputs are the first rows of the ss ones (control/virtual_constraints.h).
      EXPECT_LT((ds_end - ss_start.head(ds_end.size())).cwiseAbs().maxCoeff(), 1e-6)
          << length << " x " << width;
    }
  }
}

TEST_F(GaitLibraryTest, StepOutsideTheGridIsRefused) {
  EXPECT_FALSE(library_.Covers(library_.step_lengths.back() + 0.01, 0.24));
  EXPECT_FALSE(library_.Covers(0.37, library_.step_widths.front() - 0.01));
  try {
    BlendFor(library_, library_.step_lengths.back() + 0.05, 0.24);
    FAIL() << "expected std::out_of_range";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("outside the gait library"), std::string::npos)
        << e.what();
  }
}

TEST(GaitLibraryFile, MalformedFileNamesFileAndKey) {
  const std::filesystem::path dir = test::FreshScratchDir("gait-library");
  nlohmann::json library = ReadJson(DefaultGaitLibraryPath());
  const ModelPtr model = LoadModel(DefaultModelPath());
  const auto expect_error = [&](const nlohmann::json& j, const std::string& key) {
    const std::string path = (dir / "library.json").string();
    WriteJson(path, j);
    try {
      ReadGaitLibrary(path, kSole, model->nq, model->nv);
      FAIL() << "expected InputError for " << key;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(key), std::string::npos) << what;
    }
  };
  nlohmann::json bad = library;
  bad["format"] = "something-else";
  expect_error(bad, "format");
  bad = library;
  bad["gaits"][1]["domains"]["ss"]["alpha"][3] = "x";
  expect_error(bad, "gaits[1].domains.ss.alpha[3]");
  bad = library;
  bad["gaits"].erase(bad["gaits"].begin() + 2);
  expect_error(bad, "gaits");
  bad = library;
  bad["step_widths"] = {0.3, 0.2};
  expect_error(bad, "step_widths");
}

}  // namespace
}  // namespace stonewalk
