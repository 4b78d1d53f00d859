#include "gait/initial_guess.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "model/stand_pose.h"

namespace stonewalk::gait {
namespace {

constexpr double kTimeStep = 1e-3;  // central differences of the pattern [s]

}  // namespace

WalkingPattern::WalkingPattern(const mjModel* model, const GaitConfig& config)
    : model_(model),
      map_(MakeJointMap(model)),
      config_(config),
      data_(MakeData(model)),
      step_time_(config.target.step_length / config.target.speed),
      spring_(StaticSpringCompression(model)) {
  warm_start_.setZero();
  for (Foot side : {Foot::kLeft, Foot::kRight}) {
    warm_start_[CoordinateOf(LegJointOf(side, kHipPitch))] = -0.2;
    warm_start_[CoordinateOf(LegJointOf(side, kKneePitch))] = 0.4;
    warm_start_[CoordinateOf(LegJointOf(side, kAnklePitch))] = -0.2;
  }
}

void WalkingPattern::SolveLeg(Foot side, const Eigen::Vector3d& target, Coordinates* q) {
  const int site = map_.sole(side);
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jp(3, model_->nv), jr(3, model_->nv);
  constexpr int kMaxIterations = 100;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    Eigen::Map<Eigen::VectorXd>(data_->qpos, model_->nq) = ToQpos(map_, *q);
    mj_kinematics(model_, data_.get());
    mj_comPos(model_, data_.get());
    const Eigen::Vector3d position = Eigen::Map<const Eigen::Vector3d>(data_->site_xpos + 3 * site);
    const Eigen::Matrix3d rotation =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data_->site_xmat + 9 * site);
    const Eigen::AngleAxisd rotation_error(rotation.transpose());
    Eigen::Matrix<double, 6, 1> error;
    error << target - position, rotation_error.angle() * rotation_error.axis();
    if (error.norm() < 1e-11) return;
    mj_jacSite(model_, data_.get(), jp.data(), jr.data(), site);
    Eigen::Matrix<double, 6, 6> jacobian;
    for (int k = 0; k < 6; ++k) {
      const int dof = map_.dof[LegJointOf(side, static_cast<LegJoint>(k))];
      jacobian.col(k) << jp.col(dof), jr.col(dof);
    }
    const Eigen::Matrix<double, 6, 1> step = jacobian.partialPivLu().solve(error);
    for (int k = 0; k < 6; ++k)
      (*q)[CoordinateOf(LegJointOf(side, static_cast<LegJoint>(k)))] += step[k];
  }
  throw std::runtime_error("initial guess: inverse kinematics of the walking pattern failed");
}

Coordinates WalkingPattern::Position(double t) {
  const double l = config_.target.step_length, w = config_.target.step_width;
  const double ds = config_.domains.ds_duration, ss = step_time_ - ds;
  Coordinates q = warm_start_;
  q[0] = -0.5 * l + config_.guess.pelvis_offset + config_.target.speed * t;
  q[1] = -0.5 * w + config_.guess.lateral_sway * std::sin(M_PI * t / step_time_);
  q[2] = config_.guess.pelvis_height;
  q.segment<3>(3).setZero();
  for (Joint waist : {kWaistYaw, kWaistRoll, kWaistPitch}) q[CoordinateOf(waist)] = 0.0;
  q[CoordinateOf(kLeftSpring)] = spring_;
  q[CoordinateOf(kRightSpring)] = spring_;
  Eigen::Vector3d swing(-l, -w, 0.0);
  if (t > ds) {
    const double s = std::clamp((t - ds) / ss, 0.0, 1.0);
    swing.x() = -l + 2.0 * l * s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
    swing.z() = 16.0 * config_.guess.swing_height * s * s * (1.0 - s) * (1.0 - s);
  }
  SolveLeg(Foot::kLeft, Eigen::Vector3d::Zero(), &q);
  SolveLeg(Foot::kRight, swing, &q);
  warm_start_ = q;
  return q;
}

Coordinates WalkingPattern::Rate(double t) {
  const Coordinates ahead = Position(t + kTimeStep);
  const Coordinates behind = Position(t - kTimeStep);
  return (ahead - behind) / (2.0 * kTimeStep);
}

Coordinates WalkingPattern::Acceleration(double t) {
  const Coordinates ahead = Position(t + kTimeStep);
  const Coordinates here = Position(t);
  const Coordinates behind = Position(t - kTimeStep);
  return (ahead - 2.0 * here + behind) / (kTimeStep * kTimeStep);
}

}  // namespace stonewalk::gait
