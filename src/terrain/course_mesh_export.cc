#include "terrain/course_mesh_export.h"

#include <assimp/material.h>
#include <assimp/scene.h>

#include <assimp/Exporter.hpp>
#include <memory>
#include <stdexcept>

namespace stonewalk::terrain {
namespace {

// aiScene, aiMesh, aiNode and aiFace delete[] their arrays and children themselves, so
// what we hand them must come from new / new[]; these helpers make that hand-over explicit.
template <typename T>
T* HandOverArray(size_t count) {
  return std::make_unique<T[]>(count).release();
}
template <typename T, typename... Args>
T* HandOver(Args&&... args) {
  return std::make_unique<T>(std::forward<Args>(args)...).release();
}

struct MeshBuilder {
  std::vector<aiVector3D> positions;
  std::vector<aiVector3D> normals;
  std::vector<std::array<unsigned, 3>> triangles;

  // A planar convex face (fan-triangulated) with its own vertices, so shading is flat.
  void AddFace(const std::vector<aiVector3D>& corners, const aiVector3D& normal) {
    const unsigned first = static_cast<unsigned>(positions.size());
    for (const aiVector3D& corner : corners) {
      positions.push_back(corner);
      normals.push_back(normal);
    }
    for (unsigned i = 1; i + 1 < corners.size(); ++i) {
      triangles.push_back({first, first + i, first + i + 1});
    }
  }

  aiMesh* Build(const std::string& name, unsigned material) const {
    aiMesh* mesh = HandOver<aiMesh>();
    mesh->mName = aiString(name);
    mesh->mMaterialIndex = material;
    mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    mesh->mNumVertices = static_cast<unsigned>(positions.size());
    mesh->mVertices = HandOverArray<aiVector3D>(positions.size());
    mesh->mNormals = HandOverArray<aiVector3D>(normals.size());
    std::copy(positions.begin(), positions.end(), mesh->mVertices);
    std::copy(normals.begin(), normals.end(), mesh->mNormals);
    mesh->mNumFaces = static_cast<unsigned>(triangles.size());
    mesh->mFaces = HandOverArray<aiFace>(triangles.size());
    for (size_t f = 0; f < triangles.size(); ++f) {
      mesh->mFaces[f].mNumIndices = 3;
      mesh->mFaces[f].mIndices = HandOverArray<unsigned>(3);
      std::copy(triangles[f].begin(), triangles[f].end(), mesh->mFaces[f].mIndices);
    }
    return mesh;
  }
};

// The prism under `top` in coordinates relative to `center` (the node's translation).
MeshBuilder PrismMesh(const Polygon& top, double top_z, double bottom_z,
                      const Eigen::Vector3d& center) {
  const auto at = [&](const Eigen::Vector2d& p, double z) {
    return aiVector3D(static_cast<float>(p.x() - center.x()),
                      static_cast<float>(p.y() - center.y()), static_cast<float>(z - center.z()));
  };
  MeshBuilder builder;
  std::vector<aiVector3D> top_ring, bottom_ring;
  for (const Eigen::Vector2d& p : top) top_ring.push_back(at(p, top_z));
  for (auto it = top.rbegin(); it != top.rend(); ++it) bottom_ring.push_back(at(*it, bottom_z));
  builder.AddFace(top_ring, aiVector3D(0, 0, 1));
  builder.AddFace(bottom_ring, aiVector3D(0, 0, -1));
  for (size_t i = 0; i < top.size(); ++i) {
    const Eigen::Vector2d& a = top[i];
    const Eigen::Vector2d& b = top[(i + 1) % top.size()];
    const Eigen::Vector2d outward = Eigen::Vector2d(b.y() - a.y(), a.x() - b.x()).normalized();
    builder.AddFace(
        {at(a, top_z), at(a, bottom_z), at(b, bottom_z), at(b, top_z)},
        aiVector3D(static_cast<float>(outward.x()), static_cast<float>(outward.y()), 0));
  }
  return builder;
}

aiMaterial* StoneMaterial(const std::string& name, const Eigen::Vector3d& colour) {
  aiMaterial* material = HandOver<aiMaterial>();
  const aiString material_name(name);
  material->AddProperty(&material_name, AI_MATKEY_NAME);
  const aiColor4D rgba(static_cast<float>(colour.x()), static_cast<float>(colour.y()),
                       static_cast<float>(colour.z()), 1.0f);
  material->AddProperty(&rgba, 1, AI_MATKEY_BASE_COLOR);
  material->AddProperty(&rgba, 1, AI_MATKEY_COLOR_DIFFUSE);
  return material;
}

}  // namespace

void ExportCourseGlb(const Course& course, const std::string& path) {
  struct Part {
    std::string name;
    const Polygon* top;
    double top_z;
    Eigen::Vector3d center;
    Eigen::Vector3d colour;
  };
  std::vector<Part> parts;
  const Platform& platform = course.start_platform;
  parts.push_back({"start_platform", &platform.top_polygon, platform.top_z, platform.center,
                   Eigen::Vector3d(0.55, 0.53, 0.50)});
  for (const Stone& stone : course.stones) {
    parts.push_back({"stone_" + std::to_string(stone.index), &stone.top_polygon, stone.top_z,
                     stone.center, StoneColour(stone.index)});
  }

  aiScene scene;
  const unsigned count = static_cast<unsigned>(parts.size());
  scene.mNumMeshes = scene.mNumMaterials = count;
  scene.mMeshes = HandOverArray<aiMesh*>(count);
  scene.mMaterials = HandOverArray<aiMaterial*>(count);
  scene.mRootNode = HandOver<aiNode>("course");
  aiNode& root = *scene.mRootNode;
  root.mTransformation = aiMatrix4x4(1, 0, 0, 0,   // x forward stays x
                                     0, 0, 1, 0,   // glTF +Y is our +Z (up)
                                     0, -1, 0, 0,  // glTF +Z is our -Y
                                     0, 0, 0, 1);
  root.mNumChildren = count;
  root.mChildren = HandOverArray<aiNode*>(count);
  for (unsigned i = 0; i < count; ++i) {
    const Part& part = parts[i];
    scene.mMaterials[i] = StoneMaterial(part.name + "_material", part.colour);
    scene.mMeshes[i] = PrismMesh(*part.top, part.top_z, course.bottom_z, part.center)
                           .Build(part.name + "_mesh", i);
    aiNode* node = HandOver<aiNode>(part.name);
    node->mParent = &root;
    aiMatrix4x4::Translation(
        aiVector3D(static_cast<float>(part.center.x()), static_cast<float>(part.center.y()),
                   static_cast<float>(part.center.z())),
        node->mTransformation);
    node->mNumMeshes = 1;
    node->mMeshes = HandOverArray<unsigned>(1);
    node->mMeshes[0] = i;
    root.mChildren[i] = node;
  }

  Assimp::Exporter exporter;
  if (exporter.Export(&scene, "glb2", path) != aiReturn_SUCCESS) {
    throw std::runtime_error("cannot write " + path + ": " + exporter.GetErrorString());
  }
}

}  // namespace stonewalk::terrain
