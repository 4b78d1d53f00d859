// Value types shared by the run loop, the controllers and the trace: which foot is
// which, the hybrid domain, the per-step context a controller receives, and the
// per-tick record that becomes one row of trace.csv.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>

#include "core/walking_terms.h"

namespace stonewalk {

// What a controller knows about the step in progress.
struct StepContext {
  int step = 0;  // index of the step (and of its target stone)
  Domain domain = Domain::kDoubleSupport;
  Foot stance = Foot::kRight;         // the foot that stays on the ground
  double domain_start_time = 0.0;     // when the current domain began [s]
  Eigen::Vector2d target{0, 0};       // where the swing sole centre should land [m]
  bool has_next_target = false;       // a stone follows the target's
  Eigen::Vector2d next_target{0, 0};  // its target point, when has_next_target [m]
  double tolerance = 0.025;           // half-size of the foothold window [m]
  Eigen::Vector2d stance_sole{0, 0};  // stance sole centre at its touchdown [m]
  double walk_speed = 0.6;            // vd [m/s]
  bool course_done = false;           // every stone has been stepped on
};

constexpr double kNotApplicable = std::numeric_limits<double>::quiet_NaN();

// One control tick: the command and the diagnostics written to trace.csv.
struct TickRecord {
  Eigen::Matrix<double, 15, 1> ctrl = Eigen::Matrix<double, 15, 1>::Zero();
  double tau = kNotApplicable;  // phase variable τ(q)
  std::array<double, 4> h{kNotApplicable, kNotApplicable, kNotApplicable, kNotApplicable};
  std::array<double, 4> B{kNotApplicable, kNotApplicable, kNotApplicable, kNotApplicable};
  double V = kNotApplicable;            // RES-CLF value, eq. (7)
  double delta = kNotApplicable;        // CLF relaxation δ, eq. (9)
  double delta_gamma = kNotApplicable;  // δγ of the time-varying γ, eq. (24)
  int barriers_active = 0;              // ECBF rows holding with equality in the QP
  double torque_excess = 0.0;      // the command's excess over its limit before the clamp [N·m]
  const char* qp_status = "none";  // ok, infeasible, max_iter, fallback, none
  double qp_us = 0.0;              // QP solve time [µs]
  double tick_us = 0.0;            // whole controller tick, set by the run loop [µs]
};

}  // namespace stonewalk
