#include "model/joint_map.h"

#include <mujoco/mujoco.h>

#include "core/error.h"

namespace stonewalk {

const std::array<const char*, kJointCount> kJointNames = {
    "waist_yaw",       "waist_roll",       "waist_pitch",       "left_hip_yaw",
    "left_hip_roll",   "left_hip_pitch",   "left_knee_pitch",   "left_ankle_pitch",
    "left_ankle_roll", "left_spring",      "right_hip_yaw",     "right_hip_roll",
    "right_hip_pitch", "right_knee_pitch", "right_ankle_pitch", "right_ankle_roll",
    "right_spring"};

const std::array<Joint, kActuatorCount> kActuatedJoints = {
    kWaistYaw,     kWaistRoll,     kWaistPitch,     kLeftHipYaw,      kLeftHipRoll,
    kLeftHipPitch, kLeftKneePitch, kLeftAnklePitch, kLeftAnkleRoll,   kRightHipYaw,
    kRightHipRoll, kRightHipPitch, kRightKneePitch, kRightAnklePitch, kRightAnkleRoll};

namespace {

int RequireId(const mjModel* model, mjtObj type, const char* name) {
  const int id = mj_name2id(model, type, name);
  if (id < 0) throw InputError("", 0, name, "missing from the model");
  return id;
}

int RequireJoint(const mjModel* model, const char* name, mjtJoint type) {
  const int id = RequireId(model, mjOBJ_JOINT, name);
  if (model->jnt_type[id] != type) throw InputError("", 0, name, "joint has the wrong type");
  return id;
}

}  // namespace

JointMap MakeJointMap(const mjModel_* model) {
  JointMap map;
  map.nq = model->nq;
  map.nv = model->nv;
  map.nu = model->nu;
  const int root = RequireJoint(model, "root", mjJNT_FREE);
  map.root_qpos = model->jnt_qposadr[root];
  map.root_dof = model->jnt_dofadr[root];
  for (int j = 0; j < kJointCount; ++j) {
    const bool spring = j == kLeftSpring || j == kRightSpring;
    const int id = RequireJoint(model, kJointNames[j], spring ? mjJNT_SLIDE : mjJNT_HINGE);
    map.qpos[j] = model->jnt_qposadr[id];
    map.dof[j] = model->jnt_dofadr[id];
  }
  for (int i = 0; i < kActuatorCount; ++i) {
    const char* name = kJointNames[kActuatedJoints[i]];
    const int id = RequireId(model, mjOBJ_ACTUATOR, name);
    if (model->actuator_trntype[id] != mjTRN_JOINT ||
        model->actuator_trnid[2 * id] != mj_name2id(model, mjOBJ_JOINT, name)) {
      throw InputError("", 0, name, "actuator does not drive its joint");
    }
    map.actuator[i] = id;
  }
  const std::array<const char*, 2> sole_names = {"left_sole", "right_sole"};
  const std::array<const char*, 2> foot_names = {"left_foot", "right_foot"};
  for (int s = 0; s < 2; ++s) {
    map.sole_site[s] = RequireId(model, mjOBJ_SITE, sole_names[s]);
    map.foot_geom[s] = RequireId(model, mjOBJ_GEOM, foot_names[s]);
    map.foot_body[s] = model->geom_bodyid[map.foot_geom[s]];
  }
  map.pelvis_body = RequireId(model, mjOBJ_BODY, "pelvis");
  map.torso_body = RequireId(model, mjOBJ_BODY, "torso");
  return map;
}

}  // namespace stonewalk
