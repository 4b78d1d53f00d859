// OptimizeGait's own limits, on a coarse mesh that IPOPT cannot solve within them.
#include "gait/gait_optimizer.h"

#include <gtest/gtest.h>

namespace stonewalk::gait {
namespace {

TEST(GaitOptimizer, StopsAtTheWallTimeLimitWithoutAnIterationPastIt) {
  GaitConfig config;
  config.domains.ds_intervals = 4;
  config.domains.ss_intervals = 4;
  config.solver.max_wall_time = 2.0;
  // Without the wall-time limit this ends as Maximum_Iterations_Exceeded, tens of seconds on.
  config.solver.max_iterations = 150;
  double last_reported = 0.0;
  const GaitResult result = OptimizeGait(config, [&](const IterationInfo& info) {
    last_reported = info.elapsed;
    return true;
  });
  EXPECT_TRUE(result.wall_time_exceeded);
  EXPECT_FALSE(result.converged);
  EXPECT_EQ(result.status, "User_Requested_Stop");
  EXPECT_LT(result.iterations, config.solver.max_iterations);
  EXPECT_GE(result.wall_time, config.solver.max_wall_time);
  // Progress saw only iterations that ended inside the limit.
  EXPECT_LE(last_reported, config.solver.max_wall_time);
}

}  // namespace
}  // namespace stonewalk::gait
