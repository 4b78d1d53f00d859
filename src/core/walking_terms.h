// The words every layer shares: which foot, which hybrid domain, which reference the
// walking controller tracks, and π. One enum per concept, defined here only.
#pragma once

namespace stonewalk {

constexpr double kPi = 3.14159265358979323846;

// A leg or its sole. The values index per-foot arrays.
enum class Foot { kLeft = 0, kRight = 1 };
constexpr Foot Other(Foot f) { return f == Foot::kLeft ? Foot::kRight : Foot::kLeft; }
// As written in files: "left" or "right".
constexpr const char* ToString(Foot f) { return f == Foot::kLeft ? "left" : "right"; }

// Double support (both soles on the ground) or single support (paper §II-B).
enum class Domain { kDoubleSupport = 0, kSingleSupport = 1 };
// As written in trace.csv: "ds" or "ss".
constexpr const char* ToString(Domain d) { return d == Domain::kDoubleSupport ? "ds" : "ss"; }

// Where the walking controller's outputs' references come from: the pendulum planner,
// one optimised HZD gait, or the gait library interpolated per step.
enum class ReferenceKind { kPlanned, kGait, kLibrary };
// As written in scenarios and run.json: "planned", "gait" or "library".
constexpr const char* ToString(ReferenceKind r) {
  return r == ReferenceKind::kLibrary ? "library" : r == ReferenceKind::kGait ? "gait" : "planned";
}

}  // namespace stonewalk
