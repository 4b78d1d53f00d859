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
  // MuJoCo azimuth, degrees: the camera looks along (cos az, sin az); 120 puts it in
  // front of the robot (+x) and to its right (-y).
  double azimuth_deg = 120.0;
  // Elevation, degrees (negative looks down).
  double elevation_deg = -15.0;
  // Distance from the filtered pelvis, metres.
  double distance = 3.5;
  // Offset of the look-at point from the pelvis, metres (world frame).
  Vec3 target_offset = {0.0, 0.0, -0.1};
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

// A free camera looking along +y at the centre of the box [min, max] from a distance
// at which the box fits in an image of the given aspect (width / height) under a
// vertical field of view fovy_deg, with `margin` (fraction) to spare.
mjvCamera SideCamera(const Vec3& box_min, const Vec3& box_max, double aspect, double fovy_deg,
                     double margin = 0.05);

}  // namespace stonewalk
