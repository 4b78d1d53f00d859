// Facts about models/durus/durus.xml (docs/method.md §3, §7): dimensions, joint order,
// actuator limits, masses and inertias, names, left/right symmetry, contact settings.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string>

#include "model/joint_map.h"
#include "model/model.h"
#include "model/symmetry.h"

namespace stonewalk {
namespace {

class DurusModel : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = LoadModel(DefaultModelPath());
    m = model_.get();
    map = MakeJointMap(m);
  }
  int Id(mjtObj type, const std::string& name) const {
    const int id = mj_name2id(m, type, name.c_str());
    EXPECT_GE(id, 0) << name;
    return id;
  }
  std::string Name(mjtObj type, int id) const {
    const char* name = mj_id2name(m, type, id);
    return name == nullptr ? "" : name;
  }
  // Left body name -> right body name.
  static std::string Mirrored(std::string name) {
    if (name.rfind("left_", 0) == 0) return "right_" + name.substr(5);
    if (name.rfind("right_", 0) == 0) return "left_" + name.substr(6);
    return name;
  }
  // MuJoCo's collision filter for two geoms (contype/conaffinity bits).
  bool MasksCollide(int a, int b) const {
    return (m->geom_contype[a] & m->geom_conaffinity[b]) != 0 ||
           (m->geom_contype[b] & m->geom_conaffinity[a]) != 0;
  }
  bool InContact(const mjData* d, int a, int b) const {
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      if ((con.geom1 == a && con.geom2 == b) || (con.geom1 == b && con.geom2 == a)) return true;
    }
    return false;
  }

  ModelPtr model_;
  const mjModel* m = nullptr;
  JointMap map;
};

TEST_F(DurusModel, DimensionsAndJointOrder) {
  EXPECT_EQ(m->nq, 24);
  EXPECT_EQ(m->nv, 23);
  EXPECT_EQ(m->nu, 15);
  ASSERT_EQ(m->njnt, 1 + kJointCount);
  EXPECT_EQ(Name(mjOBJ_JOINT, 0), "root");
  EXPECT_EQ(m->jnt_type[0], mjJNT_FREE);
  EXPECT_EQ(m->jnt_qposadr[0], 0);
  const char* expected[kJointCount] = {"waist_yaw",        "waist_roll",       "waist_pitch",
                                       "left_hip_yaw",     "left_hip_roll",    "left_hip_pitch",
                                       "left_knee_pitch",  "left_ankle_pitch", "left_ankle_roll",
                                       "left_spring",      "right_hip_yaw",    "right_hip_roll",
                                       "right_hip_pitch",  "right_knee_pitch", "right_ankle_pitch",
                                       "right_ankle_roll", "right_spring"};
  for (int j = 0; j < kJointCount; ++j) {
    const int id = j + 1;
    EXPECT_EQ(Name(mjOBJ_JOINT, id), expected[j]);
    EXPECT_EQ(m->jnt_qposadr[id], 7 + j) << expected[j];
    EXPECT_EQ(m->jnt_dofadr[id], 6 + j) << expected[j];
    const bool spring = std::strstr(expected[j], "spring") != nullptr;
    EXPECT_EQ(m->jnt_type[id], spring ? mjJNT_SLIDE : mjJNT_HINGE) << expected[j];
  }
  // 15 motors named like their joints, in joint order, skipping the two springs.
  int a = 0;
  for (int j = 0; j < kJointCount; ++j) {
    if (std::strstr(expected[j], "spring") != nullptr) continue;
    ASSERT_LT(a, m->nu);
    EXPECT_EQ(Name(mjOBJ_ACTUATOR, a), expected[j]);
    EXPECT_EQ(m->actuator_trntype[a], mjTRN_JOINT);
    EXPECT_EQ(m->actuator_trnid[2 * a], j + 1) << expected[j];
    ++a;
  }
  EXPECT_EQ(a, 15);
}

