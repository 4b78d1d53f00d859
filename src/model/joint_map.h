// Where each named joint, actuator, sole site and foot geom of the DURUS-like model
// lives inside mjModel's arrays. The controller, gait optimiser and logger index
// qpos/qvel/ctrl through a JointMap instead of hard-coded offsets; building one
// checks that the model carries every name the project relies on. This header does not include
// mujoco.h.
#pragma once

#include <array>
#include <string>

#include "core/walking_terms.h"

struct mjModel_;

namespace stonewalk {

// The 17 non-root joints in model order (qpos 7..23, qvel 6..22).
enum Joint : int {
  kWaistYaw,
  kWaistRoll,
  kWaistPitch,
  kLeftHipYaw,
  kLeftHipRoll,
  kLeftHipPitch,
  kLeftKneePitch,
  kLeftAnklePitch,
  kLeftAnkleRoll,
  kLeftSpring,
  kRightHipYaw,
  kRightHipRoll,
  kRightHipPitch,
  kRightKneePitch,
  kRightAnklePitch,
  kRightAnkleRoll,
  kRightSpring,
  kJointCount
};

// A leg's joints, root to sole.
enum LegJoint : int {
  kHipYaw,
  kHipRoll,
  kHipPitch,
  kKneePitch,
  kAnklePitch,
  kAnkleRoll,
  kSpring,
  kLegJointCount
};

constexpr int kActuatorCount = 15;

// Joint names in model order, e.g. kJointNames[kLeftKneePitch] == "left_knee_pitch".
extern const std::array<const char*, kJointCount> kJointNames;
// Actuated joints in actuator order (all joints except the two springs).
extern const std::array<Joint, kActuatorCount> kActuatedJoints;

// The model-order joint for `side`'s leg joint.
constexpr Joint LegJointOf(Foot side, LegJoint joint) {
  return static_cast<Joint>((side == Foot::kLeft ? kLeftHipYaw : kRightHipYaw) + joint);
}

struct JointMap {
  int nq = 0;
  int nv = 0;
  int nu = 0;
  int root_qpos = 0;  // free joint: position (3) then quaternion w, x, y, z (4)
  int root_dof = 0;   // free joint: world linear velocity (3), body angular velocity (3)
  std::array<int, kJointCount> qpos{};         // qpos address of each joint
  std::array<int, kJointCount> dof{};          // qvel address of each joint
  std::array<int, kActuatorCount> actuator{};  // actuator id driving kActuatedJoints[i]
  std::array<int, 2> sole_site{};              // site ids of left_sole, right_sole (index by Foot)
  std::array<int, 2> foot_geom{};              // geom ids of left_foot, right_foot
  std::array<int, 2> foot_body{};              // body ids holding the foot geoms
  int pelvis_body = 0;
  int torso_body = 0;

  int sole(Foot side) const { return sole_site[static_cast<int>(side)]; }
  int foot(Foot side) const { return foot_geom[static_cast<int>(side)]; }
};

// Looks every name up; throws InputError("", 0, <name>, "missing from the model") when
// one is absent or has the wrong type (root must be free, springs slide, others hinge).
JointMap MakeJointMap(const mjModel_* model);

}  // namespace stonewalk
