// The resident set size of this process, for the long-run memory check (RSS at
// step 500 within 10 % of RSS at step 50). Linux only: read from /proc/self/status.
#pragma once

namespace stonewalk {

// VmRSS in KiB, or −1 when /proc/self/status cannot be read.
long ResidentSetKib();

}  // namespace stonewalk