TEST_F(DurusModel, MotorsLimitedTo250Nm) {
  for (int a = 0; a < m->nu; ++a) {
    SCOPED_TRACE(Name(mjOBJ_ACTUATOR, a));
    EXPECT_EQ(m->actuator_ctrllimited[a], 1);
    EXPECT_EQ(m->actuator_forcelimited[a], 1);
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * a], -250.0);
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * a + 1], 250.0);
    EXPECT_DOUBLE_EQ(m->actuator_forcerange[2 * a], -250.0);
    EXPECT_DOUBLE_EQ(m->actuator_forcerange[2 * a + 1], 250.0);
    EXPECT_DOUBLE_EQ(m->actuator_gear[6 * a], 1.0);  // ctrl is the joint torque in N·m
  }
}

TEST_F(DurusModel, ArmatureDampingAndSprings) {
  for (int j = 1; j < m->njnt; ++j) {
    SCOPED_TRACE(Name(mjOBJ_JOINT, j));
    const int dof = m->jnt_dofadr[j];
    EXPECT_EQ(m->jnt_limited[j], 1);
    EXPECT_LT(m->jnt_range[2 * j], m->jnt_range[2 * j + 1]);
    EXPECT_GT(m->dof_damping[dof], 0.0);
    if (m->jnt_type[j] == mjJNT_HINGE) {
      EXPECT_NEAR(m->dof_armature[dof], 0.2, 1e-12);  // docs/method.md §3 estimate
      EXPECT_NEAR(m->dof_damping[dof], 1.0, 1e-12);   // docs/method.md §3 estimate
      EXPECT_EQ(m->jnt_stiffness[j], 0.0);            // only the springs are elastic
    }
  }
  for (Foot side : {Foot::kLeft, Foot::kRight}) {
    const int spring = Id(mjOBJ_JOINT, std::string(ToString(side)) + "_spring");
    SCOPED_TRACE(Name(mjOBJ_JOINT, spring));
    EXPECT_NEAR(m->jnt_stiffness[spring], 45000.0, 1e-9);  // ≈ 45 kN/m
    const double damping = m->dof_damping[m->jnt_dofadr[spring]];
    EXPECT_GE(damping, 1000.0);  // 1–1.5 kN·s/m
    EXPECT_LE(damping, 1500.0);
    EXPECT_DOUBLE_EQ(m->jnt_range[2 * spring], 0.0);          // unloaded at the lower stop
    EXPECT_NEAR(m->jnt_range[2 * spring + 1], 0.035, 1e-12);  // 35 mm travel to the bumper
    EXPECT_DOUBLE_EQ(m->qpos_spring[m->jnt_qposadr[spring]], 0.0);
  }
}

TEST_F(DurusModel, MovingMassIs79_5kg) {
  double mass = 0.0;
  for (int b = 1; b < m->nbody; ++b) mass += m->body_mass[b];
  std::printf("moving mass %.4f kg\n", mass);
  EXPECT_NEAR(mass, 79.5, 0.5);
  EXPECT_DOUBLE_EQ(m->body_mass[0], 0.0);
}

TEST_F(DurusModel, EveryInertiaIsPhysicallyValid) {
  for (int b = 1; b < m->nbody; ++b) {
    SCOPED_TRACE(Name(mjOBJ_BODY, b));
    EXPECT_GT(m->body_mass[b], 0.0);
    const Eigen::Vector3d I(m->body_inertia + 3 * b);  // principal moments
    for (int k = 0; k < 3; ++k) EXPECT_GT(I[k], 0.0);
    // Triangle inequality of principal moments (a mass distribution exists).
    EXPECT_GE(I[0] + I[1], I[2]);
    EXPECT_GE(I[1] + I[2], I[0]);
    EXPECT_GE(I[0] + I[2], I[1]);
    // Radius of gyration below half a metre: no link is larger than the robot.
    EXPECT_LT(std::sqrt(I.maxCoeff() / m->body_mass[b]), 0.5);
  }
}

