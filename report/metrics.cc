#include "report/metrics.h"

#include <cmath>
#include <limits>

#include "core/statistics.h"

namespace stonewalk {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Max and mean of |value| over finite values; NaN when there are none.
std::pair<double, double> AbsMaxMean(const std::vector<double>& values) {
  double max = kNaN;
  double sum = 0;
  int count = 0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    max = count == 0 ? std::abs(v) : std::max(max, std::abs(v));
    sum += std::abs(v);
    ++count;
  }
  return {max, count == 0 ? kNaN : sum / count};
}

}  // namespace

bool RunMetrics::barriers_computed() const {
  for (double h : barrier_min) {
    if (std::isfinite(h)) return true;
  }
  return false;
}

bool RunMetrics::barriers_satisfied() const {
  for (double h : barrier_min) {
    if (!(h >= 0)) return false;
  }
  return true;
}

RunMetrics ComputeMetrics(const RunData& run) {
  const FigureData& figures = run.figures;
  RunMetrics m;
  m.scenario = run.info.scenario;
  m.status = run.info.status;
  m.seed = run.info.seed;
  m.planned_steps = run.info.planned_steps;
  m.steps = static_cast<int>(run.steps.size());

  int within = 0;
  std::vector<double> target_lengths;
  std::vector<double> target_widths;
  for (const auto& step : run.steps) {
    m.missed_stones += step.on_stone ? 0 : 1;
    within += step.within_tolerance ? 1 : 0;
    target_lengths.push_back(step.target_length);
    target_widths.push_back(step.target_width);
  }
  m.falls = m.status == "fell" ? 1 : 0;  // a fall ends the run
  m.failure_reason = run.info.failure_reason;
  std::tie(m.length_error_max, m.length_error_mean) = AbsMaxMean(figures.length_error);
  std::tie(m.width_error_max, m.width_error_mean) = AbsMaxMean(figures.width_error);
  m.within_tolerance_fraction = m.steps == 0 ? kNaN : static_cast<double>(within) / m.steps;
  m.target_length_min = FiniteMin(target_lengths);
  m.target_length_max = FiniteMax(target_lengths);
  m.target_width_min = FiniteMin(target_widths);
  m.target_width_max = FiniteMax(target_widths);

  for (int i = 0; i < 4; ++i) m.barrier_min[i] = FiniteMin(figures.barrier[i]);

  m.ticks = static_cast<int>(run.qp_status.size());
  for (const auto& status : run.qp_status) {
    ++m.qp_status_counts[status];
    m.qp_failures += status == "ok" || status == "none" ? 0 : 1;
  }
  m.qp_solves = static_cast<int>(figures.qp_solve_us.size());
  m.qp_us_median = Percentile(figures.qp_solve_us, 0.5);
  m.qp_us_p99 = Percentile(figures.qp_solve_us, 0.99);
  m.qp_us_max = FiniteMax(figures.qp_solve_us);
  m.wall_times_s = run.info.wall_times_s;
  return m;
}

}  // namespace stonewalk
