#include "suite/envelope_search.h"

#include <algorithm>
#include <cmath>

namespace stonewalk {

Edge FindEdge(const EdgeSearch& search, const std::function<bool(double)>& passes) {
  // Work in whole resolutions n from `from`; n_limit is the limit itself.
  const double span = std::abs(search.limit - search.from);
  const double sign = search.limit >= search.from ? 1.0 : -1.0;
  const long n_limit = std::max(1L, std::lround(std::ceil(span / search.resolution - 1e-9)));
  // On the resolution's grid when `from` is (1 − 54·0.01 is 0.45999999999999996, not 0.46).
  const double steps_from = search.from / search.resolution;
  const bool on_grid = std::abs(steps_from - std::round(steps_from)) < 1e-9;
  const auto value = [&](long n) {
    if (n >= n_limit) return search.limit;
    const double v = search.from + sign * n * search.resolution;
    return on_grid ? std::round(v / search.resolution) * search.resolution : v;
  };
  Edge edge;
  edge.passed = search.from;
  const auto attempt = [&](long n) {
    ++edge.trials;
    return passes(value(n));
  };
  long good = 0;  // passes
  long bad = -1;  // fails (-1: none yet)
  long n = std::clamp(std::lround(std::abs(search.first - search.from) / search.resolution), 1L,
                      n_limit);
  while (bad < 0) {
    if (attempt(n)) {
      good = n;
      if (n == n_limit) break;
      n = std::min(2 * n, n_limit);
    } else {
      bad = n;
    }
  }
  while (bad >= 0 && bad - good > 1) {
    const long mid = good + (bad - good) / 2;
    (attempt(mid) ? good : bad) = mid;
  }
  edge.passed = good == 0 ? search.from : value(good);
  if (bad >= 0) edge.failed = value(bad);
  return edge;
}

}  // namespace stonewalk