TEST_F(DurusModel, FeetAndSoleSites) {
  for (Foot side : {Foot::kLeft, Foot::kRight}) {
    const std::string prefix = ToString(side);
    const int foot = Id(mjOBJ_GEOM, prefix + "_foot");
    const int sole = Id(mjOBJ_SITE, prefix + "_sole");
    ASSERT_GE(foot, 0);
    ASSERT_GE(sole, 0);
    EXPECT_EQ(m->geom_type[foot], mjGEOM_BOX);
    EXPECT_NEAR(2 * m->geom_size[3 * foot + 0], 0.24, 1e-12);
    EXPECT_NEAR(2 * m->geom_size[3 * foot + 1], 0.10, 1e-12);
    EXPECT_EQ(m->site_bodyid[sole], m->geom_bodyid[foot]);
    // The site is the centre of the box's bottom face, axes aligned with the box.
    const Eigen::Vector3d geom_pos(m->geom_pos + 3 * foot);
    const Eigen::Vector3d site_pos(m->site_pos + 3 * sole);
    EXPECT_NEAR((site_pos - (geom_pos - Eigen::Vector3d(0, 0, m->geom_size[3 * foot + 2]))).norm(),
                0.0, 1e-12);
    EXPECT_NEAR(m->geom_quat[4 * foot], 1.0, 1e-12);
    EXPECT_NEAR(m->site_quat[4 * sole], 1.0, 1e-12);
  }
}

TEST_F(DurusModel, SpringAxisIsPerpendicularToTheSole) {
  DataPtr data = MakeData(m);
  mjData* d = data.get();
  ResetToKeyframe(m, d, "stand");
  for (Foot side : {Foot::kLeft, Foot::kRight}) {
    const std::string prefix = ToString(side);
    const int spring = Id(mjOBJ_JOINT, prefix + "_spring");
    const int foot = Id(mjOBJ_GEOM, prefix + "_foot");
    const Eigen::Vector3d axis(d->xaxis + 3 * spring);
    const Eigen::Vector3d sole_normal(d->geom_xmat[9 * foot + 2], d->geom_xmat[9 * foot + 5],
                                      d->geom_xmat[9 * foot + 8]);
    EXPECT_NEAR(axis.dot(sole_normal), 1.0, 1e-9) << prefix;  // +q compresses (sole moves up)
    // Standing on flat ground the sole is level.
    EXPECT_NEAR(sole_normal.z(), 1.0, 1e-9) << prefix;
  }
}

TEST_F(DurusModel, LeftRightSymmetry) {
  for (int b = 1; b < m->nbody; ++b) {
    const std::string name = Name(mjOBJ_BODY, b);
    if (name.rfind("left_", 0) != 0) continue;
    SCOPED_TRACE(name);
    const int r = Id(mjOBJ_BODY, Mirrored(name));
    ASSERT_GE(r, 0);
    EXPECT_DOUBLE_EQ(m->body_mass[b], m->body_mass[r]);
    for (int k = 0; k < 3; ++k) {
      EXPECT_DOUBLE_EQ(m->body_inertia[3 * b + k], m->body_inertia[3 * r + k]);
      const double sign = k == 1 ? -1.0 : 1.0;  // mirrored through y = 0
      EXPECT_NEAR(m->body_pos[3 * b + k], sign * m->body_pos[3 * r + k], 1e-12);
      EXPECT_NEAR(m->body_ipos[3 * b + k], sign * m->body_ipos[3 * r + k], 1e-12);
    }
    EXPECT_EQ(Name(mjOBJ_BODY, m->body_parentid[r]),
              Mirrored(Name(mjOBJ_BODY, m->body_parentid[b])));
  }
  for (int g = 0; g < m->ngeom; ++g) {
    const std::string name = Name(mjOBJ_GEOM, g);
    if (name.rfind("left_", 0) != 0) continue;
    const int r = Id(mjOBJ_GEOM, Mirrored(name));
    ASSERT_GE(r, 0);
    EXPECT_EQ(m->geom_type[g], m->geom_type[r]) << name;
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(m->geom_size[3 * g + k], m->geom_size[3 * r + k]);
  }
  // Joint ranges: pitch and spring ranges equal, roll and yaw ranges mirrored.
  for (int j = kLeftHipYaw; j <= kLeftSpring; ++j) {
    const Joint left = static_cast<Joint>(j);
    const int l = Id(mjOBJ_JOINT, kJointNames[left]);
    const int r = Id(mjOBJ_JOINT, kJointNames[MirrorJoint(left)]);
    SCOPED_TRACE(kJointNames[left]);
    if (MirrorSign(left) > 0) {
      EXPECT_DOUBLE_EQ(m->jnt_range[2 * l], m->jnt_range[2 * r]);
      EXPECT_DOUBLE_EQ(m->jnt_range[2 * l + 1], m->jnt_range[2 * r + 1]);
    } else {
      EXPECT_DOUBLE_EQ(m->jnt_range[2 * l], -m->jnt_range[2 * r + 1]);
      EXPECT_DOUBLE_EQ(m->jnt_range[2 * l + 1], -m->jnt_range[2 * r]);
    }
  }
}

