// Convex polygon geometry in the ground plane for the stepping-stone generator:
// half-plane clipping, convex hulls, areas, containment and separating axes. All
// polygons are counter-clockwise lists of vertices without repeated end points.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace stonewalk::terrain {

using Polygon = std::vector<Eigen::Vector2d>;

// A line n·p = offset with unit normal n; its "inside" is n·p <= offset.
struct HalfPlane {
  Eigen::Vector2d normal;
  double offset;
};

// Signed area (positive when counter-clockwise).
double SignedArea(const Polygon& polygon);

// Part of a convex polygon inside the half-plane (Sutherland–Hodgman, one edge).
Polygon ClipToHalfPlane(const Polygon& polygon, const HalfPlane& half_plane);

// Counter-clockwise convex hull (Andrew's monotone chain); drops collinear points.
Polygon ConvexHull(std::vector<Eigen::Vector2d> points);

// Removes vertices closer than min_edge to their predecessor and vertices lying on the
// line through their neighbours (within min_edge / 100).
Polygon Simplify(const Polygon& polygon, double min_edge);

// True when point lies inside the convex polygon or within slack outside it.
bool ContainsPoint(const Polygon& convex, const Eigen::Vector2d& point, double slack = 0.0);

// Area of the intersection of two convex polygons.
double IntersectionArea(const Polygon& a, const Polygon& b);

// The best separating axis over both polygons' edge normals: normal points from a to
// b; gap = min over b of n·p minus max over a of n·p (negative when they overlap);
// a_max is max over a of n·p, so the mid-line is n·p = a_max + gap / 2.
struct Separation {
  Eigen::Vector2d normal;
  double a_max;
  double gap;
};
Separation SeparatingAxis(const Polygon& a, const Polygon& b);

// Axis-aligned rectangle centred at center with the given half sizes, counter-clockwise.
Polygon Rectangle(const Eigen::Vector2d& center, const Eigen::Vector2d& half_size);

}  // namespace stonewalk::terrain
