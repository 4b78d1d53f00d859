// Procedural visual shells for the DURUS-like robot. Each link gets a closed triangle
// mesh built from rounded boxes (superellipsoids) and tapered capsules, authored in
// the link's own body frame (metres, x forward, y left, z up) so the MJCF can place it
// with a zero-offset visual geom. The meshes are looks only: collision and inertia
// come from the simple geoms and explicit <inertial> elements in durus.xml.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace stonewalk {

// An indexed triangle mesh; faces are counter-clockwise seen from outside.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;

  // Appends another closed shell (the union is drawn, not booleaned).
  void Append(const TriangleMesh& other);
};

// Rounded box |x/a|^(2/e) + |y/b|^(2/e) + |z/c|^(2/e) = 1 (e = 1 ellipsoid, e -> 0 box).
TriangleMesh RoundedBox(const Eigen::Vector3d& center, const Eigen::Vector3d& half_extents,
                        double roundness, int segments);

// Capsule whose radius tapers linearly from radius_a at point a to radius_b at b, with
// hemispherical caps; cross-sections are stretched by `cross_scale` (x, y in the
// capsule's frame) to give flattened limbs.
TriangleMesh TaperedCapsule(const Eigen::Vector3d& a, double radius_a, const Eigen::Vector3d& b,
                            double radius_b, const Eigen::Vector2d& cross_scale, int segments);

// One named link shell.
struct LinkMesh {
  std::string name;  // file stem, e.g. "torso" -> torso.stl
  TriangleMesh mesh;
};

// The robot's link shells: torso (with head and fixed arms), pelvis, hip_yaw, hip_roll,
// thigh, shin, ankle, foot. Legs are modelled once (left) and shared by both sides.
std::vector<LinkMesh> DurusLinkMeshes();

// Writes `mesh` as binary STL through Assimp's exporter; throws std::runtime_error
// with Assimp's message on failure.
void WriteBinaryStl(const TriangleMesh& mesh, const std::string& path);

}  // namespace stonewalk