// Segment lengths and overall size of docs/method.md §3 measured on the compiled kinematics.
TEST_F(DurusModel, LengthsMatchTheBrief) {
  DataPtr data = MakeData(m);
  mjData* d = data.get();
  mj_kinematics(m, d);  // qpos0: every joint at zero, legs straight
  const auto body_pos = [&](const std::string& name) {
    return Eigen::Vector3d(d->xpos + 3 * Id(mjOBJ_BODY, name));
  };
  for (const char* side : {"left", "right"}) {
    const std::string s = side;
    SCOPED_TRACE(s);
    // Thigh: hip pitch axis to knee; shin: knee to ankle; ankle to sole at zero spring.
    EXPECT_NEAR((body_pos(s + "_shin") - body_pos(s + "_thigh")).norm(), 0.44, 1e-9);
    EXPECT_NEAR((body_pos(s + "_ankle_pitch_link") - body_pos(s + "_shin")).norm(), 0.44, 1e-9);
    const Eigen::Vector3d sole(d->site_xpos + 3 * Id(mjOBJ_SITE, s + "_sole"));
    EXPECT_NEAR((body_pos(s + "_ankle_roll_link") - sole).norm(), 0.10, 1e-9);
  }
  EXPECT_NEAR((body_pos("left_thigh") - body_pos("right_thigh")).norm(), 0.22, 1e-9);
  // Height: sole to the top of the head with straight legs, ≈ 1.8 m.
  const int head = Id(mjOBJ_GEOM, "head_collision");
  const double top = d->geom_xpos[3 * head + 2] + m->geom_size[3 * head];
  const double sole_z = d->site_xpos[3 * Id(mjOBJ_SITE, "left_sole") + 2];
  std::printf("standing height (straight legs) %.3f m\n", top - sole_z);
  EXPECT_NEAR(top - sole_z, 1.8, 0.1);
  EXPECT_NEAR(sole_z, 0.0, 1e-9);  // qpos0 stands the straight-legged robot on z = 0
}

// Every mass and inertia in durus.xml carries a comment saying whether it is published
// or estimated: the line before each <inertial> is such a comment.
TEST_F(DurusModel, EveryInertialIsCommentedAsPublishedOrEstimated) {
  std::ifstream in(DefaultModelPath());
  std::string line, previous;
  int inertials = 0;
  while (std::getline(in, line)) {
    if (line.find("<inertial") != std::string::npos) {
      ++inertials;
      const bool comment = previous.find("<!--") != std::string::npos;
      const bool sourced = previous.find("estimate") != std::string::npos ||
                           previous.find("published") != std::string::npos;
      EXPECT_TRUE(comment && sourced) << line;
    }
    if (line.find_first_not_of(" ") != std::string::npos) previous = line;
  }
  EXPECT_EQ(inertials, m->nbody - 1);
}

// Flat-foot contact (docs/method.md §8): stiff, critically damped, μ ≈ 1, with the foot's
// parameters winning every contact, and a model that enables multi-point convex
// collision so a box sole on a mesh stone gets several contact points.
TEST_F(DurusModel, ContactParametersSuitFlatFootWalking) {
  EXPECT_NE(m->opt.enableflags & mjENBL_MULTICCD, 0);
  EXPECT_LE(m->opt.timestep, 0.001);
  int highest_other_priority = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    const std::string name = Name(mjOBJ_GEOM, g);
    if (name != "left_foot" && name != "right_foot") {
      highest_other_priority = std::max(highest_other_priority, m->geom_priority[g]);
    }
  }
  for (const char* name : {"left_foot", "right_foot"}) {
    SCOPED_TRACE(name);
    const int g = Id(mjOBJ_GEOM, name);
    EXPECT_GT(m->geom_priority[g], highest_other_priority);
    EXPECT_GE(m->geom_condim[g], 3);
    EXPECT_GE(m->geom_friction[3 * g], 0.8);
    EXPECT_LE(m->geom_friction[3 * g], 1.2);
    const double time_constant = m->geom_solref[2 * g];
    EXPECT_GT(time_constant, 0.0);  // standard (time constant, damping ratio) form
    EXPECT_LE(time_constant, 0.005);
    EXPECT_GE(time_constant, 2 * m->opt.timestep);  // stable at this timestep
    EXPECT_NEAR(m->geom_solref[2 * g + 1], 1.0, 0.2);
    EXPECT_GE(m->geom_solimp[5 * g], 0.9);
  }
}

