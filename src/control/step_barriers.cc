#include "control/step_barriers.h"

#include <cmath>
#include <stdexcept>

namespace stonewalk {
namespace {

constexpr int kLength = 0;
constexpr int kWidth = 1;
constexpr int kHeight = 2;

// sign·|p_plane − centre| + offset, with p_plane = (p[first], p[second]).
BarrierValue SignedCircleDistance(const Eigen::Vector3d& p, int first, int second,
                                  const BarrierCircle& circle, double sign, double offset) {
  const Eigen::Vector2d d(p[first] - circle.center.x(), p[second] - circle.center.y());
  const double r = d.norm();
  BarrierValue out;
  out.value = sign * r + offset;
  if (r == 0.0) return out;
  const Eigen::Vector2d unit = d / r;
  const Eigen::Matrix2d hessian = (Eigen::Matrix2d::Identity() - unit * unit.transpose()) / r;
  const int index[2] = {first, second};
  for (int i = 0; i < 2; ++i) {
    out.gradient[index[i]] = sign * unit[i];
    for (int j = 0; j < 2; ++j) out.hessian(index[i], index[j]) = sign * hessian(i, j);
  }
  return out;
}

// O3 (see the header): circle through A and K, centre on the −wf side.
BarrierCircle WidthMaxCircle(const StepWindow& window, const SwingStart& start,
                             const StepBarrierParams& params) {
  const Eigen::Vector2d a(start.length, start.width + params.start_margin);
  const Eigen::Vector2d k(window.length_min, window.width_max);
  const double rise = k.y() - a.y();
  if (rise > 0.0) {
    // Eq. (35) with l3 = lmin − l0: the circle through A tangent to wf = wmax at K.
    const double run = k.x() - a.x();
    const double tangent_radius = (run * run + rise * rise) / (2.0 * rise);
    if (params.width_max_radius >= tangent_radius) {
      return {Eigen::Vector2d(k.x(), k.y() - tangent_radius), tangent_radius};
    }
  }
  const Eigen::Vector2d chord = k - a;
  const double half = 0.5 * chord.norm();
  const double radius = std::max(params.width_max_radius, half);
  const Eigen::Vector2d towards_stance = Eigen::Vector2d(chord.y(), -chord.x()) / chord.norm();
  const Eigen::Vector2d center =
      0.5 * (a + k) + std::sqrt(radius * radius - half * half) * towards_stance;
  if (center.y() >= window.width_max) {
    throw std::invalid_argument("StepBarriers: width_max_radius too small for this step");
  }
  return {center, radius};
}

// O4 (see the header): centre below the window's middle, arc through
// (lmin − overhang, wmin) and (lmax + overhang, wmin). The radius is width_min_radius,
// or the largest smaller one that leaves the lift-off point start_margin outside the
// disk (the distance minus the radius shrinks as the radius grows; bisection).
BarrierCircle WidthMinCircle(const StepWindow& window, const SwingStart& start,
                             const StepBarrierParams& params) {
  const double half_span =
      0.5 * (window.length_max - window.length_min) + params.width_min_overhang;
  if (params.width_min_radius <= half_span) {
    throw std::invalid_argument("StepBarriers: width_min_radius smaller than the window");
  }
  const double middle = 0.5 * (window.length_min + window.length_max);
  const Eigen::Vector2d lift_off(start.length, start.width);
  const auto circle = [&](double radius) {
    const double depth = std::sqrt(radius * radius - half_span * half_span);
    return BarrierCircle{Eigen::Vector2d(middle, window.width_min - depth), radius};
  };
  const auto clearance = [&](double radius) {
    const BarrierCircle c = circle(radius);
    return (lift_off - c.center).norm() - radius - params.start_margin;
  };
  if (clearance(params.width_min_radius) >= 0.0) return circle(params.width_min_radius);
  double low = half_span;
  double high = params.width_min_radius;
  if (clearance(low) < 0.0) {
    throw std::invalid_argument("StepBarriers: lift-off point inside the width window");
  }
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (low + high);
    (clearance(mid) >= 0.0 ? low : high) = mid;
  }
  return circle(low);
}

}  // namespace

StepBarriers::StepBarriers(const StepWindow& window, const SwingStart& start,
                           const StepBarrierParams& params)
    : window_(window) {
  if (!(window.length_min > 0.0 && window.length_max > window.length_min &&
        window.width_max > window.width_min)) {
    throw std::invalid_argument("StepBarriers: empty or backward step window");
  }
  if (!(start.length < window.length_min)) {
    throw std::invalid_argument("StepBarriers: lift-off point not behind the window");
  }
  if (!(params.length_circle_offset > 0.0 && params.length_dome_depth > 0.0 &&
        params.width_max_radius > 0.0 && params.width_min_radius > 0.0 &&
        params.width_min_overhang >= 0.0 && params.start_margin >= 0.0)) {
    throw std::invalid_argument("StepBarriers: parameters must be positive");
  }
  const double l1 = params.length_circle_offset;
  const double d2 = params.length_dome_depth;
  const double half_lmin = 0.5 * window.length_min;
  circles_[0] = {Eigen::Vector2d(-l1, 0.0), l1 + window.length_max};           // eq. (29)
  circles_[1] = {Eigen::Vector2d(half_lmin, -d2), std::hypot(d2, half_lmin)};  // eq. (29)
  circles_[2] = WidthMaxCircle(window, start, params);                         // eq. (35)
  circles_[3] = WidthMinCircle(window, start, params);
}

StepBarrierValues StepBarriers::Evaluate(const Eigen::Vector3d& swing) const {
  return {SignedCircleDistance(swing, kLength, kHeight, circles_[0], -1.0, circles_[0].radius),
          SignedCircleDistance(swing, kLength, kHeight, circles_[1], 1.0, -circles_[1].radius),
          SignedCircleDistance(swing, kLength, kWidth, circles_[2], -1.0, circles_[2].radius),
          SignedCircleDistance(swing, kLength, kWidth, circles_[3], 1.0, -circles_[3].radius)};
}

Eigen::Matrix3d SwingCoordinateMatrix(double stance_yaw, bool swing_is_left) {
  const double c = std::cos(stance_yaw);
  const double s = std::sin(stance_yaw);
  const double side = swing_is_left ? 1.0 : -1.0;
  Eigen::Matrix3d matrix;
  matrix << c, s, 0.0,           //
      -side * s, side * c, 0.0,  //
      0.0, 0.0, 1.0;
  return matrix;
}

EcbfInput PositionBarrierInput(const BarrierValue& h, const Eigen::Vector3d& p_dot,
                               const Eigen::Vector3d& p_ddot_drift,
                               const Eigen::Ref<const Eigen::MatrixXd>& p_ddot_input) {
  if (p_ddot_input.rows() != 3) {
    throw std::invalid_argument("PositionBarrierInput: p_ddot_input must have 3 rows");
  }
  EcbfInput input;
  input.h = h.value;
  input.h_dot = h.gradient.dot(p_dot);
  input.h_ddot_drift = h.gradient.dot(p_ddot_drift) + p_dot.dot(h.hessian * p_dot);
  input.h_ddot_input = h.gradient.transpose() * p_ddot_input;
  return input;
}

}  // namespace stonewalk
