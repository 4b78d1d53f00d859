// Models and random states for the dynamics tests: a small inline biped with the DURUS
// names (free pelvis, waist, 6 hinges and a slide spring per leg, box feet with sole
// sites, tilted axes so no Jacobian entry is trivially zero), the real
// models/durus/durus.xml, each optionally with extra MJCF, and FootRootedXml: the same
// robot re-rooted at one sole, which is welded to the world exactly (no soft
// constraint), so its mj_forward accelerations are the flat-foot constrained dynamics.
#pragma once

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace stonewalk::testing {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

inline const char* kInlineBiped = R"(
<mujoco model="inline_biped">
  <option timestep="0.0005" integrator="Euler"/>
  <default>
    <joint limited="true" armature="0.2" damping="1"/>
    <geom contype="0" conaffinity="0"/>
    <default class="spring">
      <joint type="slide" axis="0 0 1" range="0 0.035" stiffness="45000" damping="1200"
             armature="0"/>
    </default>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05" contype="1" conaffinity="1"/>
    <body name="pelvis" pos="0 0 1">
      <freejoint name="root"/>
      <inertial pos="0.01 0 0.02" mass="10" diaginertia="0.09 0.05 0.1"/>
      <body name="torso" pos="0 0 0.1">
        <joint name="waist_pitch" axis="0 1 0.1" range="-0.3 0.5"/>
        <inertial pos="-0.01 0.01 0.25" mass="29" diaginertia="0.99 0.77 0.55"/>
      </body>
      SIDE_LEFT
      SIDE_RIGHT
    </body>
  </worldbody>
  <actuator>
    <motor joint="waist_pitch" gear="1"/>
    MOTORS_LEFT
    MOTORS_RIGHT
  </actuator>
</mujoco>)";

inline std::string InlineLeg(const std::string& side, double y) {
  std::ostringstream leg;
  leg << "<body name='" << side << "_hip_link' pos='0.01 " << y << " -0.07'>"
      << "<inertial pos='0 0 0.02' mass='2.5' diaginertia='0.004 0.0035 0.0045'/>"
      << "<joint name='" << side << "_hip_yaw' axis='0.05 0 1' range='-0.6 0.6'/>"
      << "<joint name='" << side << "_hip_roll' axis='1 0.05 0' range='-0.5 0.5'/>"
      << "<body name='" << side << "_thigh' pos='0 0 -0.02'>"
      << "<inertial pos='0.01 0 -0.18' mass='7' diaginertia='0.12 0.11 0.015'/>"
      << "<joint name='" << side << "_hip_pitch' axis='0 1 0' range='-1.6 0.8'/>"
      << "<body name='" << side << "_shin' pos='0 0 -0.44'>"
      << "<inertial pos='0 0.005 -0.17' mass='4.5' diaginertia='0.075 0.07 0.0056'/>"
      << "<joint name='" << side << "_knee_pitch' axis='0 1 0' range='0 2.4'/>"
      << "<body name='" << side << "_ankle_link' pos='0 0 -0.44'>"
      << "<inertial pos='0 0 -0.02' mass='1.5' diaginertia='0.0006 0.0005 0.0006'/>"
      << "<joint name='" << side << "_ankle_pitch' axis='0 1 0' range='-0.8 0.8'/>"
      << "<joint name='" << side << "_ankle_roll' axis='1 0 0' range='-0.5 0.5'/>"
      << "<body name='" << side << "_sole_link' pos='0.02 0 -0.1'>"
      << "<inertial pos='0.01 0 0.015' mass='1.25' diaginertia='0.0011 0.0061 0.007'/>"
      << "<joint name='" << side << "_spring' class='spring'/>"
      << "<geom name='" << side << "_foot' type='box' size='0.12 0.05 0.015' pos='0 0 0.015'"
      << " contype='2' conaffinity='1' condim='3' friction='1'/>"
      << "<site name='" << side << "_sole' pos='0 0 0'/>"
      << "</body></body></body></body></body>";
  return leg.str();
}

inline std::string InlineMotors(const std::string& side) {
  std::string motors;
  for (const char* joint :
       {"_hip_yaw", "_hip_roll", "_hip_pitch", "_knee_pitch", "_ankle_pitch", "_ankle_roll"}) {
    motors += "<motor joint='" + side + joint + "' gear='1'/>";
  }
  return motors;
}

inline void ReplaceFirst(std::string* text, const std::string& from, const std::string& to) {
  const size_t at = text->find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text->replace(at, from.size(), to);
}