TEST_F(DurusModel, CollisionFilterPairs) {
  const int left_foot = Id(mjOBJ_GEOM, "left_foot");
  const int right_foot = Id(mjOBJ_GEOM, "right_foot");
  const int floor = Id(mjOBJ_GEOM, "floor");
  EXPECT_TRUE(MasksCollide(left_foot, right_foot));
  EXPECT_TRUE(MasksCollide(left_foot, floor));
  for (const char* shin : {"left_shin_collision", "right_shin_collision"}) {
    EXPECT_TRUE(MasksCollide(left_foot, Id(mjOBJ_GEOM, shin))) << shin;
    EXPECT_TRUE(MasksCollide(right_foot, Id(mjOBJ_GEOM, shin))) << shin;
    EXPECT_TRUE(MasksCollide(floor, Id(mjOBJ_GEOM, shin))) << shin;
  }
  // Every collision geom of the robot touches the world (falls are detected).
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == 0 || m->geom_contype[g] == 0) continue;
    EXPECT_TRUE(MasksCollide(g, floor)) << Name(mjOBJ_GEOM, g);
  }
}

// Physical check of the filter: poses that push a foot into the other foot and into
// the other shin (base high in the air) produce exactly those contacts.
TEST_F(DurusModel, FeetCollideWithEachOtherAndTheShins) {
  DataPtr data = MakeData(m);
  mjData* d = data.get();
  const auto pose = [&](double roll, double hip_pitch, double knee) {
    mj_resetData(m, d);
    d->qpos[2] = 3.0;
    d->qpos[map.qpos[kLeftHipRoll]] = roll;
    d->qpos[map.qpos[kLeftHipPitch]] = hip_pitch;
    d->qpos[map.qpos[kLeftKneePitch]] = knee;
    d->qpos[map.qpos[kLeftAnklePitch]] = hip_pitch;
    mj_forward(m, d);
  };
  const int left_foot = Id(mjOBJ_GEOM, "left_foot");
  const int right_foot = Id(mjOBJ_GEOM, "right_foot");
  const int right_shin = Id(mjOBJ_GEOM, "right_shin_collision");
  pose(0.0, 0.0, 0.0);
  EXPECT_EQ(d->ncon, 0);  // straight legs in the air: no self-contact
  pose(-0.15, 0.0, 0.0);  // left leg swung across under the right foot
  EXPECT_TRUE(InContact(d, left_foot, right_foot));
  // Knee bent so the left foot rises to mid-shin height, then swung across.
  pose(-0.32, -0.82, 1.64);
  EXPECT_TRUE(InContact(d, left_foot, right_shin));
}

// At the `stand` keyframe only the soles touch the floor, with a full box of contacts.
TEST_F(DurusModel, StandKeyframeTouchesTheFloorOnlyWithTheSoles) {
  DataPtr data = MakeData(m);
  mjData* d = data.get();
  ResetToKeyframe(m, d, "stand");
  const int floor = Id(mjOBJ_GEOM, "floor");
  std::array<int, 2> per_foot{0, 0};
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const int other = con.geom1 == floor ? con.geom2 : con.geom1;
    ASSERT_TRUE(con.geom1 == floor || con.geom2 == floor) << "self-contact at stand";
    ASSERT_TRUE(other == map.foot(Foot::kLeft) || other == map.foot(Foot::kRight))
        << Name(mjOBJ_GEOM, other) << " touches the floor";
    ++per_foot[other == map.foot(Foot::kLeft) ? 0 : 1];
  }
  EXPECT_EQ(per_foot[0], 4);
  EXPECT_EQ(per_foot[1], 4);
}

}  // namespace
}  // namespace stonewalk
