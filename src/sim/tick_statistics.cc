#include "sim/tick_statistics.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/statistics.h"

namespace stonewalk {
namespace {

// Median and 99th percentile of a sample; zeros when empty.
std::pair<double, double> MedianP99(const std::vector<double>& v) {
  if (v.empty()) return {0.0, 0.0};
  return {Percentile(v, 0.5), Percentile(v, 0.99)};
}

double MaxOrZero(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

}  // namespace

void TickStatistics::AddTickTime(double tick_us, long allocations) {
  tick_times_.push_back(tick_us);
  tick_allocations_ += allocations;
}

void TickStatistics::Add(const mjModel* m, const mjData* d, const StepContext& context,
                         const TickRecord& record, double control_period, double walked_x) {
  ++ticks_;
  const std::string qp_status = record.qp_status;
  if (qp_status == "ok") qp_times_.push_back(record.qp_us);
  if (qp_status != "ok" && qp_status != "none") ++qp_failures_;
  torque_clamped_ticks_ += record.torque_excess > 1e-6;
  max_torque_excess_ = std::max(max_torque_excess_, record.torque_excess);
  for (size_t i = 0; i < 4; ++i) {
    if (std::isfinite(record.h[i])) h_min_[i] = std::min(h_min_[i], record.h[i]);
  }
  if (!context.course_done) {
    torque_norm_sum_ += record.ctrl.norm();
    for (int i = 0; i < m->nu; ++i) {
      const int joint = m->actuator_trnid[2 * i];
      motor_work_ += std::abs(record.ctrl[i] * d->qvel[m->jnt_dofadr[joint]]) * control_period;
    }
    ++effort_ticks_;
    walked_x_ = walked_x;
  }
  if (context.domain == Domain::kSingleSupport) {
    ++single_support_ticks_;
    barrier_active_ticks_ += record.barriers_active > 0;
  }
  // δγ leaves 0 only when γd cannot be kept (eq. (24)); below 1e-9 is round-off.
  delta_gamma_ticks_ += std::isfinite(record.delta_gamma) && std::abs(record.delta_gamma) > 1e-9;
}

nlohmann::json TickStatistics::QpJson() const {
  const auto [median, p99] = MedianP99(qp_times_);
  return {{"solves", qp_times_.size()},
          {"torque_clamped_ticks", torque_clamped_ticks_},
          {"max_torque_excess_nm", max_torque_excess_},
          {"median_us", median},
          {"p99_us", p99},
          {"max_us", MaxOrZero(qp_times_)}};
}

nlohmann::json TickStatistics::ControlTickJson(bool allocations_counted) const {
  const auto [median, p99] = MedianP99(tick_times_);
  const auto over_1ms =
      std::count_if(tick_times_.begin(), tick_times_.end(), [](double us) { return us > 1000.0; });
  return {
      {"median_us", median},
      {"p99_us", p99},
      {"max_us", MaxOrZero(tick_times_)},
      {"over_1ms", over_1ms},
      {"allocations_per_tick", allocations_counted && ticks_ > 0
                                   ? nlohmann::json(static_cast<double>(tick_allocations_) / ticks_)
                                   : nlohmann::json(nullptr)}};
}

nlohmann::json TickStatistics::EffortJson(double weight) const {
  // Cost of transport: motor work over weight times distance (the pelvis's forward travel).
  return {{"mean_torque_norm", effort_ticks_ > 0 ? torque_norm_sum_ / effort_ticks_ : 0.0},
          {"motor_work_j", motor_work_},
          {"distance_m", walked_x_},
          {"cost_of_transport", walked_x_ > 0.05 ? motor_work_ / (weight * walked_x_) : 0.0}};
}

nlohmann::json TickStatistics::BarrierActivityJson() const {
  const double active_fraction =
      single_support_ticks_ > 0 ? static_cast<double>(barrier_active_ticks_) / single_support_ticks_
                                : 0.0;
  return {{"single_support_ticks", single_support_ticks_},
          {"active_ticks", barrier_active_ticks_},
          {"active_fraction", active_fraction},
          {"delta_gamma_nonzero_ticks", delta_gamma_ticks_}};
}

}  // namespace stonewalk
