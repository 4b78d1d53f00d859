// OptimizeGait end to end on a coarse mesh: it converges, and its gait passes the checks
// the shipped gait file passes (gait_checks.h), recomputed from the states it stored. And
// its own wall-time limit.
#include "gait/gait_optimizer.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "gait_checks.h"
#include "support/time_scale.h"

namespace stonewalk::gait {
namespace {

// The shipped settings (models/durus/gait_config.toml) on a coarse mesh: 2 + 4
// Hermite–Simpson intervals instead of 4 + 10.
GaitConfig CoarseShippedConfig() {
  GaitConfig config = LoadGaitConfig(STONEWALK_SOURCE_DIR "/models/durus/gait_config.toml");
  config.domains.ds_intervals = 2;
  config.domains.ss_intervals = 4;
  config.solver.max_wall_time = 300.0 * test::TimeScale();
  return config;
}

class CoarseGait : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    result_ = new GaitResult(OptimizeGait(CoarseShippedConfig(), {}));
    std::printf("coarse gait: %s after %d iterations, %.1f s wall, violation %.2g\n",
                result_->status.c_str(), result_->iterations, result_->wall_time,
                result_->constraint_violation);
  }
  static void TearDownTestSuite() {
    delete result_;
    result_ = nullptr;
  }
  void SetUp() override {
    ASSERT_TRUE(result_->converged) << result_->status << ", worst " << result_->worst_constraint;
  }
  static GaitResult* result_;
  const test::GaitTargets targets_;
};
GaitResult* CoarseGait::result_ = nullptr;

TEST_F(CoarseGait, ImpactOfTheFinalStateRelabelledIsTheInitialState) {
  test::GaitChecks(result_->gait).ExpectImpactGivesTheFixedPoint(targets_);
}

TEST_F(CoarseGait, SolesInContactRestFlatAtTheirPlaces) {
  test::GaitChecks(result_->gait).ExpectSolesRestFlatInPlace(targets_);
}

TEST_F(CoarseGait, TrailingSpringIsAtRestWhenItsSoleLiftsOff) {
  test::GaitChecks(result_->gait).ExpectTrailingSpringAtRestAtLiftOff();
}

TEST_F(CoarseGait, LandedSoleIsTheTargetStepAtTheTargetSpeed) {
  test::GaitChecks(result_->gait).ExpectLandedStepIsTheTarget(targets_);
}

TEST_F(CoarseGait, EveryNodeKeepsTheTorqueAndContactBounds) {
  test::GaitChecks(result_->gait).ExpectNodesInsideTheirBounds(test::GaitBounds{});
}

// The limit is passed inside the first iteration's progress report (it sleeps past it),
// so the stop comes at the next iteration on any machine: IPOPT needs hundreds of
// iterations from the walking pattern (on this mesh without the limit: 150 iterations,
// Maximum_Iterations_Exceeded), and a slow set-up only stops it sooner.
TEST(GaitOptimizer, StopsAtTheWallTimeLimitWithoutAnIterationPastIt) {
  GaitConfig config;
  config.domains.ds_intervals = 4;
  config.domains.ss_intervals = 4;
  config.solver.max_wall_time = 1.0 * test::TimeScale();
  config.solver.max_iterations = 150;
  double last_reported = 0.0;
  int reports = 0;
  const GaitResult result = OptimizeGait(config, [&](const IterationInfo& info) {
    last_reported = info.elapsed;
    if (reports++ == 0) {
      std::this_thread::sleep_for(std::chrono::duration<double>(config.solver.max_wall_time));
    }
    return true;
  });
  EXPECT_TRUE(result.wall_time_exceeded);
  EXPECT_FALSE(result.converged);
  EXPECT_EQ(result.status, "User_Requested_Stop");
  EXPECT_LE(result.iterations, 1);
  EXPECT_LE(reports, 1);
  EXPECT_GE(result.wall_time, config.solver.max_wall_time);
  // Progress saw only iterations that ended inside the limit.
  EXPECT_LE(last_reported, config.solver.max_wall_time);
}

}  // namespace
}  // namespace stonewalk::gait
