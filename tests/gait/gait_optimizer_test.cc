// OptimizeGait end to end on a coarse mesh: it converges, and its gait passes the checks
// the shipped gait file passes (gait_checks.h), recomputed from the states it stored. And
// its own wall-time limit.
#include "gait/gait_optimizer.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "gait/gait_outputs.h"
#include "gait_checks.h"
#include "gait_files/gait_file.h"
#include "model/model.h"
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

// One test, as ctest runs each test in a process of its own and the solve takes ~30 s
// (248 iterations when measured).
TEST(GaitOptimizer, CoarseMeshConvergesToAGaitThatPassesTheShippedFilesChecks) {
  const GaitResult result = OptimizeGait(CoarseShippedConfig(), {});
  std::printf("coarse gait: %s after %d iterations, %.1f s wall, violation %.2g\n",
              result.status.c_str(), result.iterations, result.wall_time,
              result.constraint_violation);
  ASSERT_TRUE(result.converged) << result.status << ", worst " << result.worst_constraint;
  const test::GaitTargets targets;
  test::GaitChecks checks(result.gait);
  {
    SCOPED_TRACE("impact fixed point");
    checks.ExpectImpactGivesTheFixedPoint(targets);
  }
  {
    SCOPED_TRACE("soles in contact");
    checks.ExpectSolesRestFlatInPlace(targets);
  }
  {
    SCOPED_TRACE("trailing spring");
    checks.ExpectTrailingSpringAtRestAtLiftOff();
  }
  {
    SCOPED_TRACE("landed step");
    checks.ExpectLandedStepIsTheTarget(targets);
  }
  {
    SCOPED_TRACE("node bounds");
    checks.ExpectNodesInsideTheirBounds(test::GaitBounds{});
  }
  {
    // The file the optimiser wrote (GaitFileJson) reads back through the controller's reader.
    SCOPED_TRACE("read back");
    const ModelPtr model = LoadModel(DefaultModelPath());
    const LegGeometry leg = ReadLegGeometry(model.get());
    const GaitFile read =
        ParseGait(result.gait, "optimised gait", "", {leg.foot_half_length, leg.foot_half_width},
                  model->nq, model->nv);
    EXPECT_EQ(read.step_length, result.gait["achieved"]["step_length"].get<double>());
    EXPECT_NEAR(read.step_length, targets.step_length, 1e-3);
    EXPECT_EQ(read.nodes[1].t.size(), result.gait["domains"]["ss"]["nodes"]["t"].size());
    EXPECT_EQ(read.reference.domains[0].alpha(0, 3),
              result.gait["domains"]["ds"]["alpha"][0][3].get<double>());
  }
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
