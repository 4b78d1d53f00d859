#include "gait/impact.h"

#include <Eigen/Dense>

namespace stonewalk::gait {

ImpactResult PlasticImpact(const Eigen::MatrixXd& mass, const Eigen::MatrixXd& jacobian,
                           const Eigen::VectorXd& qvel_minus) {
  const Eigen::Index nv = mass.rows(), nc = jacobian.rows();
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(nv + nc, nv + nc);
  kkt.topLeftCorner(nv, nv) = mass;
  kkt.topRightCorner(nv, nc) = -jacobian.transpose();
  kkt.bottomLeftCorner(nc, nv) = jacobian;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nv + nc);
  rhs.head(nv) = mass * qvel_minus;
  const Eigen::VectorXd solution = kkt.fullPivLu().solve(rhs);
  return {solution.head(nv), solution.tail(nc)};
}

}  // namespace stonewalk::gait
