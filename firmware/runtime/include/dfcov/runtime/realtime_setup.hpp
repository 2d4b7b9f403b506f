#pragma once
// What a robot process does to its memory and its control thread before the loop starts, so
// that the loop's timing does not depend on the rest of the machine (docs/agent.md, "Real
// time"): lock every page in RAM (no page fault on first touch or after swapping), touch the
// stack the loop will use, and optionally run the loop at a SCHED_FIFO priority on one CPU.
// Edge code: Linux calls, called once at start-up.
#include <cstdint>
#include <string>

#include "dfcov/runtime/realtime_settings.hpp"

namespace dfcov::runtime {

struct RealtimeReport {
  bool memory_locked = false;
  bool fifo = false;
  bool pinned = false;
  std::string problems;  // why something asked for was not done; empty when all was
  bool refused = false;  // something required could not be done: the process must not run
};

// Applies the settings to the calling thread (the loop's) and the process's memory; call it
// before any other thread starts. Locking: every page mapped now (the static storage: the
// controller, the mailboxes) is faulted in and locked; pages mapped later (heap, the DDS
// threads' stacks) are locked as they are first touched, so an 8 MiB thread stack does not
// become 8 MiB of RAM. A priority or CPU that cannot be set is a refusal, as is a failed lock
// under `require`.
RealtimeReport apply_realtime(const RealtimeSettings& settings);

// One line for the start-up log: "memory=locked sched=fifo:80 cpu=2".
std::string describe(const RealtimeSettings& settings, const RealtimeReport& report);

}  // namespace dfcov::runtime
