#include "core/process_memory.h"

#include <cstdio>
#include <cstring>

namespace stonewalk {

long ResidentSetKib() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (f == nullptr) return -1;
  char line[256];
  long kib = -1;
  while (std::fgets(line, sizeof line, f) != nullptr) {
    if (std::strncmp(line, "VmRSS:", 6) == 0) {
      std::sscanf(line + 6, "%ld", &kib);
      break;
    }
  }
  std::fclose(f);
  return kib;
}

}  // namespace stonewalk
