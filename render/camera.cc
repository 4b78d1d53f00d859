#include "render/camera.h"

#include <algorithm>
#include <cmath>

#include "core/walking_terms.h"

namespace stonewalk {

ChaseCamera::ChaseCamera(const ChaseCameraSettings& settings) : settings_(settings) {}

void ChaseCamera::Reset(const Vec3& pelvis) {
  position_ = pelvis;
  velocity_ = {0.0, 0.0, 0.0};
}

void ChaseCamera::Update(const Vec3& pelvis, double dt) {
  // Error e = x - target obeys e'' + 2 w e' + w^2 e = 0, solved in closed form:
  // e(t) = (e0 + (v0 + w e0) t) exp(-w t),  e'(t) = (v0 - w (v0 + w e0) t) exp(-w t).
  const double w = settings_.omega;
  const double decay = std::exp(-w * dt);
  for (int i = 0; i < 3; ++i) {
    const double e0 = position_[i] - pelvis[i];
    const double v0 = velocity_[i];
    const double slope = v0 + w * e0;
    position_[i] = pelvis[i] + (e0 + slope * dt) * decay;
    velocity_[i] = (v0 - w * slope * dt) * decay;
  }
}

mjvCamera ChaseCamera::camera() const {
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  camera.type = mjCAMERA_FREE;
  for (int i = 0; i < 3; ++i) camera.lookat[i] = position_[i] + settings_.target_offset[i];
  camera.azimuth = settings_.azimuth_deg;
  camera.elevation = settings_.elevation_deg;
  camera.distance = settings_.distance;
  return camera;
}

mjvCamera SideCamera(const Vec3& box_min, const Vec3& box_max, double aspect, double fovy_deg,
                     double elevation_deg, double margin) {
  const double half_tan = std::tan(0.5 * fovy_deg * kPi / 180.0);
  // Seen from above at elevation e, the box's depth (y) adds |sin e| to its height.
  const double tilt = std::abs(std::sin(elevation_deg * kPi / 180.0));
  const double half_height =
      0.5 * ((box_max[2] - box_min[2]) + tilt * (box_max[1] - box_min[1])) * (1.0 + margin);
  const double half_length = 0.5 * (box_max[0] - box_min[0]) * (1.0 + margin);
  // Distance to the box's near face (y = min) at which both extents fit.
  const double fit = std::max(half_height, half_length / aspect) / half_tan;
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  camera.type = mjCAMERA_FREE;
  for (int i = 0; i < 3; ++i) camera.lookat[i] = 0.5 * (box_min[i] + box_max[i]);
  camera.azimuth = 90.0;
  camera.elevation = elevation_deg;
  camera.distance = fit + 0.5 * (box_max[1] - box_min[1]);
  return camera;
}

}  // namespace stonewalk
