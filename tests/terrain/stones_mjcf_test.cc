// The course in MJCF: deterministic fragments, stone geoms whose compiled meshes have
// the generated flat tops, and a composed robot scene that MuJoCo compiles and the
// robot can stand in, each sole resting flat on the start platform.
#include "terrain/stones_mjcf.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <algorithm>
#include <string>

#include "model/model.h"
#include "model/scene.h"
#include "paper_courses.h"
#include "sim/joint_hold_controller.h"

namespace stonewalk::terrain {
namespace {

using testing::PaperCases;

TEST(StonesMjcf, SameSeedSameFragmentsDifferentSeedDifferentFragments) {
  const CourseSpec spec = PaperCases(3)[3].spec;
  const MjcfFragments a = StonesToMjcf(GenerateCourse(spec));
  const MjcfFragments b = StonesToMjcf(GenerateCourse(spec));
  CourseSpec other = spec;
  other.seed = 4;
  const MjcfFragments c = StonesToMjcf(GenerateCourse(other));
  EXPECT_EQ(a.assets, b.assets);
  EXPECT_EQ(a.worldbody, b.worldbody);
  EXPECT_NE(a.assets, c.assets);
  EXPECT_NE(a.worldbody, c.worldbody);
}

TEST(StonesMjcf, PrismIsClosedAndOutwardFacing) {
  const Course course = GenerateCourse(PaperCases(1)[0].spec);
  const Polygon& top = course.stones[0].top_polygon;
  const Prism prism = MakePrism(top, 0.0, -1.0);
  const int n = static_cast<int>(top.size());
  EXPECT_EQ(static_cast<int>(prism.vertices.size()), 2 * n);
  EXPECT_EQ(static_cast<int>(prism.triangles.size()), 2 * (n - 2) + 2 * n);
  // Divergence theorem: sum of (centroid · outward area vector) / 3 is the volume.
  double volume = 0.0;
  for (const auto& t : prism.triangles) {
    const Eigen::Vector3d& a = prism.vertices[t[0]];
    const Eigen::Vector3d& b = prism.vertices[t[1]];
    const Eigen::Vector3d& c = prism.vertices[t[2]];
    volume += a.dot(b.cross(c)) / 6.0;
  }
  EXPECT_NEAR(volume, std::abs(SignedArea(top)) * 1.0, 1e-9);
}

// Each compiled stone mesh, placed in the world, spans bottom_z..top_z with the area of
// its generated top.
TEST(StonesMjcf, CompiledStonesHaveTheGeneratedTops) {
  const Course course = GenerateCourse(PaperCases(2)[1].spec);
  ModelPtr model = LoadModelFromString(CourseToMjcf(course));
  const mjModel* m = model.get();
  DataPtr data = MakeData(m);
  mj_forward(m, data.get());
  const mjData* d = data.get();
  for (const Stone& stone : course.stones) {
    const std::string name = "stone_" + std::to_string(stone.index);
    SCOPED_TRACE(name);
    const int geom = mj_name2id(m, mjOBJ_GEOM, name.c_str());
    ASSERT_GE(geom, 0);
    EXPECT_EQ(m->geom_type[geom], mjGEOM_MESH);
    EXPECT_EQ(m->geom_bodyid[geom], 0);  // welded to the world
    const int mesh = m->geom_dataid[geom];
    const Eigen::Vector3d position(d->geom_xpos + 3 * geom);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rotation(d->geom_xmat +
                                                                                  9 * geom);
    double top = -1e9, bottom = 1e9;
    std::vector<Eigen::Vector2d> top_points;
    for (int v = 0; v < m->mesh_vertnum[mesh]; ++v) {
      const float* local = m->mesh_vert + 3 * (m->mesh_vertadr[mesh] + v);
      const Eigen::Vector3d world =
          position + rotation * Eigen::Vector3d(local[0], local[1], local[2]);
      top = std::max(top, world.z());
      bottom = std::min(bottom, world.z());
      if (std::abs(world.z() - stone.top_z) < 1e-5) top_points.emplace_back(world.x(), world.y());
    }
    EXPECT_NEAR(top, stone.top_z, 1e-5);
    EXPECT_NEAR(bottom, course.bottom_z, 1e-5);
    EXPECT_NEAR(std::abs(SignedArea(ConvexHull(top_points))),
                std::abs(SignedArea(stone.top_polygon)), 1e-5);
  }
}

class ComposedScene : public ::testing::Test {
 protected:
  void SetUp() override {
    course = GenerateCourse(PaperCases(1)[3].spec);
    const MjcfFragments fragments = StonesToMjcf(course);
    xml = ComposeSceneXml(DefaultModelPath(), fragments.assets, fragments.worldbody, false);
    model = LoadModelFromString(xml);
  }
  Course course;
  std::string xml;
  ModelPtr model;
};

TEST_F(ComposedScene, CompilesWithEveryTerrainGeom) {
  const mjModel* m = model.get();
  for (int k = 0; k < static_cast<int>(course.stones.size()); ++k) {
    EXPECT_GE(mj_name2id(m, mjOBJ_GEOM, ("stone_" + std::to_string(k)).c_str()), 0) << k;
  }
  EXPECT_LT(mj_name2id(m, mjOBJ_GEOM, ("stone_" + std::to_string(course.stones.size())).c_str()),
            0);
  EXPECT_GE(mj_name2id(m, mjOBJ_GEOM, "start_platform"), 0);
  EXPECT_GE(mj_name2id(m, mjOBJ_GEOM, "pit_floor"), 0);
  EXPECT_LT(mj_name2id(m, mjOBJ_GEOM, kFloorGeomName), 0);  // the robot's own floor is gone
  EXPECT_EQ(m->nq, 24);
  EXPECT_EQ(m->nu, 15);
  EXPECT_NE(m->opt.enableflags & mjENBL_MULTICCD, 0);  // the robot's options survive
  // Self-contained: equal inputs, equal bytes.
  const MjcfFragments fragments = StonesToMjcf(course);
  EXPECT_EQ(ComposeSceneXml(DefaultModelPath(), fragments.assets, fragments.worldbody, false), xml);
}

// Under the joint-hold controller the robot stands on the start area (the platform,
// and stone 0 where its top merges with the platform's): each sole has several contact
// points (multi-point convex collision against the mesh tops) and the two sole forces
// carry its weight.
TEST_F(ComposedScene, RobotStandsFlatOnTheStartPlatform) {
  const mjModel* m = model.get();
  DataPtr data = MakeData(m);
  mjData* d = data.get();
  ResetToKeyframe(m, d, "stand");
  JointHoldController controller(m, "stand", JointHoldSettings{});
  StepContext context;
  TickRecord record;
  while (d->time < 1.0) {
    controller.Tick(d, context, record);
    for (int a = 0; a < m->nu; ++a) d->ctrl[a] = record.ctrl[a];
    mj_step(m, d);
  }
  mj_forward(m, d);
  for (int w = 0; w < mjNWARNING; ++w) EXPECT_EQ(d->warning[w].number, 0) << "warning " << w;
  const int platform = mj_name2id(m, mjOBJ_GEOM, "start_platform");
  double weight = 0.0;
  for (int b = 1; b < m->nbody; ++b) weight += m->body_mass[b] * -m->opt.gravity[2];
  double total = 0.0;
  for (const char* foot_name : {"left_foot", "right_foot"}) {
    SCOPED_TRACE(foot_name);
    const int foot = mj_name2id(m, mjOBJ_GEOM, foot_name);
    int points = 0;
    double force = 0.0;
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      const int other = con.geom1 == foot ? con.geom2 : con.geom2 == foot ? con.geom1 : -1;
      if (other < 0) continue;
      const bool merged_stone_0 = !course.start_platform.merged_with.empty() &&
                                  other == mj_name2id(m, mjOBJ_GEOM, "stone_0");
      EXPECT_TRUE(other == platform || merged_stone_0) << mj_id2name(m, mjOBJ_GEOM, other);
      mjtNum wrench[6];
      mj_contactForce(m, d, c, wrench);
      force += wrench[0];
      ++points;
    }
    std::printf("%s: %d contact points on the platform, %.1f N\n", foot_name, points, force);
    EXPECT_GE(points, 3);
    EXPECT_GT(force, 0.25 * weight);
    total += force;
  }
  EXPECT_NEAR(total, weight, 0.02 * weight);
}

}  // namespace
}  // namespace stonewalk::terrain
