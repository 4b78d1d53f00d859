// What run.json reports of a run's control ticks: QP solves and failures, torque clamps,
// barrier minima and activity, the controller's tick time and allocations, and the effort
// while walking (for the cost of transport).
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

#include "sim/walk_types.h"

namespace stonewalk {

class TickStatistics {
 public:
  // The controller's tick took `tick_us` and made `allocations` heap allocations.
  void AddTickTime(double tick_us, long allocations);
  // A tick's record, after its torque was sent. The effort counts until the last touchdown
  // (context.course_done); `walked_x` is the pelvis's forward travel so far [m].
  void Add(const mjModel* m, const mjData* d, const StepContext& context, const TickRecord& record,
           double control_period, double walked_x);

  int ticks() const { return ticks_; }
  int qp_failures() const { return qp_failures_; }
  const std::array<double, 4>& barrier_min() const { return h_min_; }  // +inf: never active

  // run.json "qp" (all but "failures", which the run_files fields hold).
  nlohmann::json QpJson() const;
  // run.json "control_tick"; allocations_per_tick only when `allocations_counted`.
  nlohmann::json ControlTickJson(bool allocations_counted) const;
  // run.json "effort"; `weight` [N] for the cost of transport.
  nlohmann::json EffortJson(double weight) const;
  // run.json "barrier_activity".
  nlohmann::json BarrierActivityJson() const;

 private:
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();

  std::vector<double> qp_times_;    // the solves' [µs]
  std::vector<double> tick_times_;  // the controller's Tick, wall [µs]
  long tick_allocations_ = 0;
  int qp_failures_ = 0, ticks_ = 0;
  // Ticks whose QP solution lay outside the torque limits before the clamp (more than
  // round-off), and the largest excess [N·m].
  int torque_clamped_ticks_ = 0;
  double max_torque_excess_ = 0.0;
  // Single-support ticks, those with an ECBF row active, and ticks with δγ ≠ 0.
  int single_support_ticks_ = 0, barrier_active_ticks_ = 0, delta_gamma_ticks_ = 0;
  // Effort while walking (start to the last touchdown): Σ‖u‖ over ticks and the
  // mechanical work ∫ Σ|u_i q̇_i| dt of the motors (gear 1), for the cost of transport.
  double torque_norm_sum_ = 0.0, motor_work_ = 0.0;
  int effort_ticks_ = 0;
  double walked_x_ = 0.0;
  std::array<double, 4> h_min_{kInfinity, kInfinity, kInfinity, kInfinity};
};

}  // namespace stonewalk
