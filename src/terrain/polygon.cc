#include "terrain/polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stonewalk::terrain {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace

double SignedArea(const Polygon& polygon) {
  double twice_area = 0.0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    twice_area += Cross(polygon[i], polygon[(i + 1) % polygon.size()]);
  }
  return 0.5 * twice_area;
}

Polygon ClipToHalfPlane(const Polygon& polygon, const HalfPlane& half_plane) {
  Polygon clipped;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& current = polygon[i];
    const Eigen::Vector2d& next = polygon[(i + 1) % polygon.size()];
    const double current_excess = half_plane.normal.dot(current) - half_plane.offset;
    const double next_excess = half_plane.normal.dot(next) - half_plane.offset;
    if (current_excess <= 0.0) clipped.push_back(current);
    if ((current_excess < 0.0 && next_excess > 0.0) ||
        (current_excess > 0.0 && next_excess < 0.0)) {
      const double fraction = current_excess / (current_excess - next_excess);
      clipped.push_back(current + fraction * (next - current));
    }
  }
  return clipped;
}

Polygon ConvexHull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  Polygon hull(2 * points.size());
  size_t count = 0;
  const auto turns_left = [&](const Eigen::Vector2d& p) {
    return Cross(hull[count - 1] - hull[count - 2], p - hull[count - 2]) > 0.0;
  };
  for (const Eigen::Vector2d& p : points) {  // lower chain
    while (count >= 2 && !turns_left(p)) --count;
    hull[count++] = p;
  }
  const size_t lower_size = count + 1;
  for (auto it = points.rbegin() + 1; it != points.rend(); ++it) {  // upper chain
    while (count >= lower_size && !turns_left(*it)) --count;
    hull[count++] = *it;
  }
  hull.resize(count - 1);
  return hull;
}

Polygon Simplify(const Polygon& polygon, double min_edge) {
  Polygon without_duplicates;
  for (const Eigen::Vector2d& p : polygon) {
    if (without_duplicates.empty() || (p - without_duplicates.back()).norm() >= min_edge) {
      without_duplicates.push_back(p);
    }
  }
  while (without_duplicates.size() > 1 &&
         (without_duplicates.front() - without_duplicates.back()).norm() < min_edge) {
    without_duplicates.pop_back();
  }
  Polygon simplified;
  const size_t n = without_duplicates.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& previous = without_duplicates[(i + n - 1) % n];
    const Eigen::Vector2d& current = without_duplicates[i];
    const Eigen::Vector2d& next = without_duplicates[(i + 1) % n];
    const double chord = (next - previous).norm();
    const double distance_from_chord =
        chord > 0.0 ? std::abs(Cross(next - previous, current - previous)) / chord : 0.0;
    if (distance_from_chord > min_edge / 100.0) simplified.push_back(current);
  }
  return simplified;
}

bool ContainsPoint(const Polygon& convex, const Eigen::Vector2d& point, double slack) {
  for (size_t i = 0; i < convex.size(); ++i) {
    const Eigen::Vector2d edge = convex[(i + 1) % convex.size()] - convex[i];
    const double outside = -Cross(edge, point - convex[i]) / edge.norm();
    if (outside > slack) return false;
  }
  return !convex.empty();
}

double IntersectionArea(const Polygon& a, const Polygon& b) {
  Polygon clipped = a;
  for (size_t i = 0; i < b.size() && !clipped.empty(); ++i) {
    const Eigen::Vector2d edge = b[(i + 1) % b.size()] - b[i];
    const Eigen::Vector2d outward = Eigen::Vector2d(edge.y(), -edge.x()).normalized();
    clipped = ClipToHalfPlane(clipped, {outward, outward.dot(b[i])});
  }
  return clipped.size() < 3 ? 0.0 : std::abs(SignedArea(clipped));
}

Separation SeparatingAxis(const Polygon& a, const Polygon& b) {
  Separation best{Eigen::Vector2d::UnitX(), 0.0, -std::numeric_limits<double>::infinity()};
  const auto try_edges_of = [&](const Polygon& polygon) {
    for (size_t i = 0; i < polygon.size(); ++i) {
      const Eigen::Vector2d edge = polygon[(i + 1) % polygon.size()] - polygon[i];
      Eigen::Vector2d normal = Eigen::Vector2d(edge.y(), -edge.x()).normalized();
      double a_max = -std::numeric_limits<double>::infinity();
      double a_min = std::numeric_limits<double>::infinity();
      double b_max = -std::numeric_limits<double>::infinity();
      double b_min = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector2d& p : a) {
        a_max = std::max(a_max, normal.dot(p));
        a_min = std::min(a_min, normal.dot(p));
      }
      for (const Eigen::Vector2d& p : b) {
        b_max = std::max(b_max, normal.dot(p));
        b_min = std::min(b_min, normal.dot(p));
      }
      if (b_min - a_max > best.gap) best = {normal, a_max, b_min - a_max};
      if (a_min - b_max > best.gap) best = {-normal, -a_min, a_min - b_max};
    }
  };
  try_edges_of(a);
  try_edges_of(b);
  return best;
}

Polygon Rectangle(const Eigen::Vector2d& center, const Eigen::Vector2d& half_size) {
  return {center + Eigen::Vector2d(-half_size.x(), -half_size.y()),
          center + Eigen::Vector2d(half_size.x(), -half_size.y()),
          center + Eigen::Vector2d(half_size.x(), half_size.y()),
          center + Eigen::Vector2d(-half_size.x(), half_size.y())};
}

}  // namespace stonewalk::terrain
