// One thread's view of the robot for the gait optimiser: coordinates (gait/coordinates.h)
// in, the same RobotState the controller reads out (M, H, B, sole frames with their
// Jacobians and J̇q̇), computed by model/mujoco_adapter.h from mj_fwdPosition and
// mj_fwdVelocity. The model it is given must have contacts, joint limits and equality
// constraints disabled (the optimiser imposes contacts as holonomic constraints and
// limits as bounds); LoadGaitModel does that. The last evaluation is cached, so finite
// differences that perturb only q̈, u or λ do not re-run MuJoCo.
#pragma once

#include <string>

#include "core/robot_state.h"
#include "gait/coordinates.h"
#include "model/joint_map.h"
#include "model/model.h"
#include "model/mujoco_adapter.h"

namespace stonewalk::gait {

// Loads the MJCF and disables contact, limit and equality constraints.
ModelPtr LoadGaitModel(const std::string& xml_path);

class RobotEvaluator {
 public:
  explicit RobotEvaluator(const mjModel* model);

  // State at coordinates q with rates qdot (pointers to kCoordinates numbers each).
  const RobotState& Evaluate(const double* q, const double* qdot);

  const JointMap& map() const { return map_; }
  const mjModel* model() const { return model_; }

 private:
  const mjModel* model_;
  JointMap map_;
  DataPtr data_;
  MujocoAdapter adapter_;
  RobotState state_;
  Coordinates cached_q_;
  Coordinates cached_qdot_;
  bool cached_ = false;
};

}  // namespace stonewalk::gait
