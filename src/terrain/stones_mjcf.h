// MJCF for a course: every stone (and the start platform) as a welded mesh prism with
// inline vertex and face data, a pit floor plane below, stiff contact parameters and
// stone-coloured materials. The fragments go into the scene the simulator assembles;
// CourseToMjcf wraps them in a document that MuJoCo loads on its own.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "terrain/course.h"

namespace stonewalk::terrain {

struct MjcfFragments {
  std::string assets;     // children of <asset>: materials and meshes
  std::string worldbody;  // children of <worldbody>: geoms pit_floor, start_platform, stone_<k>
};

MjcfFragments StonesToMjcf(const Course& course);

// A complete <mujoco> document holding only the terrain (timestep 1 ms, as the robot model;
// multiccd on so flat boxes get several contacts on a mesh top, one light).
std::string CourseToMjcf(const Course& course);

// Triangulated closed prism from `bottom_z` to `top_z` under a counter-clockwise
// convex top: vertices (top ring, then bottom ring) and outward-facing triangles.
struct Prism {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};
Prism MakePrism(const Polygon& top, double top_z, double bottom_z);

}  // namespace stonewalk::terrain
