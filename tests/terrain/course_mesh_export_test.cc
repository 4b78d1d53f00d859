// The course as glTF 2.0 binary: deterministic bytes, and assimp reads back one mesh
// per prism (start platform and every stone), named like the MJCF geoms, with the
// stones' geometry once the +Y-up glTF frame is turned back to +Z up.
#include "terrain/course_mesh_export.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <assimp/Importer.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include "paper_courses.h"
#include "support/scratch.h"

namespace stonewalk::terrain {
namespace {

using testing::PaperCases;
namespace fs = std::filesystem;

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class CourseGlb : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = test::FreshScratchDir(std::string("glb-") +
                                ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
};

TEST_F(CourseGlb, SameSeedSameBytesDifferentSeedDifferentBytes) {
  const CourseSpec spec = PaperCases(8)[3].spec;
  ExportCourseGlb(GenerateCourse(spec), (dir / "a.glb").string());
  ExportCourseGlb(GenerateCourse(spec), (dir / "b.glb").string());
  CourseSpec other = spec;
  other.seed = 9;
  ExportCourseGlb(GenerateCourse(other), (dir / "c.glb").string());
  const std::string a = ReadBytes(dir / "a.glb");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_EQ(a.substr(0, 4), "glTF");  // binary glTF magic
  EXPECT_EQ(a, ReadBytes(dir / "b.glb"));
  EXPECT_NE(a, ReadBytes(dir / "c.glb"));
}

// World transform of a node (product of its ancestors' transforms).
aiMatrix4x4 WorldTransform(const aiNode* node) {
  aiMatrix4x4 transform = node->mTransformation;
  for (const aiNode* parent = node->mParent; parent != nullptr; parent = parent->mParent) {
    transform = parent->mTransformation * transform;
  }
  return transform;
}

void CollectMeshNodes(const aiNode* node, std::map<std::string, const aiNode*>& out) {
  if (node->mNumMeshes > 0) out[node->mName.C_Str()] = node;
  for (unsigned i = 0; i < node->mNumChildren; ++i) CollectMeshNodes(node->mChildren[i], out);
}

TEST_F(CourseGlb, AssimpReadsOneMeshPerPrism) {
  const Course course = GenerateCourse(PaperCases(2)[3].spec);
  const std::string path = (dir / "course.glb").string();
  ExportCourseGlb(course, path);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  EXPECT_EQ(scene->mNumMeshes, course.stones.size() + 1);
  std::map<std::string, const aiNode*> nodes;
  CollectMeshNodes(scene->mRootNode, nodes);
  ASSERT_EQ(nodes.size(), course.stones.size() + 1);
  ASSERT_EQ(nodes.count("start_platform"), 1u);
  for (const Stone& stone : course.stones) {
    const std::string name = "stone_" + std::to_string(stone.index);
    SCOPED_TRACE(name);
    ASSERT_EQ(nodes.count(name), 1u);
    const aiNode* node = nodes[name];
    ASSERT_EQ(node->mNumMeshes, 1u);
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[0]];
    const aiMatrix4x4 transform = WorldTransform(node);
    Eigen::AlignedBox3d box;
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = transform * mesh->mVertices[v];  // glTF: x forward, y up, z = -y
      box.extend(Eigen::Vector3d(p.x, -p.z, p.y));
    }
    EXPECT_NEAR((box.center() - stone.center).norm(), 0.0, 1e-5);
    EXPECT_NEAR((0.5 * box.sizes() - stone.half_size).norm(), 0.0, 1e-5);
    // Flat-shaded prism: top, bottom and one quad per side, each with its own vertices.
    EXPECT_EQ(mesh->mNumVertices, 6 * stone.top_polygon.size());
    EXPECT_TRUE(mesh->HasNormals());
  }
}

}  // namespace
}  // namespace stonewalk::terrain
