#include "terrain/course.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "core/error.h"
#include "core/walking_terms.h"

namespace stonewalk::terrain {
namespace {

constexpr int kMaxSteps = 10000;
constexpr double kMaxTolerance = 0.1;  // beyond this no stone-sized top holds the window
constexpr double kMaxStepLength = 2.0;
constexpr double kMaxStepWidth = 1.0;
constexpr double kQuantum = 1e-6;  // every stored coordinate lies on a micrometre grid

[[noreturn]] void Fail(const CourseSpec& spec, const std::string& key, const std::string& what) {
  throw InputError(spec.source, 0, key, what);
}

void CheckNumber(const CourseSpec& spec, double value, const std::string& key, double low,
                 double high) {
  if (!std::isfinite(value)) Fail(spec, key, "must be a finite number");
  if (value < low || value > high) {
    Fail(spec, key,
         "is " + std::to_string(value) + ", outside [" + std::to_string(low) + ", " +
             std::to_string(high) + "]");
  }
}

void CheckRange(const CourseSpec& spec, const Range& range, const std::string& key, double high) {
  CheckNumber(spec, range.min, key + ".min", 0.0, high);
  CheckNumber(spec, range.max, key + ".max", 0.0, high);
  if (range.min > range.max) Fail(spec, key, "min is larger than max");
}

double Uniform(std::mt19937_64& rng, const Range& range) {
  return range.min + (range.max - range.min) * UnitIntervalFromBits(rng());
}

double Quantise(double value) { return std::round(value / kQuantum) * kQuantum; }

Polygon Quantise(const Polygon& polygon) {
  Polygon out;
  for (const Eigen::Vector2d& p : polygon) out.emplace_back(Quantise(p.x()), Quantise(p.y()));
  return out;
}

// A random convex top holding `window`: the intersection of n half-planes with jittered
// directions, each pushed a random padding beyond the window's support line.
Polygon RandomStoneTop(const Polygon& window, const CourseSpec& spec, std::mt19937_64& rng) {
  const Eigen::Vector2d center = 0.5 * (window[0] + window[2]);
  const Eigen::Vector2d half = 0.5 * (window[2] - window[0]);
  const int vertex_choices = spec.max_stone_vertices - spec.min_stone_vertices + 1;
  Polygon top;
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int n = spec.min_stone_vertices +
                  std::min(vertex_choices - 1,
                           static_cast<int>(UnitIntervalFromBits(rng()) * vertex_choices));
    const double rotation = 2.0 * kPi * UnitIntervalFromBits(rng());
    top = Rectangle(center, Eigen::Vector2d(10.0, 10.0) + half);
    for (int i = 0; i < n; ++i) {
      const double jitter = 0.6 * (UnitIntervalFromBits(rng()) - 0.5);
      const double angle = rotation + 2.0 * kPi * (i + jitter) / n;
      const Eigen::Vector2d normal(std::cos(angle), std::sin(angle));
      const double support =
          normal.dot(center) + half.x() * std::abs(normal.x()) + half.y() * std::abs(normal.y());
      top = ClipToHalfPlane(top, {normal, support + Uniform(rng, spec.stone_padding)});
    }
    top = Simplify(top, 1e-3);
    const int vertices = static_cast<int>(top.size());
    if (vertices >= spec.min_stone_vertices && vertices <= spec.max_stone_vertices) break;
  }
  return top;
}

// A connected set of regions (platform = region 0, stone k = region k + 1) that share
// one top because their windows touch.
struct Group {
  std::vector<int> regions;
  Polygon required;  // hull of the members' window rectangles
  Polygon shape;     // hull of the members' random tops
  Polygon top;       // shape after clipping against neighbouring groups
};

Eigen::AlignedBox2d BoundingBox(const Polygon& polygon) {
  Eigen::AlignedBox2d box;
  for (const Eigen::Vector2d& p : polygon) box.extend(p);
  return box;
}

Polygon HullOfBoth(const Polygon& a, const Polygon& b) {
  std::vector<Eigen::Vector2d> points = a;
  points.insert(points.end(), b.begin(), b.end());
  return ConvexHull(points);
}

// Visits every pair of polygons whose bounding boxes come within `reach` (sweep in x).
template <typename Visit>
void ForNearbyPairs(const std::vector<Polygon>& polygons, double reach, Visit visit) {
  std::vector<Eigen::AlignedBox2d> boxes;
  for (const Polygon& polygon : polygons) boxes.push_back(BoundingBox(polygon));
  std::vector<int> order(polygons.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return boxes[a].min().x() < boxes[b].min().x() ||
           (boxes[a].min().x() == boxes[b].min().x() && a < b);
  });
  for (size_t i = 0; i < order.size(); ++i) {
    const Eigen::AlignedBox2d& a = boxes[order[i]];
    for (size_t j = i + 1; j < order.size(); ++j) {
      const Eigen::AlignedBox2d& b = boxes[order[j]];
      if (b.min().x() > a.max().x() + reach) break;
      if (b.min().y() > a.max().y() + reach || a.min().y() > b.max().y() + reach) continue;
      visit(std::min(order[i], order[j]), std::max(order[i], order[j]));
    }
  }
}

