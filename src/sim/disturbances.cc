#include "sim/disturbances.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include "core/error.h"

namespace stonewalk {

Disturbances::Disturbances(const mjModel* m, const Scenario& scenario)
    : pelvis_(mj_name2id(m, mjOBJ_BODY, "pelvis")),
      pushes_(scenario.pushes),
      injections_(scenario.injections) {
  for (const Injection& injection : injections_) {
    const int size = injection.state == "qpos" ? m->nq : m->nv;
    if (injection.index < 0 || injection.index >= size) {
      throw InputError(scenario.source, 0, "inject",
                       injection.state + " index " + std::to_string(injection.index) +
                           " is outside 0.." + std::to_string(size - 1));
    }
  }
}

void Disturbances::InjectDue(mjData* d, FaultMonitor& faults, int step) {
  for (; next_injection_ < injections_.size() && injections_[next_injection_].t <= d->time;
       ++next_injection_) {
    const Injection& injection = injections_[next_injection_];
    mjtNum* state = injection.state == "qpos" ? d->qpos : d->qvel;
    state[injection.index] = injection.value;
    char text[64];
    std::snprintf(text, sizeof(text), "%s[%d] = %g", injection.state.c_str(), injection.index,
                  injection.value);
    faults.Record("injection", text, d->time, step);
  }
}

void Disturbances::ApplyPushes(mjData* d, FaultMonitor& faults, int step) const {
  mjtNum* pelvis_force = d->xfrc_applied + 6 * pelvis_;
  std::fill(pelvis_force, pelvis_force + 3, 0.0);
  for (const Push& push : pushes_) {
    if (d->time < push.t || d->time >= push.t + push.duration) continue;
    for (size_t k = 0; k < 3; ++k) pelvis_force[k] += push.force[k];
    char detail[96];
    std::snprintf(detail, sizeof(detail), "%.0f %.0f %.0f N for %.3f s", push.force[0],
                  push.force[1], push.force[2], push.duration);
    faults.Record("push", detail, d->time, step);
  }
}

}  // namespace stonewalk
