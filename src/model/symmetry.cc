#include "model/symmetry.h"

#include <stdexcept>

namespace stonewalk {

Joint MirrorJoint(Joint joint) {
  if (joint >= kLeftHipYaw && joint <= kLeftSpring) {
    return static_cast<Joint>(joint - kLeftHipYaw + kRightHipYaw);
  }
  if (joint >= kRightHipYaw && joint <= kRightSpring) {
    return static_cast<Joint>(joint - kRightHipYaw + kLeftHipYaw);
  }
  return joint;
}

double MirrorSign(Joint joint) {
  switch (joint) {
    case kWaistYaw:
    case kWaistRoll:
    case kLeftHipYaw:
    case kLeftHipRoll:
    case kLeftAnkleRoll:
    case kRightHipYaw:
    case kRightHipRoll:
    case kRightAnkleRoll:
      return -1.0;
    default:
      return 1.0;
  }
}

Eigen::VectorXd MirrorQpos(const JointMap& map, const Eigen::VectorXd& qpos) {
  if (qpos.size() != map.nq) throw std::invalid_argument("MirrorQpos: qpos has the wrong size");
  Eigen::VectorXd mirrored = qpos;
  const int r = map.root_qpos;
  mirrored[r + 1] = -qpos[r + 1];
  mirrored[r + 4] = -qpos[r + 4];  // quaternion x
  mirrored[r + 6] = -qpos[r + 6];  // quaternion z
  for (int j = 0; j < kJointCount; ++j) {
    const Joint joint = static_cast<Joint>(j);
    mirrored[map.qpos[MirrorJoint(joint)]] = MirrorSign(joint) * qpos[map.qpos[j]];
  }
  return mirrored;
}

Eigen::VectorXd MirrorQvel(const JointMap& map, const Eigen::VectorXd& qvel) {
  if (qvel.size() != map.nv) throw std::invalid_argument("MirrorQvel: qvel has the wrong size");
  Eigen::VectorXd mirrored = qvel;
  const int r = map.root_dof;
  mirrored[r + 1] = -qvel[r + 1];  // linear y
  mirrored[r + 3] = -qvel[r + 3];  // angular x
  mirrored[r + 5] = -qvel[r + 5];  // angular z
  for (int j = 0; j < kJointCount; ++j) {
    const Joint joint = static_cast<Joint>(j);
    mirrored[map.dof[MirrorJoint(joint)]] = MirrorSign(joint) * qvel[map.dof[j]];
  }
  return mirrored;
}

Eigen::VectorXd MirrorCtrl(const Eigen::VectorXd& ctrl) {
  if (ctrl.size() != kActuatorCount) {
    throw std::invalid_argument("MirrorCtrl: ctrl has the wrong size");
  }
  std::array<int, kJointCount> actuator_of_joint{};
  for (int i = 0; i < kActuatorCount; ++i) actuator_of_joint[kActuatedJoints[i]] = i;
  Eigen::VectorXd mirrored(kActuatorCount);
  for (int i = 0; i < kActuatorCount; ++i) {
    const Joint joint = kActuatedJoints[i];
    mirrored[actuator_of_joint[MirrorJoint(joint)]] = MirrorSign(joint) * ctrl[i];
  }
  return mirrored;
}

}  // namespace stonewalk