// Merges groups whose required regions come closer than the seam, until none do.
std::vector<Group> MergeTouchingGroups(std::vector<Group> groups, double seam) {
  bool merged_any = true;
  while (merged_any) {
    merged_any = false;
    std::vector<Polygon> required;
    for (const Group& group : groups) required.push_back(group.required);
    std::vector<int> parent(groups.size());
    std::iota(parent.begin(), parent.end(), 0);
    const auto root = [&](int g) {
      while (parent[g] != g) g = parent[g];
      return g;
    };
    ForNearbyPairs(required, seam, [&](int a, int b) {
      if (SeparatingAxis(required[a], required[b]).gap >= seam) return;
      const int root_a = root(a), root_b = root(b);
      if (root_a == root_b) return;
      parent[std::max(root_a, root_b)] = std::min(root_a, root_b);
      merged_any = true;
    });
    if (!merged_any) break;
    std::vector<Group> next;
    std::vector<int> next_index(groups.size(), -1);
    for (size_t g = 0; g < groups.size(); ++g) {
      const int r = root(static_cast<int>(g));
      if (next_index[r] < 0) {
        next_index[r] = static_cast<int>(next.size());
        next.push_back(groups[g]);
        continue;
      }
      Group& target = next[next_index[r]];
      target.regions.insert(target.regions.end(), groups[g].regions.begin(),
                            groups[g].regions.end());
      target.required = HullOfBoth(target.required, groups[g].required);
      target.shape = HullOfBoth(target.shape, groups[g].shape);
    }
    groups = std::move(next);
  }
  for (Group& group : groups) std::sort(group.regions.begin(), group.regions.end());
  return groups;
}

// Clips every pair of overlapping group tops along the mid-line between their required
// regions, leaving a seam; the required regions stay whole.
void ClipNeighbouringGroups(std::vector<Group>& groups, double seam) {
  std::vector<Polygon> shapes;
  for (Group& group : groups) {
    group.top = group.shape;
    shapes.push_back(group.shape);
  }
  ForNearbyPairs(shapes, seam, [&](int a, int b) {
    if (SeparatingAxis(shapes[a], shapes[b]).gap >= seam) return;
    const Separation split = SeparatingAxis(groups[a].required, groups[b].required);
    const double middle = split.a_max + 0.5 * split.gap;
    groups[a].top = ClipToHalfPlane(groups[a].top, {split.normal, middle - 0.5 * seam});
    groups[b].top = ClipToHalfPlane(groups[b].top, {-split.normal, -(middle + 0.5 * seam)});
  });
}

