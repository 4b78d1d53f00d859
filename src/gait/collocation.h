// Hermite–Simpson direct collocation in separated form (Hereid et al. T-RO 2018, §IV):
// each interval [t_k, t_k+1] of length h has a start, a middle and an end node, each
// carrying q, q̇, q̈. The defects tie them together: the middle node is the cubic
// Hermite interpolant at h/2, and the end node is Simpson's rule applied to q̇ and q̈.
// They vanish exactly on cubic polynomials and are O(h⁴) otherwise.
#pragma once

#include <Eigen/Core>

namespace stonewalk::gait {

using ConstVec = Eigen::Ref<const Eigen::VectorXd>;

// Writes the 4n defects [q_m; q̇_m; q_1; q̇_1 rows] of one interval, n = q0.size().
void HermiteSimpsonDefects(double h, const ConstVec& q0, const ConstVec& v0, const ConstVec& a0,
                           const ConstVec& qm, const ConstVec& vm, const ConstVec& am,
                           const ConstVec& q1, const ConstVec& v1, const ConstVec& a1,
                           Eigen::Ref<Eigen::VectorXd> defects);

// The kink a_m − (a_0 + a_1)/2 of q̈ over one interval (zero when q̈ is linear, as on a
// cubic q). q̈ = (+A, −A/2, +A) at the start, middle and end nodes leaves all four
// defects above unchanged; on a coarse mesh the optimiser uses that mode, torques and
// contact forces zig-zag from node to node, and the motion no longer follows the
// continuous dynamics. The optimiser's cost can penalise the kink.
void AccelerationKink(const ConstVec& a0, const ConstVec& am, const ConstVec& a1,
                      Eigen::Ref<Eigen::VectorXd> kink);

// Quadrature weight of node `index` of a domain with `intervals` intervals of length h
// (2·intervals + 1 nodes, middle nodes odd): Simpson's h/6, 4h/6, h/6 per interval.
double SimpsonWeight(int index, int intervals, double h);

}  // namespace stonewalk::gait
