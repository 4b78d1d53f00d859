// Seeded stepping-stone course generator (docs/method.md §5): one stone per
// step whose flat top holds the whole sole for any foot centre inside the ±tolerance
// window around the step target, a start platform under both feet of the `stand`
// keyframe, and a pit about 1 m deep between stones. Pure geometry: no MuJoCo, no I/O.
//
// Overlap policy. Every stone first gets an irregular convex top containing its
// window rectangle. Where two tops would overlap and their windows are separable,
// both tops are clipped along the mid-line of the separating axis of the windows,
// leaving a seam of `seam` metres, so no two geoms share a face. Where the windows
// themselves touch (very short and narrow steps, or stone 0 right in front of the
// platform), the stones (and possibly the platform) merge: their common top is the
// convex hull of their shapes (`support_polygon`, the same for every member), and each
// member's own geom is its share of that top, again with a seam: two stones split along
// the bisector of their targets; the platform and a stone split along a line that
// keeps the stone's whole window on the stone's geom, so a touchdown inside the window
// touches that stone only (the start soles may then reach onto it). Windows are always
// inside `support_polygon`; for unmerged stones `top_polygon == support_polygon`.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/walking_terms.h"
#include "terrain/polygon.h"

namespace stonewalk::terrain {

// A closed interval [min, max].
struct Range {
  double min;
  double max;
};

struct CourseSpec {
  // Seed of the course's random generators (step sizes and stone shapes).
  std::uint64_t seed = 0;
  // Number of steps, one stone per step (1..10000).
  int steps = 10;
  // Half-width of the landing window in length and in width, metres (eq. 37).
  double tolerance = 0.025;
  // Step length ld_k drawn uniformly from this range, metres.
  Range length{0.366, 0.366};
  // Step width wd_k drawn uniformly from this range, metres.
  Range width{0.233, 0.233};
  // Explicit (length, width) per step; when non-empty it replaces the ranges and is
  // repeated cyclically if `steps` exceeds its size.
  std::vector<std::array<double, 2>> targets;
  // Sole centres of the `stand` keyframe, metres.
  Eigen::Vector2d left_start{0.0, 0.1165};
  Eigen::Vector2d right_start{0.0, -0.1165};
  // Sole size (x along the toe, y across), metres.
  double foot_length = 0.24;
  double foot_width = 0.10;
  // Extra clearance between the sole's extreme window positions and a stone edge.
  double window_margin = 0.005;
  // Width of the seam left between clipped neighbouring tops, metres.
  double seam = 0.001;
  // Height of every stone top and of the platform top, metres.
  double top_z = 0.0;
  // Height of the pit floor, metres; stones reach 2 cm below it.
  double pit_floor_z = -1.0;
  // Random outward padding of a stone's edges beyond its window rectangle, metres.
  Range stone_padding{0.004, 0.03};
  // Number of edges of a freshly generated stone top (before any clipping).
  int min_stone_vertices = 6;
  int max_stone_vertices = 10;
  // How far the platform reaches behind and beside the start soles, metres.
  double platform_back = 0.3;
  double platform_side = 0.05;
  // File the spec came from, used in error messages ("" when built in code).
  std::string source;
};

struct Stone {
  int index = 0;
  Foot foot = Foot::kLeft;
  // Where the sole centre should land.
  Eigen::Vector2d target = Eigen::Vector2d::Zero();
  double tolerance = 0.0;
  double top_z = 0.0;
  // This stone's own flat top (its geom), counter-clockwise.
  Polygon top_polygon;
  // Top that supports the window: the merged top when merged, else top_polygon.
  Polygon support_polygon;
  // Other members of this stone's merge group (stone indices), empty when unmerged.
  std::vector<int> merged_with;
  bool merged_with_platform = false;
  // Bounding box of the stone's prism.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();
  // The step (ld_k, wd_k) that placed this stone.
  double target_length = 0.0;
  double target_width = 0.0;
};

struct Platform {
  double top_z = 0.0;
  Polygon top_polygon;
  // Stones merged with the platform (possibly only stone 0), empty when none.
  std::vector<int> merged_with;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();
};

struct Course {
  CourseSpec spec;
  Platform start_platform;
  std::vector<Stone> stones;
  // Bottom of every prism (below the pit floor so no face lies on the floor plane).
  double bottom_z = 0.0;
  double pit_floor_z = 0.0;
};

// Throws stonewalk::InputError naming the key ("terrain.tolerance", ...) for any value
// a course cannot be built from.
void ValidateCourseSpec(const CourseSpec& spec);

// Validates the spec and builds the course; same spec, same course, on every platform.
Course GenerateCourse(const CourseSpec& spec);

// The rectangle the sole covers for every foot centre in the stone's window, plus the
// spec's margin: half sizes (foot_length/2 + tol + margin, foot_width/2 + tol + margin).
Polygon WindowRectangle(const Stone& stone, const CourseSpec& spec);

// A stone-like colour (grey-brown, varied per index, deterministic), RGB in [0, 1].
Eigen::Vector3d StoneColour(int index);

// Uniform double in [0, 1) from the top 53 bits of a 64-bit draw (portable, unlike
// std::uniform_real_distribution).
double UnitIntervalFromBits(std::uint64_t bits);

}  // namespace stonewalk::terrain
