#include "gait/collocation.h"

namespace stonewalk::gait {

void HermiteSimpsonDefects(double h, const ConstVec& q0, const ConstVec& v0, const ConstVec& a0,
                           const ConstVec& qm, const ConstVec& vm, const ConstVec& am,
                           const ConstVec& q1, const ConstVec& v1, const ConstVec& a1,
                           Eigen::Ref<Eigen::VectorXd> defects) {
  const Eigen::Index n = q0.size();
  defects.segment(0, n) = qm - 0.5 * (q0 + q1) - (h / 8.0) * (v0 - v1);
  defects.segment(n, n) = vm - 0.5 * (v0 + v1) - (h / 8.0) * (a0 - a1);
  defects.segment(2 * n, n) = q1 - q0 - (h / 6.0) * (v0 + 4.0 * vm + v1);
  defects.segment(3 * n, n) = v1 - v0 - (h / 6.0) * (a0 + 4.0 * am + a1);
}

void AccelerationKink(const ConstVec& a0, const ConstVec& am, const ConstVec& a1,
                      Eigen::Ref<Eigen::VectorXd> kink) {
  kink = am - 0.5 * (a0 + a1);
}

double SimpsonWeight(int index, int intervals, double h) {
  if (index % 2 == 1) return 4.0 * h / 6.0;
  if (index == 0 || index == 2 * intervals) return h / 6.0;
  return 2.0 * h / 6.0;
}

}  // namespace stonewalk::gait
