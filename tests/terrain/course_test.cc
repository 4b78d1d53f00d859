// Facts about generated courses (docs/method.md §5): stone placement from the step
// targets, windows that fit on their stones, gaps, clean merges, irregular prisms,
// determinism and input validation.
#include "terrain/course.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/walking_terms.h"
#include "paper_courses.h"
#include "terrain/polygon.h"

namespace stonewalk::terrain {
namespace {

using testing::PaperCases;
using testing::PaperSpec;

// The sole rectangle (length along x after yaw) centred at `center`.
Polygon Sole(const CourseSpec& spec, const Eigen::Vector2d& center, double yaw) {
  const Eigen::Rotation2Dd rotation(yaw);
  Polygon sole;
  for (const Eigen::Vector2d& corner :
       Rectangle(Eigen::Vector2d::Zero(), {0.5 * spec.foot_length, 0.5 * spec.foot_width})) {
    sole.push_back(center + rotation * corner);
  }
  return sole;
}

// Every foot centre a stone's window allows: its four corners (the top is convex, so
// corners suffice) and its centre.
std::vector<Eigen::Vector2d> WindowPoints(const Stone& stone) {
  std::vector<Eigen::Vector2d> points = {stone.target};
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) {
      points.push_back(stone.target + stone.tolerance * Eigen::Vector2d(sx, sy));
    }
  }
  return points;
}

bool IsConvexCounterClockwise(const Polygon& polygon) {
  const size_t n = polygon.size();
  if (n < 3) return false;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = polygon[(i + 1) % n] - polygon[i];
    const Eigen::Vector2d b = polygon[(i + 2) % n] - polygon[(i + 1) % n];
    if (a.x() * b.y() - a.y() * b.x() <= 0.0) return false;
  }
  return true;
}

// Largest deviation of an interior angle from 90 degrees (0 for a rectangle).
double MaxAngleFromRight(const Polygon& polygon) {
  double worst = 0.0;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = (polygon[(i + n - 1) % n] - polygon[i]).normalized();
    const Eigen::Vector2d b = (polygon[(i + 1) % n] - polygon[i]).normalized();
    worst = std::max(worst, std::abs(std::acos(std::clamp(a.dot(b), -1.0, 1.0)) - 0.5 * kPi));
  }
  return worst;
}

TEST(Course, StonesFollowTheStepTargets) {
  for (const auto& [name, spec] : PaperCases(7)) {
    SCOPED_TRACE(name);
    const Course course = GenerateCourse(spec);
    ASSERT_EQ(static_cast<int>(course.stones.size()), spec.steps);
    Eigen::Vector2d previous = spec.right_start;  // step 0 is taken from the right foot
    for (const Stone& stone : course.stones) {
      SCOPED_TRACE(stone.index);
      EXPECT_EQ(stone.foot, stone.index % 2 == 0 ? Foot::kLeft : Foot::kRight);
      EXPECT_GE(stone.target_length, spec.length.min);
      EXPECT_LE(stone.target_length, spec.length.max);
      EXPECT_GE(stone.target_width, spec.width.min);
      EXPECT_LE(stone.target_width, spec.width.max);
      const double side = stone.foot == Foot::kLeft ? 1.0 : -1.0;
      const Eigen::Vector2d step(stone.target_length, side * stone.target_width);
      EXPECT_NEAR((stone.target - previous - step).norm(), 0.0, 2e-6);
      EXPECT_DOUBLE_EQ(stone.tolerance, spec.tolerance);
      EXPECT_DOUBLE_EQ(stone.top_z, spec.top_z);
      previous = stone.target;
    }
  }
}

TEST(Course, ExplicitTargetsRepeatCyclically) {
  CourseSpec spec;
  spec.steps = 5;
  spec.targets = {{0.30, 0.20}, {0.40, 0.25}};
  const Course course = GenerateCourse(spec);
  for (const Stone& stone : course.stones) {
    EXPECT_DOUBLE_EQ(stone.target_length, spec.targets[stone.index % 2][0]);
    EXPECT_DOUBLE_EQ(stone.target_width, spec.targets[stone.index % 2][1]);
  }
  EXPECT_NEAR(course.stones[4].target.x(), 0.30 + 0.40 + 0.30 + 0.40 + 0.30, 1e-6);
}

