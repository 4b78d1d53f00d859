// The optimiser's initial guess: inverse kinematics of a reduced-order walking pattern,
// built from nothing but the config (never from an earlier solution).
//
// The pattern, over one step of period T = step_length / speed with the left foot as
// stance (sole fixed at the origin) and the right sole starting at (−L, −W, 0):
//  - pelvis upright at constant height, x = −L/2 + offset + speed·t (so it advances one
//    step per period), y = −W/2 + sway·sin(π t / T) (sways toward the stance foot);
//  - waist joints 0, springs at their static compression;
//  - in double support the right sole rests; in single support it moves to (L, −W, 0)
//    along x = −L + 2L·(10σ³ − 15σ⁴ + 6σ⁵), z = 16 h σ²(1 − σ)², flat, σ = phase in ss.
// Each leg's six joints follow from Newton's method on the sole pose; rates and
// accelerations are central differences of the pattern in time.
#pragma once

#include <mujoco/mujoco.h>

#include "gait/coordinates.h"
#include "gait/gait_config.h"
#include "model/joint_map.h"
#include "model/model.h"

namespace stonewalk::gait {

class WalkingPattern {
 public:
  WalkingPattern(const mjModel* model, const GaitConfig& config);

  double step_time() const { return step_time_; }
  // Coordinates at time t ∈ [0, step_time] (double support first).
  Coordinates Position(double t);
  Coordinates Rate(double t);
  Coordinates Acceleration(double t);

 private:
  // Solves `side`'s six leg joints so that its sole reaches `target` flat and unyawed.
  void SolveLeg(Foot side, const Eigen::Vector3d& target, Coordinates* q);

  const mjModel* model_;
  JointMap map_;
  GaitConfig config_;
  DataPtr data_;
  double step_time_ = 0.0;
  double spring_ = 0.0;
  Coordinates warm_start_;
};

}  // namespace stonewalk::gait
