#include "gait/gait_outputs.h"

#include <Eigen/Geometry>
#include <array>
#include <stdexcept>

#include "control/virtual_constraints.h"

namespace stonewalk::gait {
namespace {

constexpr std::array<const char*, kSingleSupportOutputs> kOutputNames = {
    "stance_knee_pitch", "stance_torso_pitch", "stance_ankle_roll", "stance_torso_roll",
    "stance_hip_yaw",    "waist_roll",         "waist_pitch",       "waist_yaw",
    "swing_knee_pitch",  "swing_slope",        "swing_leg_roll",    "swing_foot_roll",
    "swing_foot_pitch",  "swing_foot_yaw"};

constexpr int kLinearOutputs = kFirstSwingFootOutput;

double BodyOffset(const mjModel* model, const char* body) {
  const int id = mj_name2id(model, mjOBJ_BODY, body);
  if (id < 0) throw std::invalid_argument(std::string("gait outputs: no body ") + body);
  return Eigen::Map<const Eigen::Vector3d>(model->body_pos + 3 * id).norm();
}

// Rows of the outputs that are linear in the coordinates: y = L q (kLinearOutputs × 23).
Eigen::Matrix<double, kLinearOutputs, kCoordinates> LinearOutputs(const LegGeometry& leg,
                                                                  Foot stance) {
  const Foot swing = Other(stance);
  auto s = [&](LegJoint j) { return CoordinateOf(LegJointOf(stance, j)); };
  auto ns = [&](LegJoint j) { return CoordinateOf(LegJointOf(swing, j)); };
  Eigen::Matrix<double, kLinearOutputs, kCoordinates> l;
  l.setZero();
  l(0, s(kKneePitch)) = 1.0;
  l(1, s(kAnklePitch)) = l(1, s(kKneePitch)) = l(1, s(kHipPitch)) = -1.0;
  l(2, s(kAnkleRoll)) = 1.0;
  l(3, s(kAnkleRoll)) = l(3, s(kHipRoll)) = -1.0;
  l(4, s(kHipYaw)) = 1.0;
  l(5, CoordinateOf(kWaistRoll)) = 1.0;
  l(6, CoordinateOf(kWaistPitch)) = 1.0;
  l(7, CoordinateOf(kWaistYaw)) = 1.0;
  l(8, ns(kKneePitch)) = 1.0;
  l(9, s(kAnklePitch)) = l(9, s(kKneePitch)) = l(9, s(kHipPitch)) = -1.0;
  l(9, ns(kKneePitch)) = leg.calf / (leg.calf + leg.thigh);
  l(9, ns(kHipPitch)) = 1.0;
  l(10, s(kHipRoll)) = 1.0;
  l(10, ns(kHipRoll)) = -1.0;
  return l;
}

}  // namespace

const char* OutputName(int index) { return kOutputNames.at(static_cast<size_t>(index)); }

LegGeometry ReadLegGeometry(const mjModel* model) {
  LegGeometry leg;
  leg.thigh = BodyOffset(model, "left_shin");
  leg.calf = BodyOffset(model, "left_ankle_pitch_link");
  leg.ankle = BodyOffset(model, "left_sole_link");
  const int foot = mj_name2id(model, mjOBJ_GEOM, "left_foot");
  if (foot < 0) throw std::invalid_argument("gait outputs: no geom left_foot");
  leg.foot_half_length = model->geom_size[3 * foot];
  leg.foot_half_width = model->geom_size[3 * foot + 1];
  return leg;
}

double HipPosition(const LegGeometry& leg, Foot stance, const Coordinates& q) {
  const auto at = [&](LegJoint j) { return q[CoordinateOf(LegJointOf(stance, j))]; };
  return LinearHipPosition(LegLengths{leg.ankle, leg.calf, leg.thigh}, at(kAnklePitch),
                           at(kKneePitch), at(kHipPitch));
}

double HipVelocity(const LegGeometry& leg, Foot stance, const Coordinates& qdot) {
  return HipPosition(leg, stance, qdot);
}

void ActualOutputs(Domain domain, Foot stance, const LegGeometry& leg, const Coordinates& q,
                   const Coordinates& qdot, const RobotState& state, Eigen::VectorXd* y,
                   Eigen::VectorXd* ydot) {
  const int n = OutputCount(domain);
  y->resize(n);
  ydot->resize(n);
  const auto linear = LinearOutputs(leg, stance);
  const Eigen::Matrix<double, kLinearOutputs, 1> yl = linear * q;
  const Eigen::Matrix<double, kLinearOutputs, 1> ydl = linear * qdot;
  const int count = std::min(n, kLinearOutputs);
  y->head(count) = yl.head(count);
  ydot->head(count) = ydl.head(count);
  if (domain == Domain::kDoubleSupport) return;

  const Foot swing = Other(stance);
  const SoleKinematics& sole = swing == Foot::kLeft ? state.left_sole : state.right_sole;
  const Eigen::Vector3d omega = sole.jacobian.bottomRows<3>() * state.qvel;
  // Inner is toward the stance foot: +y of a right sole, −y of a left sole.
  const double inner = swing == Foot::kRight ? 1.0 : -1.0;
  const Eigen::Vector3d across =
      sole.rotation * Eigen::Vector3d(0, 2 * inner * leg.foot_half_width, 0);
  const Eigen::Vector3d along = sole.rotation * Eigen::Vector3d(2 * leg.foot_half_length, 0, 0);
  const Eigen::Vector3d across_rate = omega.cross(across);
  const Eigen::Vector3d along_rate = omega.cross(along);
  (*y)[kFirstSwingFootOutput] = across.z();
  (*y)[kFirstSwingFootOutput + 1] = along.z();
  (*y)[kFirstSwingFootOutput + 2] = along.y();
  (*ydot)[kFirstSwingFootOutput] = across_rate.z();
  (*ydot)[kFirstSwingFootOutput + 1] = along_rate.z();
  (*ydot)[kFirstSwingFootOutput + 2] = along_rate.y();
}

}  // namespace stonewalk::gait
