#include "sim/mujoco_messages.h"

#include <mujoco/mujoco.h>
#include <unistd.h>

#include <cstdio>

namespace stonewalk {
namespace {

void OnMujocoWarning(const char* message) {
  std::fprintf(stderr, "stonewalk: MuJoCo warning: %s\n", message);
}

// MuJoCo expects the handler not to return. Exceptions must not cross its C frames,
// and staged directories of this process are removed by the next run (their pid is
// gone), so the process ends here.
void OnMujocoError(const char* message) {
  std::fprintf(stderr, "stonewalk: internal error: MuJoCo: %s\n", message);
  std::fflush(stderr);
  _exit(3);
}

}  // namespace

void InstallMujocoMessageHandlers() {
  mju_user_warning = OnMujocoWarning;
  mju_user_error = OnMujocoError;
}

}  // namespace stonewalk