// Compiles MJCF text through MuJoCo's virtual file system.
inline ModelPtr LoadFromString(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) return nullptr;
  const int file = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[file], xml.data(), xml.size());
  char error[1000] = "";
  ModelPtr model(mj_loadXML(name, vfs.get(), error, sizeof(error)));
  mj_deleteVFS(vfs.get());
  EXPECT_TRUE(model) << error;
  return model;
}

// `extra` is inserted just before </mujoco>.
inline std::string InlineBipedXml(const std::string& extra = "") {
  std::string xml = kInlineBiped;
  ReplaceFirst(&xml, "SIDE_LEFT", InlineLeg("left", 0.11));
  ReplaceFirst(&xml, "SIDE_RIGHT", InlineLeg("right", -0.11));
  ReplaceFirst(&xml, "MOTORS_LEFT", InlineMotors("left"));
  ReplaceFirst(&xml, "MOTORS_RIGHT", InlineMotors("right"));
  ReplaceFirst(&xml, "</mujoco>", extra + "</mujoco>");
  return xml;
}

// models/durus/durus.xml with its mesh directory made absolute and `extra` appended.
inline std::string DurusXml(const std::string& extra = "") {
  const std::string directory = std::string(STONEWALK_SOURCE_DIR) + "/models/durus/";
  std::ifstream file(directory + "durus.xml");
  EXPECT_TRUE(file.good()) << directory << "durus.xml";
  std::stringstream text;
  text << file.rdbuf();
  std::string xml = text.str();
  ReplaceFirst(&xml, "meshdir=\"", "meshdir=\"" + directory);
  const size_t end = xml.rfind("</mujoco>");
  EXPECT_NE(end, std::string::npos);
  if (end != std::string::npos) xml.insert(end, extra);
  return xml;
}

inline std::string ModelXml(const std::string& which, const std::string& extra = "") {
  return which == "durus" ? DurusXml(extra) : InlineBipedXml(extra);
}

// q uniform within each joint's range (unlimited hinges in ±π), a random base pose and
// unit quaternion; q̇ standard normal, the springs' scaled to 0.1 m/s.
inline void SetRandomState(const mjModel* m, mjData* d, std::mt19937* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int j = 0; j < m->njnt; ++j) {
    double* q = d->qpos + m->jnt_qposadr[j];
    const double* range = m->jnt_range + 2 * j;
    switch (m->jnt_type[j]) {
      case mjJNT_FREE: {
        q[0] = 0.5 * normal(*rng);
        q[1] = 0.5 * normal(*rng);
        q[2] = 1.0 + 0.1 * normal(*rng);
        for (int k = 3; k < 7; ++k) q[k] = normal(*rng);
        mju_normalize4(q + 3);
        break;
      }
      case mjJNT_HINGE:
      case mjJNT_SLIDE: {
        const double low = m->jnt_limited[j] ? range[0] : -mjPI;
        const double high = m->jnt_limited[j] ? range[1] : mjPI;
        q[0] = low + (high - low) * unit(*rng);
        break;
      }
      default:
        FAIL() << "ball joints are not used";
    }
  }
  for (int i = 0; i < m->nv; ++i) {
    const bool slide = m->jnt_type[m->dof_jntid[i]] == mjJNT_SLIDE;
    d->qvel[i] = (slide ? 0.1 : 1.0) * normal(*rng);
  }
}

// Both feet flat on the floor (sole tops at z = −depth), knees bent, everything at rest.
inline void SetStandingState(const mjModel* m, mjData* d, double depth) {
  mj_resetData(m, d);
  auto set = [&](const char* joint, double value) {
    d->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, joint)]] = value;
  };
  for (const char* side : {"left", "right"}) {
    const std::string s(side);
    set((s + "_hip_pitch").c_str(), -0.3);
    set((s + "_knee_pitch").c_str(), 0.6);
    set((s + "_ankle_pitch").c_str(), -0.3);
    set((s + "_spring").c_str(), 0.012);
  }
  mj_kinematics(m, d);
  const int sole = mj_name2id(m, mjOBJ_SITE, "left_sole");
  d->qpos[2] -= d->site_xpos[3 * sole + 2] + depth;
  mj_forward(m, d);
}

