#include "sim/fault_injector.h"

#include <cstdio>

#include "core/error.h"

namespace stonewalk {

FaultInjector::FaultInjector(const mjModel* m, std::vector<Injection> injections,
                             const std::string& source)
    : injections_(std::move(injections)) {
  for (const Injection& injection : injections_) {
    const int size = injection.state == "qpos" ? m->nq : m->nv;
    if (injection.index < 0 || injection.index >= size) {
      throw InputError(source, 0, "inject",
                       injection.state + " index " + std::to_string(injection.index) +
                           " is outside 0.." + std::to_string(size - 1));
    }
  }
}

std::vector<std::string> FaultInjector::Apply(mjData* d) {
  std::vector<std::string> written;
  for (; next_ < injections_.size() && injections_[next_].t <= d->time; ++next_) {
    const Injection& injection = injections_[next_];
    mjtNum* state = injection.state == "qpos" ? d->qpos : d->qvel;
    state[injection.index] = injection.value;
    char text[64];
    std::snprintf(text, sizeof(text), "%s[%d] = %g", injection.state.c_str(), injection.index,
                  injection.value);
    written.push_back(text);
  }
  return written;
}

}  // namespace stonewalk