// The boundary between two members of a merged top, as the half-plane `own` keeps.
// Two stones split along the bisector of their targets (a Voronoi edge). The platform
// and a stone split along a line that keeps the stone's whole window on the stone's
// side (so a touchdown inside the window touches that stone only). Among the axis
// directions, the line of centres and the separating axis of the window and the
// standing sole, it takes the one that leaves the platform the standing sole whole and
// then the most of both start soles; the seam comes off the platform's side.
HalfPlane MemberBoundary(const std::vector<Polygon>& required,
                         const std::vector<Eigen::Vector2d>& centers, const Polygon& standing_sole,
                         int own, int other, double seam) {
  if (own != 0 && other != 0) {
    Eigen::Vector2d normal = centers[other] - centers[own];
    if (normal.norm() < 1e-9) normal = Eigen::Vector2d(other > own ? 1.0 : -1.0, 0.0);
    normal.normalize();
    return {normal, normal.dot(0.5 * (centers[own] + centers[other])) - 0.5 * seam};
  }
  const int stone = own == 0 ? other : own;
  const Polygon& window = required[stone];
  const Polygon& soles = required[0];
  const Eigen::Vector2d towards = centers[stone] - centers[0];
  std::vector<Eigen::Vector2d> candidates = {Eigen::Vector2d::UnitX(), Eigen::Vector2d::UnitY(),
                                             SeparatingAxis(standing_sole, window).normal};
  if (towards.norm() > 1e-9) candidates.push_back(towards.normalized());
  const double standing_area = std::abs(SignedArea(standing_sole));
  HalfPlane best{Eigen::Vector2d::UnitX(), 0.0};
  double best_score = -1.0;
  for (Eigen::Vector2d normal : candidates) {
    if (normal.dot(towards) < 0.0) normal = -normal;  // points from the platform to the stone
    double window_min = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector2d& p : window) window_min = std::min(window_min, normal.dot(p));
    const HalfPlane platform_side{normal, window_min - seam};
    const bool keeps_standing_sole =
        std::abs(SignedArea(ClipToHalfPlane(standing_sole, platform_side))) >
        (1.0 - 1e-9) * standing_area;
    const double score = (keeps_standing_sole ? 1e3 : 0.0) +
                         std::abs(SignedArea(ClipToHalfPlane(soles, platform_side)));
    if (score > best_score) {
      best_score = score;
      best = own == 0 ? platform_side : HalfPlane{-normal, -window_min};
    }
  }
  return best;
}

// Member `own`'s share of a merged top (regions index `required` and `centers`).
Polygon MemberCell(const Polygon& top, const std::vector<int>& regions,
                   const std::vector<Polygon>& required,
                   const std::vector<Eigen::Vector2d>& centers, const Polygon& standing_sole,
                   size_t own, double seam) {
  Polygon cell = top;
  for (size_t other = 0; other < regions.size(); ++other) {
    if (other == own) continue;
    cell = ClipToHalfPlane(
        cell, MemberBoundary(required, centers, standing_sole, regions[own], regions[other], seam));
  }
  return Simplify(cell, 1e-4);
}

void SetBoundingBox(const Polygon& top, double top_z, double bottom_z, Eigen::Vector3d& center,
                    Eigen::Vector3d& half_size) {
  const Eigen::AlignedBox2d box = BoundingBox(top);
  center << Quantise(box.center().x()), Quantise(box.center().y()),
      Quantise(0.5 * (top_z + bottom_z));
  half_size << Quantise(0.5 * box.sizes().x()), Quantise(0.5 * box.sizes().y()),
      Quantise(0.5 * (top_z - bottom_z));
}

}  // namespace

double UnitIntervalFromBits(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * (1.0 / 9007199254740992.0);  // 2^-53
}