// The robot of (m, d) re-rooted at the body carrying `sole_site`, at d's configuration:
// that body is fixed to the world at its current pose, the chain from it to the free
// body is reversed (each joint moves into its former parent, axis negated, so its angle
// and velocity keep their meaning), every other body keeps its parent, and the free
// joint is dropped. Body frames and inertias are d's; joint zero is d's configuration
// (springref shifted to match); damping, armature and stiffness are copied; each
// actuator becomes an unlimited motor on the same joint with the same gear. No geoms,
// so no contacts; no joint limits.
inline std::string FootRootedXml(const mjModel* m, const mjData* d, const char* sole_site) {
  const int root = m->site_bodyid[mj_name2id(m, mjOBJ_SITE, sole_site)];
  std::vector<int> parent(m->nbody), joint_of(m->nbody, -1);
  for (int b = 1; b < m->nbody; ++b) {
    EXPECT_LE(m->body_jntnum[b], 1) << "FootRootedXml needs one joint per body";
    parent[b] = m->body_parentid[b];
    if (m->body_jntnum[b] == 1 && m->jnt_type[m->body_jntadr[b]] != mjJNT_FREE) {
      joint_of[b] = m->body_jntadr[b];
    }
  }
  // Reverse the path root → ... → free body: the joint that joined b to its parent now
  // joins the parent (a child of b) to b.
  std::vector<bool> flipped(m->njnt, false);
  for (int b = root; m->body_parentid[b] != 0; b = m->body_parentid[b]) {
    const int up = m->body_parentid[b];
    joint_of[up] = m->body_jntadr[b];
    flipped[m->body_jntadr[b]] = true;
    parent[up] = b;
  }
  parent[root] = 0;
  joint_of[root] = -1;

  std::ostringstream xml;
  xml.precision(17);
  const auto vec = [&xml](const mjtNum* v, int n) {
    for (int i = 0; i < n; ++i) xml << (i ? " " : "") << v[i];
  };
  // Children of each body, for a depth-first write.
  std::vector<std::vector<int>> children(m->nbody);
  for (int b = 1; b < m->nbody; ++b) {
    if (b == root || parent[b] != 0) children[parent[b]].push_back(b);
  }
  const std::function<void(int)> write_body = [&](int b) {
    const int p = parent[b];
    mjtNum pos[3], diff[3], inverse[4], quat[4];
    mju_sub3(diff, d->xpos + 3 * b, d->xpos + 3 * p);
    mju_rotVecMatT(pos, diff, d->xmat + 9 * p);
    mju_negQuat(inverse, d->xquat + 4 * p);
    mju_mulQuat(quat, inverse, d->xquat + 4 * b);
    xml << "<body name='" << mj_id2name(m, mjOBJ_BODY, b) << "' pos='";
    vec(pos, 3);
    xml << "' quat='";
    vec(quat, 4);
    xml << "'><inertial pos='";
    vec(m->body_ipos + 3 * b, 3);
    xml << "' quat='";
    vec(m->body_iquat + 4 * b, 4);
    xml << "' mass='" << m->body_mass[b] << "' diaginertia='";
    vec(m->body_inertia + 3 * b, 3);
    xml << "'/>";
    if (const int j = joint_of[b]; j >= 0) {
      mjtNum anchor[3], axis[3], world_axis[3];
      mju_sub3(diff, d->xanchor + 3 * j, d->xpos + 3 * b);
      mju_rotVecMatT(anchor, diff, d->xmat + 9 * b);
      mju_scl3(world_axis, d->xaxis + 3 * j, flipped[j] ? -1.0 : 1.0);
      mju_rotVecMatT(axis, world_axis, d->xmat + 9 * b);
      const int dof = m->jnt_dofadr[j];
      const mjtNum q_now = d->qpos[m->jnt_qposadr[j]];
      xml << "<joint name='" << mj_id2name(m, mjOBJ_JOINT, j) << "' type='"
          << (m->jnt_type[j] == mjJNT_SLIDE ? "slide" : "hinge") << "' pos='";
      vec(anchor, 3);
      xml << "' axis='";
      vec(axis, 3);
      xml << "' damping='" << m->dof_damping[dof] << "' armature='" << m->dof_armature[dof]
          << "' stiffness='" << m->jnt_stiffness[j] << "' springref='"
          << m->qpos_spring[m->jnt_qposadr[j]] - q_now << "'/>";
    }
    for (int c : children[b]) write_body(c);
    xml << "</body>";
  };
  xml << "<mujoco model='foot_rooted'><compiler angle='radian' inertiafromgeom='false'/>"
      << "<option gravity='";
  vec(m->opt.gravity, 3);
  xml << "'/><worldbody>";
  write_body(root);
  xml << "</worldbody><actuator>";
  for (int a = 0; a < m->nu; ++a) {
    xml << "<motor joint='" << mj_id2name(m, mjOBJ_JOINT, m->actuator_trnid[2 * a]) << "' gear='"
        << m->actuator_gear[6 * a] << "'/>";
  }
  xml << "</actuator></mujoco>";
  return xml.str();
}

}  // namespace stonewalk::testing
