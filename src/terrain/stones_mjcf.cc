#include "terrain/stones_mjcf.h"

#include <Eigen/Geometry>
#include <cstdio>

namespace stonewalk::terrain {
namespace {

// Contact on stone tops: stiff and critically damped (docs/method.md §8), friction 1.
constexpr const char* kContact =
    R"(solref="0.002 1" solimp="0.95 0.99 0.001" friction="1 0.005 0.0001")";

std::string Fixed(double value) {
  char text[48];
  std::snprintf(text, sizeof(text), "%.6f", value + 0.0);
  const std::string out = text;
  return out == "-0.000000" ? "0.000000" : out;
}

std::string Numbers(std::initializer_list<double> values) {
  std::string out;
  for (double value : values) out += (out.empty() ? "" : " ") + Fixed(value);
  return out;
}

// One mesh asset (vertices relative to `center`, so the floats stay precise far out)
// and its material.
void AppendPrismAsset(const std::string& name, const Polygon& top, double top_z, double bottom_z,
                      const Eigen::Vector3d& center, const Eigen::Vector3d& colour,
                      std::string& assets) {
  const Prism prism = MakePrism(top, top_z, bottom_z);
  std::string vertices;
  for (const Eigen::Vector3d& v : prism.vertices) {
    const Eigen::Vector3d local = v - center;
    vertices += (vertices.empty() ? "" : "  ") + Numbers({local.x(), local.y(), local.z()});
  }
  std::string faces;
  for (const auto& t : prism.triangles) {
    faces += (faces.empty() ? "" : "  ") + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " +
             std::to_string(t[2]);
  }
  assets += "    <material name=\"" + name + "_material\" rgba=\"" +
            Numbers({colour.x(), colour.y(), colour.z(), 1.0}) +
            "\" specular=\"0.1\" shininess=\"0.1\"/>\n";
  assets +=
      "    <mesh name=\"" + name + "_mesh\" vertex=\"" + vertices + "\" face=\"" + faces + "\"/>\n";
}

std::string PrismGeom(const std::string& name, const Eigen::Vector3d& center) {
  return "    <geom name=\"" + name + "\" type=\"mesh\" mesh=\"" + name + "_mesh\" material=\"" +
         name + "_material\" pos=\"" + Numbers({center.x(), center.y(), center.z()}) + "\" " +
         kContact + "/>\n";
}

}  // namespace

Prism MakePrism(const Polygon& top, double top_z, double bottom_z) {
  Prism prism;
  const int n = static_cast<int>(top.size());
  for (const Eigen::Vector2d& p : top) prism.vertices.emplace_back(p.x(), p.y(), top_z);
  for (const Eigen::Vector2d& p : top) prism.vertices.emplace_back(p.x(), p.y(), bottom_z);
  for (int i = 1; i + 1 < n; ++i) {
    prism.triangles.push_back({0, i, i + 1});          // top, normal +z
    prism.triangles.push_back({n, n + i + 1, n + i});  // bottom, normal -z
  }
  for (int i = 0; i < n; ++i) {  // sides, outward for a counter-clockwise top
    const int next = (i + 1) % n;
    prism.triangles.push_back({i, n + i, n + next});
    prism.triangles.push_back({i, n + next, next});
  }
  return prism;
}

MjcfFragments StonesToMjcf(const Course& course) {
  MjcfFragments out;
  const Platform& platform = course.start_platform;
  Eigen::AlignedBox2d extent;
  for (const Eigen::Vector2d& p : platform.top_polygon) extent.extend(p);
  for (const Stone& stone : course.stones) {
    for (const Eigen::Vector2d& p : stone.top_polygon) extent.extend(p);
  }
  const Eigen::Vector2d floor_center = extent.center();
  const Eigen::Vector2d floor_half = 0.5 * extent.sizes() + Eigen::Vector2d::Constant(1.0);

  out.assets += "    <material name=\"pit_floor_material\" rgba=\"0.16 0.15 0.14 1\"/>\n";
  out.worldbody += "    <geom name=\"pit_floor\" type=\"plane\" pos=\"" +
                   Numbers({floor_center.x(), floor_center.y(), course.pit_floor_z}) +
                   "\" size=\"" + Numbers({floor_half.x(), floor_half.y(), 0.5}) +
                   "\" material=\"pit_floor_material\" " + kContact + "/>\n";
  AppendPrismAsset("start_platform", platform.top_polygon, platform.top_z, course.bottom_z,
                   platform.center, Eigen::Vector3d(0.55, 0.53, 0.50), out.assets);
  out.worldbody += PrismGeom("start_platform", platform.center);
  for (const Stone& stone : course.stones) {
    const std::string name = "stone_" + std::to_string(stone.index);
    AppendPrismAsset(name, stone.top_polygon, stone.top_z, course.bottom_z, stone.center,
                     StoneColour(stone.index), out.assets);
    out.worldbody += PrismGeom(name, stone.center);
  }
  return out;
}

std::string CourseToMjcf(const Course& course) {
  const MjcfFragments fragments = StonesToMjcf(course);
  return "<mujoco model=\"stonewalk_course\">\n"
         "  <option timestep=\"0.001\">\n"
         "    <flag multiccd=\"enable\"/>\n"
         "  </option>\n"
         "  <asset>\n" +
         fragments.assets +
         "  </asset>\n"
         "  <worldbody>\n"
         "    <light directional=\"true\" pos=\"0 0 5\" dir=\"0 0 -1\"/>\n" +
         fragments.worldbody +
         "  </worldbody>\n"
         "</mujoco>\n";
}

}  // namespace stonewalk::terrain