TEST(Course, RandomStepsCoverTheirRange) {
  const Course course = GenerateCourse(PaperSpec({0.22, 0.50}, {0.12, 0.33}, 3, 400));
  double min_length = 1e9, max_length = -1e9, mean_width = 0.0;
  for (const Stone& stone : course.stones) {
    min_length = std::min(min_length, stone.target_length);
    max_length = std::max(max_length, stone.target_length);
    mean_width += stone.target_width / course.stones.size();
  }
  // 400 uniform draws: the extremes come within 1.5 % of the range's ends.
  EXPECT_LT(min_length, 0.22 + 0.015 * 0.28);
  EXPECT_GT(max_length, 0.50 - 0.015 * 0.28);
  EXPECT_NEAR(mean_width, 0.225, 0.01);  // mean of U(0.12, 0.33), 4 standard errors
}

// The whole sole, centred anywhere in the ±tolerance window and at the yaw it lands
// with (0 on a straight course; ±2° also fits inside the margin), lies on the flat top
// that supports the stone: its own top, or the merged top when its window touches a
// neighbour's. For a merged stone the member geoms together cover the sole.
TEST(Course, EveryWindowFitsOnItsStone) {
  int checked = 0, merged = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    for (const auto& [name, spec] : PaperCases(seed)) {
      SCOPED_TRACE(name + " seed " + std::to_string(seed));
      const Course course = GenerateCourse(spec);
      for (const Stone& stone : course.stones) {
        SCOPED_TRACE(stone.index);
        const bool is_merged = !stone.merged_with.empty() || stone.merged_with_platform;
        if (!is_merged) {
          EXPECT_EQ(stone.top_polygon, stone.support_polygon);
        }
        merged += is_merged;
        std::vector<const Polygon*> members = {&stone.top_polygon};
        for (int other : stone.merged_with) members.push_back(&course.stones[other].top_polygon);
        if (stone.merged_with_platform) members.push_back(&course.start_platform.top_polygon);
        for (const Eigen::Vector2d& center : WindowPoints(stone)) {
          for (double yaw : {0.0, -2.0 * kPi / 180, 2.0 * kPi / 180}) {
            const Polygon sole = Sole(spec, center, yaw);
            for (const Eigen::Vector2d& corner : sole) {
              ASSERT_TRUE(ContainsPoint(stone.support_polygon, corner))
                  << "corner " << corner.transpose() << " off the stone";
            }
            double covered = 0.0;
            for (const Polygon* member : members) covered += IntersectionArea(sole, *member);
            // Seams between merged members are 1 mm wide.
            EXPECT_GT(covered, (1.0 - (is_merged ? 0.02 : 1e-9)) * std::abs(SignedArea(sole)));
            ++checked;
          }
        }
      }
    }
  }
  std::printf("%d sole placements checked, %d merged stones\n", checked, merged);
}

// When stone 0's window reaches back onto the start platform (short first steps), the
// window still lies wholly on stone 0's own geom, so a touchdown there touches stone 0.
TEST(Course, WindowMergedWithThePlatformStaysOnItsOwnStone) {
  int merged = 0;
  for (double length : {0.20, 0.22, 0.24, 0.26, 0.28}) {
    CourseSpec spec = PaperSpec({0.0, 0.0}, {0.0, 0.0}, 1, 4);
    spec.targets = {{length, 0.233}};
    const Course course = GenerateCourse(spec);
    const Stone& stone = course.stones[0];
    SCOPED_TRACE(length);
    if (!stone.merged_with_platform || !stone.merged_with.empty()) continue;
    ++merged;
    EXPECT_LT(IntersectionArea(stone.top_polygon, course.start_platform.top_polygon), 1e-10);
    for (const Eigen::Vector2d& center : WindowPoints(stone)) {
      for (const Eigen::Vector2d& corner : Sole(spec, center, 0.0)) {
        EXPECT_TRUE(ContainsPoint(stone.top_polygon, corner)) << corner.transpose();
      }
    }
    // The sole that stands during step 0 (the right one) stays wholly on the platform.
    for (const Eigen::Vector2d& corner : Sole(spec, spec.right_start, 0.0)) {
      EXPECT_TRUE(ContainsPoint(course.start_platform.top_polygon, corner));
    }
  }
  EXPECT_GE(merged, 3);
}

