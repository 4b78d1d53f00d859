#include "core/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stonewalk {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

double Percentile(std::vector<double> values, double p) {
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
      values.end());
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double position = std::clamp(p, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, values.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return values[below] + fraction * (values[above] - values[below]);
}

double FiniteMin(const std::vector<double>& values) {
  double result = kNaN;
  for (double v : values) {
    if (std::isfinite(v) && !(v >= result)) result = v;
  }
  return result;
}

double FiniteMax(const std::vector<double>& values) {
  double result = kNaN;
  for (double v : values) {
    if (std::isfinite(v) && !(v <= result)) result = v;
  }
  return result;
}

}  // namespace stonewalk