void ValidateCourseSpec(const CourseSpec& spec) {
  if (spec.steps <= 0 || spec.steps > kMaxSteps) {
    Fail(spec, "terrain.steps",
         "is " + std::to_string(spec.steps) + ", must be 1.." + std::to_string(kMaxSteps));
  }
  if (!std::isfinite(spec.tolerance) || spec.tolerance < 0.0) {
    Fail(spec, "terrain.tolerance", "must be a finite number >= 0");
  }
  if (spec.tolerance > kMaxTolerance) {
    Fail(spec, "terrain.tolerance",
         "is " + std::to_string(spec.tolerance) + " m; no stone holds a window wider than ±" +
             std::to_string(kMaxTolerance) + " m");
  }
  CheckRange(spec, spec.length, "terrain.length", kMaxStepLength);
  CheckRange(spec, spec.width, "terrain.width", kMaxStepWidth);
  for (size_t i = 0; i < spec.targets.size(); ++i) {
    const std::string key = "terrain.targets[" + std::to_string(i) + "]";
    CheckNumber(spec, spec.targets[i][0], key + ".length", 0.0, kMaxStepLength);
    CheckNumber(spec, spec.targets[i][1], key + ".width", 0.0, kMaxStepWidth);
  }
  for (int axis = 0; axis < 2; ++axis) {
    CheckNumber(spec, spec.left_start[axis], "terrain.left_start", -1e3, 1e3);
    CheckNumber(spec, spec.right_start[axis], "terrain.right_start", -1e3, 1e3);
  }
  CheckNumber(spec, spec.foot_length, "terrain.foot_length", 0.01, 1.0);
  CheckNumber(spec, spec.foot_width, "terrain.foot_width", 0.01, 1.0);
  CheckNumber(spec, spec.window_margin, "terrain.window_margin", 0.0, 0.1);
  CheckNumber(spec, spec.seam, "terrain.seam", 1e-4, 0.01);
  CheckNumber(spec, spec.top_z, "terrain.top_z", -100.0, 100.0);
  CheckNumber(spec, spec.pit_floor_z, "terrain.pit_floor_z", spec.top_z - 100.0, spec.top_z - 0.1);
  CheckRange(spec, spec.stone_padding, "terrain.stone_padding", 0.2);
  if (spec.min_stone_vertices < 3 || spec.max_stone_vertices > 64 ||
      spec.min_stone_vertices > spec.max_stone_vertices) {
    Fail(spec, "terrain.min_stone_vertices", "vertex counts must satisfy 3 <= min <= max <= 64");
  }
  CheckNumber(spec, spec.platform_back, "terrain.platform_back", 0.0, 10.0);
  CheckNumber(spec, spec.platform_side, "terrain.platform_side", 0.0, 10.0);
}

Polygon WindowRectangle(const Stone& stone, const CourseSpec& spec) {
  const double slack = stone.tolerance + spec.window_margin;
  return Rectangle(stone.target,
                   Eigen::Vector2d(0.5 * spec.foot_length + slack, 0.5 * spec.foot_width + slack));
}

