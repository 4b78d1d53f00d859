// Classifies the simulated contacts each tick: the normal force under each sole,
// what each foot stands on (a stone, the start platform, the pit floor), and whether
// any other part of the robot touches the world (a fall).
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <vector>

#include "sim/walk_types.h"

namespace stonewalk {

enum class Surface { kNone, kStone, kPlatform, kPit };

struct FootContact {
  double normal_force = 0.0;  // sum of contact normal forces on the foot [N]
  Surface surface = Surface::kNone;
  int stone = -1;  // stone index when surface == kStone
};

struct ContactSummary {
  std::array<FootContact, 2> feet;  // indexed by Foot
  bool body_touches_world = false;  // a robot geom other than a foot touches the world
};

class ContactMonitor {
 public:
  // Looks up the foot, stone, platform and pit geoms by name.
  explicit ContactMonitor(const mjModel* m);
  // Reads mjData's contacts (after mj_forward or mj_step).
  ContactSummary Read(const mjModel* m, const mjData* d) const;

 private:
  std::array<int, 2> foot_geom_{-1, -1};
  int platform_geom_ = -1;
  int pit_geom_ = -1;
  std::vector<int> stone_of_geom_;  // stone index per geom id, -1 otherwise
  std::vector<bool> robot_geom_;    // geom belongs to a robot body
};

}  // namespace stonewalk
