// Cameras for the run videos and strips. ChaseCamera follows the pelvis through a
// critically damped second-order low-pass filter (no overshoot, so the view never
// swings past the robot), looking from a fixed azimuth at the side-front of the walking
// direction (+x). SideCamera frames a whole course from the side (looking along +y)
// for the snapshot strip. Both produce MuJoCo free cameras (mjvCamera).
#pragma once

#include <mujoco/mujoco.h>

#include <array>

namespace stonewalk {

using Vec3 = std::array<double, 3>;

struct ChaseCameraSettings {
  // Natural frequency of the critically damped filter, rad/s (settling ~ 4/omega).
  double omega = 3.0;
  // MuJoCo azimuth, degrees: the camera looks along (cos az, sin az); 80 puts it on
  // the robot's right (-y), a little behind, so the stones ahead (+x) stay in view.
  double azimuth_deg = 80.0;
  // Elevation, degrees (negative looks down, onto the stone tops and their windows).
  double elevation_deg = -16.0;
  // Distance from the look-at point, metres.
  double distance = 4.2;
  // Offset of the look-at point from the filtered pelvis, metres (world frame): ahead
  // and below, so the frame holds the whole robot and the next stones.
  Vec3 target_offset = {0.5, 0.0, -0.2};
};

class ChaseCamera {
 public:
  explicit ChaseCamera(const ChaseCameraSettings& settings = {});

  // Puts the filter at rest on `pelvis`.
  void Reset(const Vec3& pelvis);
  // Advances the filter by dt toward `pelvis` (held constant over dt; exact solution
  // of x'' = omega^2 (pelvis - x) - 2 omega x', so any dt is stable).
  void Update(const Vec3& pelvis, double dt);

  const Vec3& position() const { return position_; }
  const Vec3& velocity() const { return velocity_; }
  // The free camera looking at the filtered position.
  mjvCamera camera() const;

 private:
  ChaseCameraSettings settings_;
  Vec3 position_ = {0.0, 0.0, 0.0};
  Vec3 velocity_ = {0.0, 0.0, 0.0};
};

// A free camera looking along +y (tilted down by -elevation_deg) at the centre of the
// box [min, max] from a distance at which the box fits in an image of the given
// aspect (width / height) under a vertical field of view fovy_deg, with `margin`
// (fraction) to spare.
mjvCamera SideCamera(const Vec3& box_min, const Vec3& box_max, double aspect, double fovy_deg,
                     double elevation_deg = 0.0, double margin = 0.05);

}  // namespace stonewalk
