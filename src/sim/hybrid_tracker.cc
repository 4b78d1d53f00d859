#include "sim/hybrid_tracker.h"

namespace stonewalk {

HybridTracker::HybridTracker(Foot first_stance, const HybridTrackerSettings& settings)
    : settings_(settings), stance_(first_stance) {}

HybridEvent HybridTracker::Update(double t, const ContactSummary& contacts) {
  const double swing_force = contacts.feet[static_cast<size_t>(swing())].normal_force;
  if (domain_ == Domain::kDoubleSupport) {
    if (swing_force >= settings_.liftoff_force) {
      below_since_ = -1.0;
      return HybridEvent::kNone;
    }
    if (below_since_ < 0) below_since_ = t;
    if (t - below_since_ + 1e-12 < settings_.debounce) return HybridEvent::kNone;
    domain_ = Domain::kSingleSupport;
    domain_start_ = t;
    below_since_ = -1.0;
    return HybridEvent::kLiftoff;
  }
  if (t - domain_start_ < settings_.min_swing_time || swing_force < settings_.touchdown_force) {
    return HybridEvent::kNone;
  }
  // Touchdown: the swing foot becomes the stance foot of the next step.
  domain_ = Domain::kDoubleSupport;
  domain_start_ = t;
  stance_ = swing();
  return HybridEvent::kTouchdown;
}

}  // namespace stonewalk