// Geoms never overlap: merged or not, every two tops (platform included) share no area.
TEST(Course, TopsNeverOverlap) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    for (const auto& [name, spec] : PaperCases(seed)) {
      SCOPED_TRACE(name);
      const Course course = GenerateCourse(spec);
      std::vector<Polygon> tops = {course.start_platform.top_polygon};
      for (const Stone& stone : course.stones) tops.push_back(stone.top_polygon);
      for (size_t a = 0; a < tops.size(); ++a) {
        for (size_t b = a + 1; b < tops.size(); ++b) {
          EXPECT_LT(IntersectionArea(tops[a], tops[b]), 1e-10) << a << " " << b;
        }
      }
    }
  }
}

// Long steps (0.50 m): stones of one row (one foot) and consecutive stones are apart,
// so a step that misses falls into the pit.
TEST(Course, LongTargetsLeaveGapsBetweenStones) {
  CourseSpec fixed = PaperSpec({0.0, 0.0}, {0.0, 0.0}, 1, 30);
  fixed.targets = {{0.50, 0.233}};
  for (const CourseSpec& spec : {fixed, PaperSpec({0.45, 0.50}, {0.20, 0.33}, 5, 30)}) {
    const Course course = GenerateCourse(spec);
    double same_row_gap = std::numeric_limits<double>::infinity();
    double consecutive_gap = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k + 1 < course.stones.size(); ++k) {
      EXPECT_TRUE(course.stones[k].merged_with.empty());
      consecutive_gap = std::min(
          consecutive_gap,
          SeparatingAxis(course.stones[k].top_polygon, course.stones[k + 1].top_polygon).gap);
      if (k + 2 < course.stones.size()) {
        same_row_gap = std::min(
            same_row_gap,
            SeparatingAxis(course.stones[k].top_polygon, course.stones[k + 2].top_polygon).gap);
      }
    }
    std::printf("smallest gap: same row %.3f m, consecutive %.3f m\n", same_row_gap,
                consecutive_gap);
    EXPECT_GT(same_row_gap, 0.0);
    EXPECT_GT(consecutive_gap, 0.0);
    // A sole-length gap between stones of one row: 2 ld minus the two tops' reach.
    EXPECT_GT(same_row_gap, spec.foot_length);
  }
}

TEST(Course, PaperCasesKeepStonesOfOneRowApart) {
  for (const auto& [name, spec] : PaperCases(11)) {
    SCOPED_TRACE(name);
    const Course course = GenerateCourse(spec);
    for (size_t k = 0; k + 2 < course.stones.size(); ++k) {
      EXPECT_GT(SeparatingAxis(course.stones[k].top_polygon, course.stones[k + 2].top_polygon).gap,
                0.0)
          << k;
    }
  }
}

// Very short, narrow steps make windows touch: those stones share one merged top,
// their own geoms split it cleanly (no overlap, seams only) and every window fits.
TEST(Course, TouchingWindowsMergeCleanly) {
  CourseSpec spec = PaperSpec({0.0, 0.0}, {0.0, 0.0}, 2, 8);
  spec.targets = {{0.12, 0.06}};
  const Course course = GenerateCourse(spec);
  int merged = 0;
  for (const Stone& stone : course.stones) {
    if (stone.merged_with.empty()) continue;
    ++merged;
    double member_area = std::abs(SignedArea(stone.top_polygon));
    for (int other : stone.merged_with) {
      const Stone& neighbour = course.stones[other];
      EXPECT_EQ(neighbour.support_polygon, stone.support_polygon);
      EXPECT_LT(IntersectionArea(stone.top_polygon, neighbour.top_polygon), 1e-10);
      member_area += std::abs(SignedArea(neighbour.top_polygon));
    }
    if (stone.merged_with_platform) {
      member_area += std::abs(SignedArea(course.start_platform.top_polygon));
    }
    const double support_area = std::abs(SignedArea(stone.support_polygon));
    EXPECT_LE(member_area, support_area + 1e-9);
    EXPECT_GT(member_area, 0.95 * support_area);  // lost only to 1 mm seams
    for (const Eigen::Vector2d& center : WindowPoints(stone)) {
      for (const Eigen::Vector2d& corner : Sole(spec, center, 0.0)) {
        EXPECT_TRUE(ContainsPoint(stone.support_polygon, corner));
      }
    }
  }
  EXPECT_GT(merged, 0);
}

TEST(Course, PitIsDeepAndPrismsReachBelowIt) {
  const Course course = GenerateCourse(PaperCases(1)[3].spec);
  EXPECT_LE(course.pit_floor_z, course.spec.top_z - 0.5);  // a missed step is a fall
  EXPECT_LT(course.bottom_z, course.pit_floor_z);
  for (const Stone& stone : course.stones) {
    EXPECT_NEAR(stone.center.z() - stone.half_size.z(), course.bottom_z, 1e-6);
    EXPECT_NEAR(stone.center.z() + stone.half_size.z(), stone.top_z, 1e-6);
  }
}

