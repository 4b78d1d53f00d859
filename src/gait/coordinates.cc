#include "gait/coordinates.h"

#include <Eigen/Geometry>
#include <cmath>

#include "model/symmetry.h"

namespace stonewalk::gait {
namespace {

Eigen::Quaterniond EulerToQuaternion(double roll, double pitch, double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
}

}  // namespace

Eigen::Matrix3d BodyRateMatrix(double roll, double pitch) {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  Eigen::Matrix3d e;
  e << 1.0, 0.0, -sp,    //
      0.0, cr, sr * cp,  //
      0.0, -sr, cr * cp;
  return e;
}

Eigen::VectorXd ToQpos(const JointMap& map, const Coordinates& c) {
  Eigen::VectorXd qpos = Eigen::VectorXd::Zero(map.nq);
  const int r = map.root_qpos;
  qpos.segment<3>(r) = c.head<3>();
  const Eigen::Quaterniond quat = EulerToQuaternion(c[kBaseRoll], c[kBasePitch], c[kBaseYaw]);
  qpos[r + 3] = quat.w();
  qpos[r + 4] = quat.x();
  qpos[r + 5] = quat.y();
  qpos[r + 6] = quat.z();
  for (int j = 0; j < kJointCount; ++j) qpos[map.qpos[j]] = c[kFirstJoint + j];
  return qpos;
}

Eigen::VectorXd ToQvel(const JointMap& map, const Coordinates& c, const Coordinates& rate) {
  Eigen::VectorXd qvel = Eigen::VectorXd::Zero(map.nv);
  const int r = map.root_dof;
  qvel.segment<3>(r) = rate.head<3>();
  qvel.segment<3>(r + 3) = BodyRateMatrix(c[kBaseRoll], c[kBasePitch]) * rate.segment<3>(3);
  for (int j = 0; j < kJointCount; ++j) qvel[map.dof[j]] = rate[kFirstJoint + j];
  return qvel;
}

Eigen::VectorXd ToQacc(const JointMap& map, const Coordinates& c, const Coordinates& rate,
                       const Coordinates& acceleration) {
  Eigen::VectorXd qacc = Eigen::VectorXd::Zero(map.nv);
  const int r = map.root_dof;
  qacc.segment<3>(r) = acceleration.head<3>();
  const double cr = std::cos(c[kBaseRoll]), sr = std::sin(c[kBaseRoll]);
  const double cp = std::cos(c[kBasePitch]), sp = std::sin(c[kBasePitch]);
  const double dr = rate[kBaseRoll], dp = rate[kBasePitch], dy = rate[kBaseYaw];
  // d/dt (E ė) = E ë + Ė ė.
  const Eigen::Vector3d edot_rate(-cp * dp * dy, -sr * dr * dp + (cr * dr * cp - sr * sp * dp) * dy,
                                  -cr * dr * dp + (-sr * dr * cp - cr * sp * dp) * dy);
  qacc.segment<3>(r + 3) =
      BodyRateMatrix(c[kBaseRoll], c[kBasePitch]) * acceleration.segment<3>(3) + edot_rate;
  for (int j = 0; j < kJointCount; ++j) qacc[map.dof[j]] = acceleration[kFirstJoint + j];
  return qacc;
}

Coordinates FromQpos(const JointMap& map, const Eigen::VectorXd& qpos) {
  Coordinates c;
  const int r = map.root_qpos;
  c.head<3>() = qpos.segment<3>(r);
  const Eigen::Matrix3d rot = Eigen::Quaterniond(qpos[r + 3], qpos[r + 4], qpos[r + 5], qpos[r + 6])
                                  .normalized()
                                  .toRotationMatrix();
  c[kBaseYaw] = std::atan2(rot(1, 0), rot(0, 0));
  c[kBasePitch] = std::asin(std::clamp(-rot(2, 0), -1.0, 1.0));
  c[kBaseRoll] = std::atan2(rot(2, 1), rot(2, 2));
  for (int j = 0; j < kJointCount; ++j) c[kFirstJoint + j] = qpos[map.qpos[j]];
  return c;
}

Coordinates FromQvel(const JointMap& map, const Eigen::VectorXd& qpos,
                     const Eigen::VectorXd& qvel) {
  const Coordinates c = FromQpos(map, qpos);
  Coordinates rate;
  const int r = map.root_dof;
  rate.head<3>() = qvel.segment<3>(r);
  rate.segment<3>(3) = BodyRateMatrix(c[kBaseRoll], c[kBasePitch])
                           .partialPivLu()
                           .solve(Eigen::Vector3d(qvel.segment<3>(r + 3)));
  for (int j = 0; j < kJointCount; ++j) rate[kFirstJoint + j] = qvel[map.dof[j]];
  return rate;
}

Coordinates RelabelPosition(const JointMap& map, const Coordinates& c, double step_length,
                            double step_width) {
  Coordinates mirrored = FromQpos(map, MirrorQpos(map, ToQpos(map, c)));
  mirrored[0] -= step_length;
  mirrored[1] -= step_width;
  return mirrored;
}

Coordinates RelabelRate(const JointMap& map, const Coordinates& c, const Coordinates& rate) {
  const Eigen::VectorXd mirrored_qpos = MirrorQpos(map, ToQpos(map, c));
  return FromQvel(map, mirrored_qpos, MirrorQvel(map, ToQvel(map, c, rate)));
}

}  // namespace stonewalk::gait
