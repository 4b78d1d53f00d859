// The virtual-constraint outputs the gait is designed on (docs/method.md §2, Hereid et al.
// T-RO 2018): y1 = linearised hip velocity δṗ_hip (relative degree 1) and the relative
// degree 2 outputs y2 of each domain, 9 in double support and 14 in single support,
// written for a step with `stance` as the stance leg (the front foot in double support,
// the one that stays down in single support). The swing-foot orientation outputs are
// differences of sole points (inner − outer and toe − heel heights, toe − heel lateral
// position), whose desired values are 0 so the swing sole stays flat and parallel.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <string>

#include "control/virtual_constraints.h"
#include "core/robot_state.h"
#include "core/walking_terms.h"
#include "gait/coordinates.h"

namespace stonewalk::gait {

constexpr int kDoubleSupportOutputs = 9;
constexpr int kSingleSupportOutputs = 14;
// Outputs 11, 12, 13 of single support: the swing sole's roll, pitch and yaw.
constexpr int kFirstSwingFootOutput = 11;

// Output names in order, e.g. "stance_knee_pitch".
const char* OutputName(int index);

// Segment lengths of δp_hip = La θsa + (La+Lc) θsk + (La+Lc+Lt) θsh and the sole size.
struct LegGeometry {
  double ankle = 0.0;  // La: ankle axis to sole (spring unloaded) [m]
  double calf = 0.0;   // Lc: knee to ankle [m]
  double thigh = 0.0;  // Lt: hip to knee [m]
  double foot_half_length = 0.0;
  double foot_half_width = 0.0;
};

// Reads the lengths from the left leg's body offsets and the left_foot box.
LegGeometry ReadLegGeometry(const mjModel* model);

// δp_hip(q) (docs/method.md §2); positive when the hip is ahead of the stance foot.
double HipPosition(const LegGeometry& leg, Foot stance, const Coordinates& q);
// δṗ_hip, the relative degree 1 output y1 before subtracting vd.
double HipVelocity(const LegGeometry& leg, Foot stance, const Coordinates& qdot);

// Actual outputs y2^a and their time derivatives (size OutputCount(domain)). `state`
// must be evaluated at (q, qdot); only the swing sole frame is read from it.
void ActualOutputs(Domain domain, Foot stance, const LegGeometry& leg, const Coordinates& q,
                   const Coordinates& qdot, const RobotState& state, Eigen::VectorXd* y,
                   Eigen::VectorXd* ydot);

}  // namespace stonewalk::gait
