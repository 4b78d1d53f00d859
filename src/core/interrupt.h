// Cooperative interruption by SIGINT/SIGTERM. The signal handler only sets a flag;
// long work polls it at safe points (between frames, figures, ticks, child-process
// polls) and unwinds by throwing Interrupted, so staged outputs are removed by their
// destructors and earlier outputs stay as they were. main() maps Interrupted to exit
// status 130. A second signal kills the process (the default action).
#pragma once

#include <stdexcept>

namespace stonewalk {

class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

// Installs the handler for SIGINT and SIGTERM.
void InstallInterruptHandlers();

// True once SIGINT or SIGTERM arrived.
bool InterruptRequested();

// Throws Interrupted when InterruptRequested().
void ThrowIfInterrupted();

}  // namespace stonewalk
