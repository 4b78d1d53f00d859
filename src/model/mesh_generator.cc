#include "model/mesh_generator.h"

#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <assimp/Exporter.hpp>
#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>

#include "core/walking_terms.h"

namespace stonewalk {
namespace {

// Signed power used by the superellipsoid parametrisation.
double SignedPow(double value, double exponent) {
  return std::copysign(std::pow(std::abs(value), exponent), value);
}

// A closed surface with the topology of a sphere: a bottom pole, `rings` - 1 latitude
// rings of `segments` points each, and a top pole. `point(latitude, longitude)` maps
// latitude in [-pi/2, pi/2] and longitude in [0, 2 pi) to the surface.
TriangleMesh SphereTopology(int rings, int segments,
                            const std::function<Eigen::Vector3d(double, double)>& point) {
  TriangleMesh mesh;
  mesh.vertices.push_back(point(-kPi / 2, 0.0));
  for (int ring = 1; ring < rings; ++ring) {
    const double latitude = -kPi / 2 + kPi * ring / rings;
    for (int segment = 0; segment < segments; ++segment) {
      mesh.vertices.push_back(point(latitude, 2 * kPi * segment / segments));
    }
  }
  mesh.vertices.push_back(point(kPi / 2, 0.0));
  const int top = static_cast<int>(mesh.vertices.size()) - 1;
  auto ring_vertex = [segments](int ring, int segment) {
    return 1 + (ring - 1) * segments + segment % segments;
  };
  for (int segment = 0; segment < segments; ++segment) {
    mesh.faces.push_back({0, ring_vertex(1, segment + 1), ring_vertex(1, segment)});
    mesh.faces.push_back(
        {top, ring_vertex(rings - 1, segment), ring_vertex(rings - 1, segment + 1)});
  }
  for (int ring = 1; ring + 1 < rings; ++ring) {
    for (int segment = 0; segment < segments; ++segment) {
      const int a = ring_vertex(ring, segment);
      const int b = ring_vertex(ring, segment + 1);
      const int c = ring_vertex(ring + 1, segment + 1);
      const int d = ring_vertex(ring + 1, segment);
      mesh.faces.push_back({a, b, c});
      mesh.faces.push_back({a, c, d});
    }
  }
  return mesh;
}

constexpr int kSegments = 28;

}  // namespace

void TriangleMesh::Append(const TriangleMesh& other) {
  const int offset = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& face : other.faces) {
    faces.push_back({face[0] + offset, face[1] + offset, face[2] + offset});
  }
}

TriangleMesh RoundedBox(const Eigen::Vector3d& center, const Eigen::Vector3d& half_extents,
                        double roundness, int segments) {
  return SphereTopology(segments / 2, segments, [&](double latitude, double longitude) {
    const double horizontal = SignedPow(std::cos(latitude), roundness);
    return Eigen::Vector3d(
        center.x() + half_extents.x() * horizontal * SignedPow(std::cos(longitude), roundness),
        center.y() + half_extents.y() * horizontal * SignedPow(std::sin(longitude), roundness),
        center.z() + half_extents.z() * SignedPow(std::sin(latitude), roundness));
  });
}

TriangleMesh TaperedCapsule(const Eigen::Vector3d& a, double radius_a, const Eigen::Vector3d& b,
                            double radius_b, const Eigen::Vector2d& cross_scale, int segments) {
  const Eigen::Vector3d axis = b - a;
  const double length = axis.norm();
  const Eigen::Matrix3d rotation =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis / length)
          .toRotationMatrix();
  // Lower half of the latitudes is the cap around a, upper half the cap around b.
  return SphereTopology(segments / 2 + 1, segments, [&](double latitude, double longitude) {
    const bool upper = latitude >= 0.0;
    const double radius = upper ? radius_b : radius_a;
    const double height = (upper ? length : 0.0) + radius * std::sin(latitude);
    const double ring = radius * std::cos(latitude);
    const Eigen::Vector3d local(cross_scale.x() * ring * std::cos(longitude),
                                cross_scale.y() * ring * std::sin(longitude), height);
    return Eigen::Vector3d(a + rotation * local);
  });
}

