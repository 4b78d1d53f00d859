// Tracks the hybrid domain from measured contact (docs/method.md §8): double support ends
// when the trailing sole's normal force stays below a lift-off threshold for a short
// debounce (the paper's ds→ss guard), single support ends when the swing sole's
// force crosses a touchdown threshold (ss→ds, followed by stance relabelling).
#pragma once

#include "sim/contact_monitor.h"
#include "sim/walk_types.h"

namespace stonewalk {

struct HybridTrackerSettings {
  double liftoff_force = 5.0;     // trailing sole force below which it has left [N]
  double touchdown_force = 20.0;  // swing sole force above which it has landed [N]
  double debounce = 0.004;        // the lift-off must hold this long [s]
  double min_swing_time = 0.08;   // ignore touchdowns earlier than this after lift-off [s]
};

enum class HybridEvent { kNone, kLiftoff, kTouchdown };

class HybridTracker {
 public:
  // Starts in double support with `first_stance` as the stance foot.
  HybridTracker(Foot first_stance, const HybridTrackerSettings& settings);

  HybridEvent Update(double t, const ContactSummary& contacts);

  Domain domain() const { return domain_; }
  Foot stance() const { return stance_; }
  Foot swing() const { return Other(stance_); }
  double domain_start_time() const { return domain_start_; }

 private:
  HybridTrackerSettings settings_;
  Domain domain_ = Domain::kDoubleSupport;
  Foot stance_;
  double domain_start_ = 0.0;
  double below_since_ = -1.0;  // time the trailing force first dropped below lift-off
};

}  // namespace stonewalk
