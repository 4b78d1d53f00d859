// Admissibility of a flat-foot contact wrench (docs/method.md §2, beyond the paper): the QP
// must keep the wrench the ground exerts on a stance sole inside the set a rigid flat
// contact can really produce, because MuJoCo's feet can tip and slip. In the sole frame
// (origin at the sole-bottom centre, x to the toe, z along the normal), with force
// f = (fx, fy, fz) and moment m = (mx, my, mz) about the origin, the set is the
// polyhedron C w ≥ d of these rows, in this order:
//   0      fz ≥ fz_min                                  (unilateral normal force)
//   1..4   μ fz ∓ fx ≥ 0, μ fz ∓ fy ≥ 0                 (friction pyramid)
//   5..8   X fz ∓ my ≥ 0, Y fz ∓ mx ≥ 0                 (centre of pressure −my/fz,
//          mx/fz inside the sole's half-length X and half-width Y)
//   9..10  c fz ∓ mz ≥ 0                                (bounded yaw moment)
// The constrained dynamics give λ = [force; moment] in world coordinates, so the rows
// the QP uses are C·diag(Rᵀ, Rᵀ) λ ≥ d with R the sole's world rotation.
#pragma once

#include <Eigen/Core>

namespace stonewalk {

// Bounds on each sole's contact wrench. The defaults keep a margin inside the model's
// friction (1.0) and sole (0.24 × 0.10 m).
struct ContactLimits {
  double friction = 0.6;          // μ: |f_x|, |f_y| ≤ μ f_z
  double min_normal_force = 0.0;  // fz_min [N]; 0 lets a foot unload
  double cop_half_length = 0.10;  // X: |m_y| ≤ X f_z, the CoP along the sole [m]
  double cop_half_width = 0.04;   // Y: |m_x| ≤ Y f_z, the CoP across the sole [m]
  double yaw_moment_arm = 0.02;   // c: |m_z| ≤ c f_z [m]
};

// Row numbers of the rows above, and their count.
enum ContactRow : int {
  kContactNormal = 0,
  kContactFrictionXPositive = 1,  // μ fz − fx ≥ 0
  kContactFrictionXNegative = 2,  // μ fz + fx ≥ 0
  kContactFrictionYPositive = 3,  // μ fz − fy ≥ 0
  kContactFrictionYNegative = 4,  // μ fz + fy ≥ 0
  kContactPressureHeel = 5,       // X fz − my ≥ 0 (CoP x = −my/fz ≥ −X)
  kContactPressureToe = 6,        // X fz + my ≥ 0 (CoP x ≤ X)
  kContactPressureLeft = 7,       // Y fz − mx ≥ 0 (CoP y = mx/fz ≤ Y)
  kContactPressureRight = 8,      // Y fz + mx ≥ 0 (CoP y ≥ −Y)
  kContactYawPositive = 9,        // c fz − mz ≥ 0
  kContactYawNegative = 10,       // c fz + mz ≥ 0
  kContactRowCount = 11,
};

using ContactRows = Eigen::Matrix<double, kContactRowCount, 6>;
using ContactBounds = Eigen::Matrix<double, kContactRowCount, 1>;
using Wrench = Eigen::Matrix<double, 6, 1>;  // [force; moment]

// C and d for a wrench in the sole frame. Any limits give rows; a negative size or
// friction gives a set with no loaded wrench in it (the settings table bounds user input).
struct ContactConstraint {
  ContactRows rows;      // C
  ContactBounds bounds;  // d
};
ContactConstraint SoleFrameContactConstraint(const ContactLimits& limits);

// The same rows acting on the world-frame wrench λ of the constrained dynamics:
// C·diag(Rᵀ, Rᵀ), for the sole rotation R (columns: sole axes in world).
ContactRows WorldFrameContactRows(const ContactRows& sole_rows, const Eigen::Matrix3d& rotation);

// The rows on the torques for one foot whose world-frame wrench is
// λ = force_offset + force_gain·u (its 6-block of ConstrainedDynamicsResult):
// rows·u ≥ bounds with rows = C_w force_gain, bounds = d − C_w force_offset, C_w the
// world-frame rows. rows must be kContactRowCount × nu, bounds kContactRowCount;
// throws std::invalid_argument on other sizes. Does not allocate.
void ContactRowsOnTorques(const ContactConstraint& constraint, const Eigen::Matrix3d& rotation,
                          const Eigen::Ref<const Eigen::MatrixXd>& force_gain,
                          const Eigen::Ref<const Eigen::VectorXd>& force_offset,
                          Eigen::Ref<Eigen::MatrixXd> rows, Eigen::Ref<Eigen::VectorXd> bounds);

// C w − d: every entry ≥ 0 exactly when w is admissible.
ContactBounds ContactSlack(const ContactConstraint& constraint, const Wrench& sole_wrench);

}  // namespace stonewalk
