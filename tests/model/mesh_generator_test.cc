// The robot's procedural visual shells (src/model/mesh_generator.h): closed, outward
// facing, the checked-in assets/meshes are exactly the generator's output, and the
// foot shell matches the foot's collision box.
#include "model/mesh_generator.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <utility>

#include "support/scratch.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(DurusMeshes, ShellsAreClosedAndOutwardFacing) {
  const std::vector<LinkMesh> links = DurusLinkMeshes();
  EXPECT_EQ(links.size(), 8u);
  for (const LinkMesh& link : links) {
    SCOPED_TRACE(link.name);
    const TriangleMesh& mesh = link.mesh;
    ASSERT_GT(mesh.faces.size(), 100u);
    // Closed and consistently oriented: each directed edge once, its reverse once.
    std::map<std::pair<int, int>, int> directed;
    double volume = 0.0;
    for (const auto& f : mesh.faces) {
      for (int k = 0; k < 3; ++k) ++directed[{f[k], f[(k + 1) % 3]}];
      volume += mesh.vertices[f[0]].dot(mesh.vertices[f[1]].cross(mesh.vertices[f[2]])) / 6.0;
    }
    int open_edges = 0;
    for (const auto& [edge, count] : directed) {
      const auto reverse = directed.find({edge.second, edge.first});
      if (count != 1 || reverse == directed.end() || reverse->second != 1) ++open_edges;
    }
    EXPECT_EQ(open_edges, 0);
    EXPECT_GT(volume, 0.0);  // counter-clockwise seen from outside
  }
}

TEST(DurusMeshes, CheckedInAssetsAreTheGeneratorOutput) {
  const fs::path dir = test::FreshScratchDir("durus-meshes");
  for (const LinkMesh& link : DurusLinkMeshes()) {
    SCOPED_TRACE(link.name);
    const fs::path written = dir / (link.name + ".stl");
    WriteBinaryStl(link.mesh, written.string());
    const fs::path asset =
        fs::path(STONEWALK_SOURCE_DIR) / "assets" / "meshes" / (link.name + ".stl");
    ASSERT_TRUE(fs::exists(asset));
    EXPECT_EQ(ReadBytes(written), ReadBytes(asset));
  }
  fs::remove_all(dir);
}

// The foot shell sits on the sole plane and covers the 0.24 x 0.10 collision box, so a
// rendered foot shows where the contact is.
TEST(DurusMeshes, FootShellMatchesTheSole) {
  for (const LinkMesh& link : DurusLinkMeshes()) {
    if (link.name != "foot") continue;
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& v : link.mesh.vertices) box.extend(v);
    EXPECT_NEAR(box.min().z(), 0.0, 1e-3);
    EXPECT_NEAR(box.min().x(), -0.12, 2e-3);
    EXPECT_NEAR(box.max().x(), 0.12, 2e-3);
    EXPECT_NEAR(box.min().y(), -0.05, 2e-3);
    EXPECT_NEAR(box.max().y(), 0.05, 2e-3);
    return;
  }
  FAIL() << "no foot shell";
}

}  // namespace
}  // namespace stonewalk
