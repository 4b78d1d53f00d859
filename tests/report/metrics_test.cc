// The report's numbers against the synthetic run's known values, and the order
// statistics they rest on.
#include "report/metrics.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>

#include "core/statistics.h"
#include "report/run_data.h"
#include "synthetic_run.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

fs::path FreshDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("stonewalk_metrics_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  return dir;
}

TEST(Statistics, PercentileInterpolatesAndSkipsNaN) {
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Percentile({4, kNaN, 1, 3, 2}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 1.0), 4.0);
  // p99 of 0..100 lies 99 % of the way up the sorted values.
  std::vector<double> ramp(101);
  std::iota(ramp.begin(), ramp.end(), 0.0);
  EXPECT_DOUBLE_EQ(Percentile(ramp, 0.99), 99.0);
  EXPECT_TRUE(std::isnan(Percentile({kNaN, kNaN}, 0.5)));
  EXPECT_TRUE(std::isnan(Percentile({}, 0.5)));
}

TEST(Statistics, FiniteMinMaxIgnoreNaN) {
  EXPECT_DOUBLE_EQ(FiniteMin({kNaN, 3, -2, kNaN}), -2.0);
  EXPECT_DOUBLE_EQ(FiniteMax({kNaN, 3, -2, kNaN}), 3.0);
  EXPECT_TRUE(std::isnan(FiniteMin({kNaN})));
  EXPECT_TRUE(std::isnan(FiniteMax({})));
}

TEST(Metrics, MatchTheSyntheticRun) {
  const fs::path dir = FreshDir("known");
  const testing::SyntheticRun known = testing::WriteSyntheticRun(dir.string());
  const RunMetrics m = ComputeMetrics(ReadRunData(dir.string()));

  EXPECT_EQ(m.scenario, "synthetic");
  EXPECT_EQ(m.status, "completed");
  EXPECT_EQ(m.seed, known.seed);
  EXPECT_EQ(m.steps, 4);
  EXPECT_EQ(m.planned_steps, 4);
  EXPECT_EQ(m.missed_stones, 0);
  EXPECT_EQ(m.falls, 0);

  auto abs_max = [](const std::vector<double>& v) {
    double out = 0;
    for (double x : v) out = std::max(out, std::abs(x));
    return out;
  };
  auto abs_mean = [](const std::vector<double>& v) {
    double sum = 0;
    for (double x : v) sum += std::abs(x);
    return sum / static_cast<double>(v.size());
  };
  // The CSV stores 9 significant digits.
  constexpr double kCsvTol = 1e-9;
  EXPECT_NEAR(m.length_error_max, abs_max(known.length_errors), kCsvTol);
  EXPECT_NEAR(m.length_error_mean, abs_mean(known.length_errors), kCsvTol);
  EXPECT_NEAR(m.width_error_max, abs_max(known.width_errors), kCsvTol);
  EXPECT_NEAR(m.width_error_mean, abs_mean(known.width_errors), kCsvTol);
  EXPECT_DOUBLE_EQ(m.within_tolerance_fraction, 1.0);

  for (int i = 0; i < 4; ++i) EXPECT_NEAR(m.barrier_min[i], known.h_min[i], kCsvTol) << i;
  EXPECT_LT(known.h_min[2], 0.0);  // h3 dips below zero on purpose
  EXPECT_TRUE(m.barriers_computed());
  EXPECT_FALSE(m.barriers_satisfied());

  EXPECT_EQ(m.ticks, known.ticks);
  EXPECT_EQ(m.qp_solves, known.ticks);
  EXPECT_EQ(m.qp_failures, known.qp_failures);
  EXPECT_EQ(m.qp_status_counts.at("infeasible"), 1);
  std::vector<double> sorted = known.qp_us;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_NEAR(m.qp_us_median, sorted[sorted.size() / 2], 1e-6);  // odd count: the middle one
  EXPECT_NEAR(m.qp_us_max, sorted.back(), 1e-6);
  EXPECT_LE(m.qp_us_p99, m.qp_us_max);
  EXPECT_GE(m.qp_us_p99, m.qp_us_median);

  ASSERT_EQ(m.wall_times_s.size(), 1u);
  EXPECT_EQ(m.wall_times_s[0].first, "simulate_wall_s");
  EXPECT_DOUBLE_EQ(m.wall_times_s[0].second, known.simulate_wall_s);
  fs::remove_all(dir);
}

TEST(Metrics, StandingRunHasNoPlacementsAndNoQp) {
  for (bool empty_fields : {false, true}) {
    const fs::path dir = FreshDir(empty_fields ? "standing_empty" : "standing_nan");
    testing::WriteStandingRun(dir.string(), empty_fields);
    const RunData run = ReadRunData(dir.string());
    const RunMetrics m = ComputeMetrics(run);
    EXPECT_EQ(m.steps, 0);
    EXPECT_EQ(m.planned_steps, 6);
    EXPECT_TRUE(std::isnan(m.length_error_max));
    EXPECT_TRUE(std::isnan(m.within_tolerance_fraction));
    for (double h : m.barrier_min) EXPECT_TRUE(std::isnan(h));
    EXPECT_FALSE(m.barriers_computed());
    EXPECT_FALSE(m.barriers_satisfied());  // unknown is not "satisfied"
    EXPECT_EQ(m.qp_solves, 0);
    EXPECT_EQ(m.qp_failures, 0);  // "none" is no QP, not a failed one
    EXPECT_TRUE(std::isnan(m.qp_us_median));
    // ||u|| of the constant torques 30..44 N m.
    double sq = 0;
    for (int i = 0; i < 15; ++i) sq += (30.0 + i) * (30.0 + i);
    ASSERT_EQ(run.figures.torque_norm.size(), 200u);
    EXPECT_NEAR(run.figures.torque_norm[17], std::sqrt(sq), 1e-9);
    fs::remove_all(dir);
  }
}

}  // namespace
}  // namespace stonewalk
