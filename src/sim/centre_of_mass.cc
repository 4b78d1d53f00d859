#include "sim/centre_of_mass.h"

namespace stonewalk {

CentreOfMass::CentreOfMass(const mjModel* m, int body)
    : model_(m), body_(body), data_(MakeData(m)), jacobian_(3, m->nv) {
  jacobian_.setZero();
}

ComState CentreOfMass::Measure(const double* qpos, const double* qvel, double* height) {
  const mjModel* m = model_;
  mjData* s = data_.get();
  mju_copy(s->qpos, qpos, m->nq);
  mj_kinematics(m, s);
  mj_comPos(m, s);
  mj_jacSubtreeCom(m, s, jacobian_.data(), body_);
  ComState com;
  com.position = Eigen::Map<const Eigen::Vector2d>(s->subtree_com + 3 * body_);
  com.velocity = (jacobian_ * Eigen::Map<const Eigen::VectorXd>(qvel, m->nv)).head<2>();
  *height = s->subtree_com[3 * body_ + 2];
  return com;
}

Eigen::Vector3d CentreOfMass::AngularMomentum(const double* qpos, const double* from,
                                              const double* to, double dt) {
  const mjModel* m = model_;
  mjData* s = data_.get();
  mj_differentiatePos(m, s->qvel, dt, from, to);
  mju_copy(s->qpos, qpos, m->nq);
  mj_kinematics(m, s);
  mj_comPos(m, s);
  mj_comVel(m, s);
  mj_subtreeVel(m, s);
  return Eigen::Map<const Eigen::Vector3d>(s->subtree_angmom + 3 * body_);
}

}  // namespace stonewalk
