// The shipped gait file (models/durus/gait_nominal.json), checked from its stored states
// by gait_checks.h: a periodic orbit (the impact of its pre-impact state, relabelled and
// shifted by one step, is its fixed point) whose soles in contact do not slide, whose
// unloaded trailing spring is at rest at lift-off, which lands the paper's nominal step
// (docs/method.md §1) at 0.6 m/s, and whose nodes keep the optimiser's bounds.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>

#include "core/json_file.h"
#include "gait_checks.h"

namespace stonewalk {
namespace {

class GaitFile : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* path = STONEWALK_SOURCE_DIR "/models/durus/gait_nominal.json";
    // Until `stonewalk gait optimize` has produced the shipped gait there is nothing to check.
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " has not been produced yet";
    checks_ = std::make_unique<test::GaitChecks>(ReadJson(path));
  }

  const test::GaitTargets nominal_;
  std::unique_ptr<test::GaitChecks> checks_;
};

TEST_F(GaitFile, ImpactOfTheFinalStateRelabelledIsTheInitialState) {
  checks_->ExpectImpactGivesTheFixedPoint(nominal_);
}

TEST_F(GaitFile, SolesInContactRestFlatAtTheirPlacesAtEveryNode) {
  checks_->ExpectSolesRestFlatInPlace(nominal_);
}

TEST_F(GaitFile, TrailingSpringIsAtRestWhenItsSoleLiftsOff) {
  checks_->ExpectTrailingSpringAtRestAtLiftOff();
}

TEST_F(GaitFile, LandedSoleIsTheTargetStepFromTheStanceSole) {
  checks_->ExpectLandedStepIsTheTarget(nominal_);
}

TEST_F(GaitFile, EveryNodeKeepsTheTorqueAndContactBounds) {
  checks_->ExpectNodesInsideTheirBounds(test::GaitBounds{});
}

TEST_F(GaitFile, BezierCoefficientsAreSeventhOrderForEveryOutput) {
  const nlohmann::json& gait = checks_->gait();
  // 9 outputs in ds and 14 in ss, 8 coefficients each.
  EXPECT_EQ(gait["domains"]["ds"]["alpha"].size(), 9u);
  EXPECT_EQ(gait["domains"]["ss"]["alpha"].size(), 14u);
  for (const char* domain : {"ds", "ss"}) {
    for (const nlohmann::json& row : gait["domains"][domain]["alpha"]) EXPECT_EQ(row.size(), 8u);
  }
}

}  // namespace
}  // namespace stonewalk
