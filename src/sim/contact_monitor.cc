#include "sim/contact_monitor.h"

#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

namespace stonewalk {

ContactMonitor::ContactMonitor(const mjModel* m)
    : stone_of_geom_(static_cast<size_t>(m->ngeom), -1),
      robot_geom_(static_cast<size_t>(m->ngeom), false) {
  foot_geom_[0] = mj_name2id(m, mjOBJ_GEOM, "left_foot");
  foot_geom_[1] = mj_name2id(m, mjOBJ_GEOM, "right_foot");
  if (foot_geom_[0] < 0 || foot_geom_[1] < 0) {
    throw std::runtime_error("model has no left_foot/right_foot geoms");
  }
  platform_geom_ = mj_name2id(m, mjOBJ_GEOM, "start_platform");
  pit_geom_ = mj_name2id(m, mjOBJ_GEOM, "pit_floor");
  const int pelvis = mj_name2id(m, mjOBJ_BODY, "pelvis");
  for (int g = 0; g < m->ngeom; ++g) {
    const char* name = mj_id2name(m, mjOBJ_GEOM, g);
    if (name && std::strncmp(name, "stone_", 6) == 0) {
      stone_of_geom_[static_cast<size_t>(g)] = std::atoi(name + 6);
    }
    // Robot geoms are those whose body descends from the pelvis.
    for (int b = m->geom_bodyid[g]; b > 0; b = m->body_parentid[b]) {
      if (b == pelvis) robot_geom_[static_cast<size_t>(g)] = true;
    }
  }
}

ContactSummary ContactMonitor::Read(const mjModel* m, const mjData* d) const {
  ContactSummary out;
  mjtNum wrench[6];
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const bool robot1 = robot_geom_[static_cast<size_t>(c.geom1)];
    const bool robot2 = robot_geom_[static_cast<size_t>(c.geom2)];
    if (robot1 == robot2) continue;  // self-contact or world-world
    const int robot = robot1 ? c.geom1 : c.geom2;
    const int world = robot1 ? c.geom2 : c.geom1;
    int foot = -1;
    if (robot == foot_geom_[0]) foot = 0;
    if (robot == foot_geom_[1]) foot = 1;
    if (foot < 0) {
      out.body_touches_world = true;
      continue;
    }
    mj_contactForce(m, d, i, wrench);  // wrench[0] is the normal force
    FootContact& fc = out.feet[static_cast<size_t>(foot)];
    fc.normal_force += wrench[0];
    // A foot touching several surfaces reports the most telling one: the pit (a fall),
    // then a stone (a touchdown to score), then the platform.
    if (world == pit_geom_) {
      fc.surface = Surface::kPit;
    } else if (stone_of_geom_[static_cast<size_t>(world)] >= 0 && fc.surface != Surface::kPit) {
      fc.surface = Surface::kStone;
      fc.stone = stone_of_geom_[static_cast<size_t>(world)];
    } else if (world == platform_geom_ && fc.surface == Surface::kNone) {
      fc.surface = Surface::kPlatform;
    }
  }
  return out;
}

}  // namespace stonewalk
