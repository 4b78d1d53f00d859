// Where MuJoCo's own messages go in the stonewalk binary. By default MuJoCo prints a
// warning on stdout and appends it to MUJOCO_LOG.TXT in the working directory (a file
// outside any run directory), and on an error it does the same and calls exit(1),
// which would read as "the robot fell" (docs/method.md §7). Installed once, these send warnings
// to stderr only and turn an error into an internal error (exit status 3).
#pragma once

namespace stonewalk {

void InstallMujocoMessageHandlers();

}  // namespace stonewalk