Course GenerateCourse(const CourseSpec& spec) {
  ValidateCourseSpec(spec);
  Course course;
  course.spec = spec;
  course.pit_floor_z = spec.pit_floor_z;
  course.bottom_z = spec.pit_floor_z - 0.02;

  // Targets: stone k = previous target + (ld_k, ±wd_k).
  std::mt19937_64 step_rng(spec.seed);
  std::mt19937_64 shape_rng(spec.seed ^ 0x5851f42d4c957f2dULL);
  Eigen::Vector2d previous = spec.right_start;  // stance foot of step 0
  for (int k = 0; k < spec.steps; ++k) {
    Stone stone;
    stone.index = k;
    stone.foot = k % 2 == 0 ? Foot::kLeft : Foot::kRight;
    if (spec.targets.empty()) {
      stone.target_length = Uniform(step_rng, spec.length);
      stone.target_width = Uniform(step_rng, spec.width);
    } else {
      const std::array<double, 2>& step = spec.targets[k % spec.targets.size()];
      stone.target_length = step[0];
      stone.target_width = step[1];
    }
    const double side = stone.foot == Foot::kLeft ? 1.0 : -1.0;
    previous += Eigen::Vector2d(stone.target_length, side * stone.target_width);
    stone.target << Quantise(previous.x()), Quantise(previous.y());
    stone.tolerance = spec.tolerance;
    stone.top_z = spec.top_z;
    course.stones.push_back(stone);
  }

  // Region 0 is the platform, region k + 1 is stone k.
  std::vector<Group> groups;
  std::vector<Eigen::Vector2d> centers;
  std::vector<Polygon> required;  // per region, before merging
  const Eigen::Vector2d sole_half(0.5 * spec.foot_length, 0.5 * spec.foot_width);
  const Eigen::AlignedBox2d soles(spec.left_start.cwiseMin(spec.right_start) - sole_half,
                                  spec.left_start.cwiseMax(spec.right_start) + sole_half);
  const Eigen::Vector2d platform_margin = Eigen::Vector2d::Constant(spec.window_margin);
  const Polygon platform_required =
      Rectangle(soles.center(), 0.5 * soles.sizes() + platform_margin);
  const Eigen::Vector2d platform_low =
      soles.min() - Eigen::Vector2d(spec.platform_back, spec.platform_side) - platform_margin;
  const Eigen::Vector2d platform_high =
      soles.max() + Eigen::Vector2d::Constant(spec.platform_side) + platform_margin;
  groups.push_back(
      {{0},
       platform_required,
       Rectangle(0.5 * (platform_low + platform_high), 0.5 * (platform_high - platform_low)),
       {}});
  centers.push_back(soles.center());
  required.push_back(platform_required);
  for (const Stone& stone : course.stones) {
    const Polygon window = WindowRectangle(stone, spec);
    groups.push_back({{stone.index + 1}, window, RandomStoneTop(window, spec, shape_rng), {}});
    centers.push_back(stone.target);
    required.push_back(window);
  }

  // The sole that stands while step 0 is taken (with the window margin).
  const Eigen::Vector2d standing_start =
      course.stones.front().foot == Foot::kLeft ? spec.right_start : spec.left_start;
  const Polygon standing_sole = Rectangle(standing_start, sole_half + platform_margin);

  groups = MergeTouchingGroups(std::move(groups), spec.seam);
  ClipNeighbouringGroups(groups, spec.seam);

  for (const Group& group : groups) {
    const Polygon support = Quantise(group.top);
    std::vector<int> stone_members;
    for (int region : group.regions) {
      if (region > 0) stone_members.push_back(region - 1);
    }
    const bool has_platform = group.regions.front() == 0;
    for (size_t m = 0; m < group.regions.size(); ++m) {
      const Polygon cell = group.regions.size() == 1
                               ? support
                               : Quantise(MemberCell(group.top, group.regions, required, centers,
                                                     standing_sole, m, spec.seam));
      const int region = group.regions[m];
      if (region == 0) {
        Platform& platform = course.start_platform;
        platform.top_z = spec.top_z;
        platform.top_polygon = cell;
        platform.merged_with = stone_members;
        SetBoundingBox(cell, spec.top_z, course.bottom_z, platform.center, platform.half_size);
        continue;
      }
      Stone& stone = course.stones[region - 1];
      stone.top_polygon = cell;
      stone.support_polygon = support;
      for (int other : stone_members) {
        if (other != stone.index) stone.merged_with.push_back(other);
      }
      stone.merged_with_platform = has_platform;
      SetBoundingBox(cell, spec.top_z, course.bottom_z, stone.center, stone.half_size);
    }
  }
  return course;
}

Eigen::Vector3d StoneColour(int index) {
  std::mt19937_64 rng(0x2545f4914f6cdd1dULL + static_cast<std::uint64_t>(index));
  const double brightness = 0.42 + 0.16 * UnitIntervalFromBits(rng());
  const double warmth = 0.05 * UnitIntervalFromBits(rng());
  return Eigen::Vector3d(brightness + warmth, brightness + 0.3 * warmth, brightness - warmth);
}

}  // namespace stonewalk::terrain
