#include "control/contact_constraints.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <random>
#include <stdexcept>
#include <vector>

namespace stonewalk {
namespace {

// The wrench of point forces f_k at sole points (x_k, y_k, 0), about the sole centre.
Wrench PointForces(const std::vector<Eigen::Vector3d>& points,
                   const std::vector<Eigen::Vector3d>& forces) {
  Wrench w = Wrench::Zero();
  for (size_t k = 0; k < points.size(); ++k) {
    w.head<3>() += forces[k];
    w.tail<3>() += points[k].cross(forces[k]);
  }
  return w;
}

// Rows whose slack is negative.
std::vector<int> ViolatedRows(const ContactConstraint& c, const Wrench& w) {
  std::vector<int> rows;
  const ContactBounds slack = ContactSlack(c, w);
  for (int i = 0; i < kContactRowCount; ++i) {
    if (slack(i) < 0.0) rows.push_back(i);
  }
  return rows;
}

TEST(ContactConstraintTest, WrenchOfForcesInsideTheSoleIsAdmissible) {
  // Pressure (vertical forces) at random points inside the CoP box plus a tangential
  // force within μ/2 of the normal: every row holds, and the CoP the rows imply is the
  // force-weighted mean of the points.
  const ContactLimits params;
  const ContactConstraint c = SoleFrameContactConstraint(params);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> weight(20.0, 200.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Eigen::Vector3d> points, forces;
    Eigen::Vector3d cop = Eigen::Vector3d::Zero();
    double total = 0.0;
    for (int k = 0; k < 4; ++k) {
      points.emplace_back(0.9 * params.cop_half_length * unit(rng),
                          0.9 * params.cop_half_width * unit(rng), 0.0);
      forces.emplace_back(0.0, 0.0, weight(rng));
      cop += forces.back().z() * points.back();
      total += forces.back().z();
    }
    cop /= total;
    // Tangential force at the centre: adds no moment about it.
    points.emplace_back(0.0, 0.0, 0.0);
    forces.emplace_back(0.5 * params.friction * total * unit(rng),
                        0.5 * params.friction * total * unit(rng), 0.0);
    const Wrench w = PointForces(points, forces);
    EXPECT_TRUE(ViolatedRows(c, w).empty()) << "trial " << trial;
    EXPECT_NEAR(-w(4) / w(2), cop.x(), 1e-12);
    EXPECT_NEAR(w(3) / w(2), cop.y(), 1e-12);
  }
}

TEST(ContactConstraintTest, EachViolationBreaksExactlyItsRow) {
  ContactLimits params;
  params.min_normal_force = 10.0;  // a floor the light wrench below can fall short of
  const ContactConstraint c = SoleFrameContactConstraint(params);
  const double fz = 400.0;
  const double mu = params.friction;
  // A centred, purely normal wrench, then one limit exceeded by 10 % at a time.
  Wrench base = Wrench::Zero();
  base(2) = fz;
  ASSERT_TRUE(ViolatedRows(c, base).empty());
  struct Case {
    int index;     // wrench component changed
    double value;  // its new value
    int row;       // the one row that must break
  };
  const double over = 1.1;
  const std::array<Case, 10> cases = {{
      {0, over * mu * fz, kContactFrictionXPositive},
      {0, -over * mu * fz, kContactFrictionXNegative},
      {1, over * mu * fz, kContactFrictionYPositive},
      {1, -over * mu * fz, kContactFrictionYNegative},
      // CoP at x = −my/fz beyond the toe, then behind the heel.
      {4, -over * params.cop_half_length * fz, kContactPressureToe},
      {4, over * params.cop_half_length * fz, kContactPressureHeel},
      // CoP at y = mx/fz beyond the left edge, then the right edge.
      {3, over * params.cop_half_width * fz, kContactPressureLeft},
      {3, -over * params.cop_half_width * fz, kContactPressureRight},
      {5, over * params.yaw_moment_arm * fz, kContactYawPositive},
      {5, -over * params.yaw_moment_arm * fz, kContactYawNegative},
  }};
  for (const Case& k : cases) {
    Wrench w = base;
    w(k.index) = k.value;
    EXPECT_EQ(ViolatedRows(c, w), std::vector<int>{k.row}) << "component " << k.index;
    // Just inside the limit the row holds again.
    w(k.index) = k.value / over * 0.99;
    EXPECT_TRUE(ViolatedRows(c, w).empty()) << "component " << k.index;
  }
  // A normal force below the floor breaks the normal row only (nothing else acts).
  Wrench light = Wrench::Zero();
  light(2) = 0.5 * params.min_normal_force;
  EXPECT_EQ(ViolatedRows(c, light), std::vector<int>{kContactNormal});
  // Pulling on the ground (fz < 0) breaks every row: each bounds something by a
  // non-negative multiple of fz.
  Wrench pull = Wrench::Zero();
  pull(2) = -10.0;
  EXPECT_EQ(ViolatedRows(c, pull).size(), static_cast<size_t>(kContactRowCount));
}

TEST(ContactConstraintTest, RowsCarryTheParameters) {
  ContactLimits params;
  params.friction = 0.5;
  params.min_normal_force = 3.0;
  params.cop_half_length = 0.1;
  params.cop_half_width = 0.04;
  params.yaw_moment_arm = 0.02;
  const ContactConstraint c = SoleFrameContactConstraint(params);
  // A wrench exactly on every limit at once has zero slack in the limited rows.
  Wrench w;
  const double fz = 100.0;
  w << 0.5 * fz, 0.5 * fz, fz, 0.04 * fz, -0.1 * fz, 0.02 * fz;
  const ContactBounds slack = ContactSlack(c, w);
  for (int row : {kContactFrictionXPositive, kContactFrictionYPositive, kContactPressureToe,
                  kContactPressureLeft, kContactYawPositive}) {
    EXPECT_NEAR(slack(row), 0.0, 1e-12) << row;
  }
  EXPECT_NEAR(slack(kContactNormal), fz - 3.0, 1e-12);
  EXPECT_NEAR(slack(kContactFrictionXNegative), 2.0 * 0.5 * fz, 1e-12);
}

TEST(ContactConstraintTest, WorldRowsActOnTheRotatedWrench) {
  const ContactConstraint c = SoleFrameContactConstraint(ContactLimits());
  std::mt19937 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix3d rotation =
        Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng))
            .normalized()
            .toRotationMatrix();
    Wrench sole_wrench;
    for (int i = 0; i < 6; ++i) sole_wrench(i) = 50.0 * normal(rng);
    Wrench world_wrench;
    world_wrench << rotation * sole_wrench.head<3>(), rotation * sole_wrench.tail<3>();
    const ContactRows world_rows = WorldFrameContactRows(c.rows, rotation);
    EXPECT_LT((world_rows * world_wrench - c.rows * sole_wrench).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(ContactConstraintTest, TorqueRowsAreTheSlackOfTheAffineWrench) {
  // rows·u − bounds equals C w − d for the sole-frame wrench w = Rᵀ(a + B u), so the
  // QP's rows hold exactly when the wrench the torques produce is admissible.
  const ContactConstraint c = SoleFrameContactConstraint(ContactLimits());
  std::mt19937 rng(6);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int nu = 15;
  Eigen::MatrixXd rows(kContactRowCount, nu);
  Eigen::VectorXd bounds(kContactRowCount);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix3d rotation =
        Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng))
            .normalized()
            .toRotationMatrix();
    const Eigen::MatrixXd gain = Eigen::MatrixXd::NullaryExpr(6, nu, [&] { return normal(rng); });
    const Eigen::VectorXd offset =
        100.0 * Eigen::VectorXd::NullaryExpr(6, [&] { return normal(rng); });
    ContactRowsOnTorques(c, rotation, gain, offset, rows, bounds);
    const Eigen::VectorXd u = 50.0 * Eigen::VectorXd::NullaryExpr(nu, [&] { return normal(rng); });
    const Eigen::VectorXd world = offset + gain * u;
    Wrench sole;
    sole << rotation.transpose() * world.head<3>(), rotation.transpose() * world.tail<3>();
    const ContactBounds expected = ContactSlack(c, sole);
    EXPECT_LT((rows * u - bounds - expected).cwiseAbs().maxCoeff(),
              1e-10 * (1.0 + expected.cwiseAbs().maxCoeff()));
  }
  Eigen::MatrixXd wrong(kContactRowCount, nu + 1);
  EXPECT_THROW(ContactRowsOnTorques(c, Eigen::Matrix3d::Identity(), Eigen::MatrixXd::Zero(6, nu),
                                    Eigen::VectorXd::Zero(6), wrong, bounds),
               std::invalid_argument);
}

TEST(ContactConstraintTest, ANegativeSoleWidthAdmitsNoLoadedWrench) {
  // The two width rows add up to 2·Y·fz ≥ 0, which no fz > 0 meets when Y < 0: the
  // controller's test of an inadmissible contact relies on this.
  ContactLimits params;
  params.cop_half_width = -0.01;
  const ContactConstraint c = SoleFrameContactConstraint(params);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    Wrench w;
    w << 50 * unit(rng), 50 * unit(rng), 400 + 300 * unit(rng), 5 * unit(rng), 5 * unit(rng),
        5 * unit(rng);
    const ContactBounds slack = ContactSlack(c, w);
    EXPECT_LT(std::min(slack(kContactPressureLeft), slack(kContactPressureRight)), 0.0) << trial;
  }
}

}  // namespace
}  // namespace stonewalk
