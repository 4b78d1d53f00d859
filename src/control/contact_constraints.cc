#include "control/contact_constraints.h"

#include <stdexcept>

namespace stonewalk {
namespace {

constexpr int kFz = 2;
constexpr int kMx = 3;
constexpr int kMy = 4;
constexpr int kMz = 5;

}  // namespace

ContactConstraint SoleFrameContactConstraint(const ContactLimits& limits) {
  const double mu = limits.friction;
  const double x = limits.cop_half_length;
  const double y = limits.cop_half_width;
  const double c = limits.yaw_moment_arm;
  ContactConstraint out;
  ContactRows& C = out.rows;
  C.setZero();
  out.bounds.setZero();
  C(kContactNormal, kFz) = 1.0;
  out.bounds(kContactNormal) = limits.min_normal_force;
  // Friction pyramid: |fx| ≤ μ fz, |fy| ≤ μ fz.
  C.row(kContactFrictionXPositive) << -1.0, 0.0, mu, 0.0, 0.0, 0.0;
  C.row(kContactFrictionXNegative) << 1.0, 0.0, mu, 0.0, 0.0, 0.0;
  C.row(kContactFrictionYPositive) << 0.0, -1.0, mu, 0.0, 0.0, 0.0;
  C.row(kContactFrictionYNegative) << 0.0, 1.0, mu, 0.0, 0.0, 0.0;
  // A pressure distribution with resultant fz at (px, py) has m = (py fz, −px fz, ·).
  C(kContactPressureToe, kFz) = x;
  C(kContactPressureToe, kMy) = 1.0;
  C(kContactPressureHeel, kFz) = x;
  C(kContactPressureHeel, kMy) = -1.0;
  C(kContactPressureLeft, kFz) = y;
  C(kContactPressureLeft, kMx) = -1.0;
  C(kContactPressureRight, kFz) = y;
  C(kContactPressureRight, kMx) = 1.0;
  C(kContactYawPositive, kFz) = c;
  C(kContactYawPositive, kMz) = -1.0;
  C(kContactYawNegative, kFz) = c;
  C(kContactYawNegative, kMz) = 1.0;
  return out;
}

ContactRows WorldFrameContactRows(const ContactRows& sole_rows, const Eigen::Matrix3d& rotation) {
  // w_sole = diag(Rᵀ, Rᵀ) λ, so C w_sole = [C_f Rᵀ, C_m Rᵀ] λ.
  ContactRows world;
  world.leftCols<3>().noalias() = sole_rows.leftCols<3>() * rotation.transpose();
  world.rightCols<3>().noalias() = sole_rows.rightCols<3>() * rotation.transpose();
  return world;
}

void ContactRowsOnTorques(const ContactConstraint& constraint, const Eigen::Matrix3d& rotation,
                          const Eigen::Ref<const Eigen::MatrixXd>& force_gain,
                          const Eigen::Ref<const Eigen::VectorXd>& force_offset,
                          Eigen::Ref<Eigen::MatrixXd> rows, Eigen::Ref<Eigen::VectorXd> bounds) {
  if (force_gain.rows() != 6 || force_offset.size() != 6 || rows.rows() != kContactRowCount ||
      rows.cols() != force_gain.cols() || bounds.size() != kContactRowCount) {
    throw std::invalid_argument("ContactRowsOnTorques: size mismatch");
  }
  const ContactRows world = WorldFrameContactRows(constraint.rows, rotation);
  rows.noalias() = world * force_gain;
  bounds = constraint.bounds;
  bounds.noalias() -= world * force_offset;
}

ContactBounds ContactSlack(const ContactConstraint& constraint, const Wrench& sole_wrench) {
  return constraint.rows * sole_wrench - constraint.bounds;
}

}  // namespace stonewalk
