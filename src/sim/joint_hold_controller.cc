#include "sim/joint_hold_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stonewalk {

JointHoldController::JointHoldController(const mjModel* m, const char* keyframe,
                                         const JointHoldSettings& settings)
    : m_(m), settings_(settings) {
  const int key = mj_name2id(m, mjOBJ_KEY, keyframe);
  if (key < 0) throw std::runtime_error(std::string("model has no keyframe ") + keyframe);
  for (int a = 0; a < m->nu; ++a) {
    const int joint = m->actuator_trnid[2 * a];
    qpos_adr_.push_back(m->jnt_qposadr[joint]);
    dof_adr_.push_back(m->jnt_dofadr[joint]);
    reference_.push_back(m->key_qpos[key * m->nq + m->jnt_qposadr[joint]]);
    limit_.push_back(m->actuator_ctrlrange[2 * a + 1]);
  }
}

void JointHoldController::Tick(const mjData* d, const StepContext&, TickRecord& record) {
  for (size_t a = 0; a < qpos_adr_.size(); ++a) {
    const double error = reference_[a] - d->qpos[qpos_adr_[a]];
    double u = settings_.stiffness * error - settings_.damping * d->qvel[dof_adr_[a]];
    if (!std::isfinite(u)) u = 0.0;
    record.ctrl[static_cast<Eigen::Index>(a)] = std::clamp(u, -limit_[a], limit_[a]);
  }
  record.qp_status = "none";
}

}  // namespace stonewalk