std::vector<LinkMesh> DurusLinkMeshes() {
  using V = Eigen::Vector3d;
  const Eigen::Vector2d round(1.0, 1.0);
  std::vector<LinkMesh> links;

  // Torso frame: waist pitch axis. Chest, battery pack, neck, head with visor, and the
  // (unactuated, rigidly held) arms, whose mass is part of the torso's 29 kg.
  TriangleMesh torso = RoundedBox(V(-0.005, 0, 0.09), V(0.10, 0.13, 0.08), 0.5, kSegments);
  torso.Append(RoundedBox(V(-0.01, 0, 0.30), V(0.13, 0.18, 0.17), 0.4, kSegments));
  torso.Append(RoundedBox(V(-0.15, 0, 0.28), V(0.04, 0.13, 0.13), 0.3, kSegments));
  torso.Append(TaperedCapsule(V(0, 0, 0.44), 0.045, V(0, 0, 0.50), 0.04, round, kSegments));
  torso.Append(RoundedBox(V(0, 0, 0.57), V(0.095, 0.08, 0.085), 0.7, kSegments));
  torso.Append(RoundedBox(V(0.075, 0, 0.575), V(0.03, 0.065, 0.035), 0.4, kSegments));
  for (const double side : {1.0, -1.0}) {
    torso.Append(RoundedBox(V(-0.01, side * 0.215, 0.41), V(0.06, 0.05, 0.06), 0.6, kSegments));
    torso.Append(TaperedCapsule(V(-0.01, side * 0.235, 0.38), 0.045, V(-0.01, side * 0.245, 0.14),
                                0.038, round, kSegments));
    torso.Append(TaperedCapsule(V(-0.01, side * 0.245, 0.14), 0.038, V(0.12, side * 0.235, 0.03),
                                0.032, round, kSegments));
    torso.Append(RoundedBox(V(0.15, side * 0.235, 0.01), V(0.04, 0.025, 0.045), 0.7, kSegments));
  }
  links.push_back({"torso", torso});

  // Pelvis frame: free-joint origin; the waist column covers the waist yaw/roll links.
  TriangleMesh pelvis = RoundedBox(V(0, 0, -0.005), V(0.10, 0.15, 0.07), 0.45, kSegments);
  pelvis.Append(TaperedCapsule(V(0, 0, 0.03), 0.065, V(0, 0, 0.13), 0.065,
                               Eigen::Vector2d(1.3, 1.6), kSegments));
  links.push_back({"pelvis", pelvis});

  // Hip motor housings, frame at the hip point.
  links.push_back(
      {"hip_yaw", TaperedCapsule(V(0, 0, 0.0), 0.055, V(0, 0, 0.06), 0.055, round, kSegments)});
  links.push_back(
      {"hip_roll", TaperedCapsule(V(-0.07, 0, 0), 0.06, V(0.07, 0, 0), 0.06, round, kSegments)});

  // Thigh frame: hip pitch axis; knee 0.44 m below.
  TriangleMesh thigh = TaperedCapsule(V(0, 0, -0.03), 0.08, V(0, 0, -0.40), 0.058,
                                      Eigen::Vector2d(1.0, 0.85), kSegments);
  thigh.Append(RoundedBox(V(0.025, 0, -0.18), V(0.06, 0.06, 0.14), 0.8, kSegments));
  thigh.Append(
      TaperedCapsule(V(0, -0.045, -0.44), 0.05, V(0, 0.045, -0.44), 0.05, round, kSegments));
  links.push_back({"thigh", thigh});

  // Shin frame: knee axis; ankle 0.44 m below.
  TriangleMesh shin = TaperedCapsule(V(0, 0, -0.03), 0.055, V(0, 0, -0.40), 0.038,
                                     Eigen::Vector2d(1.0, 0.9), kSegments);
  shin.Append(RoundedBox(V(-0.02, 0, -0.15), V(0.055, 0.05, 0.11), 0.8, kSegments));
  links.push_back({"shin", shin});

  // Ankle frame: the ankle pitch/roll axes' intersection.
  links.push_back(
      {"ankle", TaperedCapsule(V(0, -0.04, 0), 0.035, V(0, 0.04, 0), 0.035, round, kSegments)});

  // Foot frame: sole-bottom centre (z = 0 is the ground contact plane).
  TriangleMesh foot = RoundedBox(V(0, 0, 0.016), V(0.12, 0.05, 0.016), 0.25, kSegments);
  foot.Append(RoundedBox(V(-0.005, 0, 0.045), V(0.075, 0.042, 0.03), 0.6, kSegments));
  foot.Append(RoundedBox(V(0.08, 0, 0.03), V(0.04, 0.045, 0.02), 0.6, kSegments));
  links.push_back({"foot", foot});
  return links;
}

void WriteBinaryStl(const TriangleMesh& mesh, const std::string& path) {
  // aiScene's destructor frees every node, mesh and array below, so each allocation is
  // handed to the scene with release().
  aiScene scene;
  scene.mNumMaterials = 1;
  scene.mMaterials = std::make_unique<aiMaterial*[]>(1).release();
  scene.mMaterials[0] = std::make_unique<aiMaterial>().release();

  auto ai_mesh = std::make_unique<aiMesh>();
  ai_mesh->mMaterialIndex = 0;
  ai_mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  ai_mesh->mNumVertices = static_cast<unsigned int>(mesh.vertices.size());
  ai_mesh->mVertices = std::make_unique<aiVector3D[]>(mesh.vertices.size()).release();
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    ai_mesh->mVertices[i] = aiVector3D(static_cast<ai_real>(v.x()), static_cast<ai_real>(v.y()),
                                       static_cast<ai_real>(v.z()));
  }
  ai_mesh->mNumFaces = static_cast<unsigned int>(mesh.faces.size());
  ai_mesh->mFaces = std::make_unique<aiFace[]>(mesh.faces.size()).release();
  for (size_t i = 0; i < mesh.faces.size(); ++i) {
    aiFace& face = ai_mesh->mFaces[i];
    face.mNumIndices = 3;
    face.mIndices = std::make_unique<unsigned int[]>(3).release();
    for (int k = 0; k < 3; ++k) face.mIndices[k] = static_cast<unsigned int>(mesh.faces[i][k]);
  }
  scene.mNumMeshes = 1;
  scene.mMeshes = std::make_unique<aiMesh*[]>(1).release();
  scene.mMeshes[0] = ai_mesh.release();

  scene.mRootNode = std::make_unique<aiNode>().release();
  scene.mRootNode->mNumMeshes = 1;
  scene.mRootNode->mMeshes = std::make_unique<unsigned int[]>(1).release();
  scene.mRootNode->mMeshes[0] = 0;

  Assimp::Exporter exporter;
  if (exporter.Export(&scene, "stlb", path) != AI_SUCCESS) {
    throw std::runtime_error("cannot write " + path + ": " + exporter.GetErrorString());
  }
}

}  // namespace stonewalk
