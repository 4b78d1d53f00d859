// The edge of what still passes: from a value known to pass (the nominal world, no push),
// how far toward a limit a parameter may go and the run still passes. Assumes one edge
// (passing up to it, failing beyond), which a real run need not obey; a bisection finds
// an edge, not necessarily the nearest. Pure: the trial is a callback.
#pragma once

#include <functional>
#include <optional>

namespace stonewalk {

struct EdgeSearch {
  double from = 0.0;        // known to pass (not tried)
  double limit = 1.0;       // the farthest value tried (either side of `from`)
  double resolution = 1.0;  // values tried are from ± n·resolution, and the limit
  double first = 1.0;       // the first value tried (clamped into [from, limit])
};

struct Edge {
  double passed = 0.0;           // the farthest value that passed (`from` when none did)
  std::optional<double> failed;  // the nearest beyond it that failed; none: limit passed
  int trials = 0;                // runs made
};

// Tries `first`; while it passes, doubles the distance from `from` (up to the limit); then
// bisects between the last pass and the first failure until they are one resolution apart.
Edge FindEdge(const EdgeSearch& search, const std::function<bool(double)>& passes);

}  // namespace stonewalk