// Stones are irregular convex prisms: tops differ in vertex count, area and shape,
// and none is a rectangle.
TEST(Course, StonesAreIrregularNotIdenticalBoxes) {
  const Course course = GenerateCourse(PaperCases(1)[0].spec);  // flat: identical targets
  std::set<size_t> vertex_counts;
  std::vector<double> areas;
  for (const Stone& stone : course.stones) {
    SCOPED_TRACE(stone.index);
    EXPECT_TRUE(IsConvexCounterClockwise(stone.top_polygon));
    EXPECT_GE(stone.top_polygon.size(), 5u);
    EXPECT_GT(MaxAngleFromRight(stone.top_polygon), 10.0 * kPi / 180);
    vertex_counts.insert(stone.top_polygon.size());
    areas.push_back(std::abs(SignedArea(stone.top_polygon)));
  }
  EXPECT_GE(vertex_counts.size(), 3u);
  double mean = 0.0, variance = 0.0;
  for (double area : areas) mean += area / areas.size();
  for (double area : areas) variance += (area - mean) * (area - mean) / areas.size();
  std::printf("top area mean %.4f m^2, std %.4f m^2, %zu vertex counts\n", mean,
              std::sqrt(variance), vertex_counts.size());
  EXPECT_GT(std::sqrt(variance), 0.03 * mean);
}

TEST(Course, SameSpecSameCourseDifferentSeedDifferentCourse) {
  const CourseSpec spec = PaperCases(42)[3].spec;
  const Course a = GenerateCourse(spec);
  const Course b = GenerateCourse(spec);
  CourseSpec other = spec;
  other.seed = 43;
  const Course c = GenerateCourse(other);
  ASSERT_EQ(a.stones.size(), b.stones.size());
  int differing = 0;
  for (size_t k = 0; k < a.stones.size(); ++k) {
    EXPECT_EQ(a.stones[k].target, b.stones[k].target);
    EXPECT_EQ(a.stones[k].top_polygon, b.stones[k].top_polygon);
    differing += a.stones[k].top_polygon != c.stones[k].top_polygon;
  }
  EXPECT_EQ(differing, static_cast<int>(a.stones.size()));
}

// Bad specs raise stonewalk::InputError naming the key.
TEST(CourseSpecValidation, RejectsBadSpecs) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    std::string key;
    CourseSpec spec;
  };
  std::vector<Case> cases;
  const CourseSpec good = PaperCases(1)[3].spec;
  EXPECT_NO_THROW(ValidateCourseSpec(good));
  const auto with = [&](const std::string& key, auto change) {
    CourseSpec spec = good;
    change(spec);
    cases.push_back({key, spec});
  };
  with("terrain.length.min", [](CourseSpec& s) { s.length.min = -0.1; });
  with("terrain.length.max", [&](CourseSpec& s) { s.length.max = nan; });
  with("terrain.width.min", [&](CourseSpec& s) { s.width.min = nan; });
  with("terrain.width.max", [](CourseSpec& s) { s.width.max = -0.3; });
  with("terrain.length", [](CourseSpec& s) { s.length = {0.47, 0.24}; });
  with("terrain.width", [](CourseSpec& s) { s.width = {0.33, 0.20}; });
  with("terrain.tolerance", [](CourseSpec& s) { s.tolerance = 0.5; });
  with("terrain.tolerance", [](CourseSpec& s) { s.tolerance = -0.01; });
  with("terrain.tolerance", [&](CourseSpec& s) { s.tolerance = nan; });
  with("terrain.steps", [](CourseSpec& s) { s.steps = 0; });
  with("terrain.steps", [](CourseSpec& s) { s.steps = -3; });
  with("terrain.targets[1].length", [&](CourseSpec& s) { s.targets = {{0.3, 0.2}, {nan, 0.2}}; });
  with("terrain.targets[0].width", [](CourseSpec& s) { s.targets = {{0.3, -0.2}}; });
  for (const Case& c : cases) {
    SCOPED_TRACE(c.key);
    try {
      ValidateCourseSpec(c.spec);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& error) {
      EXPECT_EQ(error.key(), c.key) << error.what();
    }
    EXPECT_THROW(GenerateCourse(c.spec), InputError);
  }
}

}  // namespace
}  // namespace stonewalk::terrain
