// A joint-space PD controller that holds the `stand` keyframe's joint angles. It is
// the baseline that keeps the pipeline real before and beside the CLF-QP walker:
// standing tests (spring deflection, balance) and plumbing runs use it.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "sim/controller.h"

namespace stonewalk {

struct JointHoldSettings {
  double stiffness = 3000.0;  // PD gain on joint angle [N·m/rad]
  double damping = 60.0;      // PD gain on joint velocity [N·m·s/rad]
};

class JointHoldController : public Controller {
 public:
  // Holds the joint angles of keyframe `keyframe` (throws if it does not exist).
  JointHoldController(const mjModel* m, const char* keyframe, const JointHoldSettings& settings);
  std::string name() const override { return "joint_hold"; }
  void Tick(const mjData* d, const StepContext& context, TickRecord& record) override;

 private:
  const mjModel* m_;
  JointHoldSettings settings_;
  std::vector<int> qpos_adr_, dof_adr_;
  std::vector<double> reference_, limit_;
};

}  // namespace stonewalk
