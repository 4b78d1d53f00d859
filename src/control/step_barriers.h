// The four step barriers of section V as pure geometry of the swing foot relative to
// the stance foot. Coordinates (lf, wf, hf) — "swing coordinates" — are taken in the
// stance foot's frame: lf forward along the stance foot's heading, wf lateral and
// positive towards the swing foot's own side (+y for a left swing foot, −y for a
// right one, so a normal step has wf ≈ +step width for either foot), hf up; the
// stance sole centre is the origin. The barriers (h ≥ 0 = safe):
//   h1 = R1 − |(lf, hf) − O1|, O1 = (−l1, 0), R1 = l1 + lmax          (eq. (31))
//   h2 = |(lf, hf) − O2| − R2, O2 = (lmin/2, −d2), R2 = √(d2² + (lmin/2)²)  (eq. (31))
//   h3 = R3 − |(lf, wf) − O3|                                         (eq. (36))
//   h4 = |(lf, wf) − O4| − R4                                         (eq. (36))
// h1, h2 force lmin ≤ lf ≤ lmax when hf = 0 (eq. (30)); given that, h3 forces
// wf ≤ wmax and h4 forces wf ≥ wmin at touchdown.
// O3: the circle through the lift-off point pushed out by a margin, A = (l0, w0 + m),
// and the window corner K = (lmin, wmax), with its centre on the −wf side. Inside it
// and for lf ≥ lmin the disk lies below wf = wmax as long as the centre is not ahead
// of lmin; when the foot must widen (w0 + m < wmax) the radius is capped at the one of
// eq. (35) with l3 = lmin − l0, the circle tangent to wmax at K. Unlike eq. (35)
// alone this also exists when the step narrows (w0 ≥ wmax), where no circle tangent
// to wf = wmax can contain the lift-off point.
// O4: the disk to stay out of, whose upper arc crosses wf = wmin a little before
// lmin and after lmax, so over [lmin, lmax] its arc lies above wmin. Eq. (35)'s
// analogue (tangent to wmin through the lift-off point) does not exist when the step
// widens past w0, hence this form. Its radius is width_min_radius unless the lift-off
// point would then be less than start_margin outside it (a short step that widens a
// lot); then it is the largest radius that leaves that margin. h4 ≥ 0 implies
// wf ≥ wmin for touchdown points above the disk's bottom, 2·√(R4² − span²) below wmin.
#pragma once

#include <Eigen/Core>
#include <array>

#include "control/cbf.h"

namespace stonewalk {

// Eq. (37): the touchdown window of the swing sole centre, in swing coordinates.
struct StepWindow {
  double length_min = 0.341;  // lmin, m
  double length_max = 0.391;  // lmax, m
  double width_min = 0.208;   // wmin, m
  double width_max = 0.258;   // wmax, m
};

// Swing sole centre at lift-off, in swing coordinates (usually minus the previous
// step's length, and the previous step's width).
struct SwingStart {
  double length = -0.366;  // l0, m
  double width = 0.233;    // w0, m
};

struct StepBarrierParams {
  // l1: distance of O1's centre behind the stance foot, m (eq. (29)). Larger makes
  // O1's arc over the window more vertical, i.e. less restrictive on foot height.
  double length_circle_offset = 1.0;
  // d2: depth of O2's centre below the ground, m (eq. (29)). Larger gives a lower dome
  // (top at R2 − d2 ≈ 4.5 cm for the nominal lmin) that the foot must clear.
  double length_dome_depth = 0.3;
  // Radius of O3 before the cap of eq. (35), m. Large makes wmax nearly a straight
  // wall; small lets the foot swing wider mid-step.
  double width_max_radius = 3.0;
  // Largest R4, m. Large makes wmin nearly a straight wall; the constructor shrinks it
  // when the lift-off point would otherwise not be start_margin outside O4.
  double width_min_radius = 1.0;
  // How far before lmin and after lmax O4's arc crosses wf = wmin, m.
  double width_min_overhang = 0.02;
  // m: O3 passes this far outside the lift-off point and O4 this far from it, so
  // h3, h4 > 0 at lift-off.
  double start_margin = 0.01;
};

// A circle in one coordinate plane of the swing coordinates.
struct BarrierCircle {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.0;
};

// h with its gradient and Hessian with respect to (lf, wf, hf).
struct BarrierValue {
  double value = 0.0;
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
};

using StepBarrierValues = std::array<BarrierValue, 4>;  // h1..h4

class StepBarriers {
 public:
  // Builds O1..O4 for one step. Throws std::invalid_argument when the window is empty
  // or not ahead of the lift-off point, a parameter is non-positive, or the lift-off
  // point is so close to the window that no O4 leaves it start_margin outside.
  StepBarriers(const StepWindow& window, const SwingStart& start,
               const StepBarrierParams& params = StepBarrierParams());

  // h1..h4 at swing coordinates (lf, wf, hf); no heap allocation.
  StepBarrierValues Evaluate(const Eigen::Vector3d& swing) const;

  // O1, O2 live in the (lf, hf) plane, O3, O4 in the (lf, wf) plane.
  const BarrierCircle& circle(int index) const { return circles_[index]; }
  const StepWindow& window() const { return window_; }

 private:
  StepWindow window_;
  std::array<BarrierCircle, 4> circles_;
};

// Matrix (a rotation, mirrored in y for a right swing foot) taking world displacements
// (swing − stance) to swing coordinates, for a stance foot with heading `stance_yaw`
// (rad about z). The stance foot is fixed, so it maps velocities and accelerations too.
Eigen::Matrix3d SwingCoordinateMatrix(double stance_yaw, bool swing_is_left);

// The ECBF input for h(p(q)) with p the swing coordinates: ḣ = ∇h·ṗ and
// ḧ = ∇h·p̈ + ṗᵀ∇²h ṗ, where p̈ = p_ddot_drift + p_ddot_input·u.
EcbfInput PositionBarrierInput(const BarrierValue& h, const Eigen::Vector3d& p_dot,
                               const Eigen::Vector3d& p_ddot_drift,
                               const Eigen::Ref<const Eigen::MatrixXd>& p_ddot_input);

}  // namespace stonewalk
