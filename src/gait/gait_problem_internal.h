// Shared by the two halves of GaitProblem: gait_problem.cc (variables, guess, cost,
// evaluation) and gait_constraints.cc (the constraint blocks). Not part of the gait
// library's interface.
#pragma once

#include <Eigen/Core>
#include <limits>

#include "core/robot_state.h"
#include "gait/coordinates.h"

namespace stonewalk::gait::internal {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kWrench = 6;

using Vec = Eigen::VectorXd;
using CMap = Eigen::Map<const Coordinates>;

// The Jacobian and J̇q̇ of the constraints that λ holds at a node with `contacts` λ rows
// (12 in double support, 7 in single support); see gait_constraints.cc.
void ContactKinematics(const RobotState& s, int contacts, int swing_spring_dof,
                       Eigen::MatrixXd* jacobian, Vec* jdot_qdot);

}  // namespace stonewalk::gait::internal
