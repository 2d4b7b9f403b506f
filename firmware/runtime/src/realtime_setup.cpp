#include "dfcov/runtime/realtime_setup.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace dfcov::runtime {

namespace {

void add_problem(RealtimeReport& r, const std::string& what, int error) {
  if (!r.problems.empty()) r.problems += "; ";
  r.problems += what + ": " + std::strerror(error);
}

// Writes every page of a stack frame of kPrefaultStack_bytes, so the loop's deepest calls find
// their pages present. volatile: the writes must happen although nothing reads them.
__attribute__((noinline)) void touch_stack() {
  volatile unsigned char frame[kPrefaultStack_bytes];
  for (std::size_t i = 0; i < sizeof frame; i += 4096) frame[i] = 0;
}

}  // namespace

RealtimeReport apply_realtime(const RealtimeSettings& settings) {
  RealtimeReport r;
  if (settings.memory_lock != MemoryLock::off) {
    // The second call sets only the rule for future mappings (the kernel leaves the current
    // ones as the first call locked them).
    if (mlockall(MCL_CURRENT) == 0 && mlockall(MCL_FUTURE | MCL_ONFAULT) == 0) {
      r.memory_locked = true;
    } else {
      const int error = errno;
      add_problem(r, "mlockall (raise the memory lock limit: LimitMEMLOCK=infinity, ulimit -l)", error);
      if (settings.memory_lock == MemoryLock::require) r.refused = true;
    }
  }
  touch_stack();
  if (settings.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(settings.cpu), &set);
    const int error = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    if (error == 0) {
      r.pinned = true;
    } else {
      add_problem(r, "CPU " + std::to_string(settings.cpu), error);
      r.refused = true;
    }
  }
  if (settings.priority > 0) {
    sched_param param{};
    param.sched_priority = settings.priority;
    const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (error == 0) {
      r.fifo = true;
    } else {
      add_problem(r, "SCHED_FIFO priority " + std::to_string(settings.priority) +
                         " (needs CAP_SYS_NICE or an rtprio limit: LimitRTPRIO)", error);
      r.refused = true;
    }
  }
  return r;
}

std::string describe(const RealtimeSettings& settings, const RealtimeReport& report) {
  std::string line = std::string("memory=") + (report.memory_locked ? "locked" : "pageable");
  line += report.fifo ? " sched=fifo:" + std::to_string(settings.priority) : std::string(" sched=other");
  line += report.pinned ? " cpu=" + std::to_string(settings.cpu) : std::string(" cpu=any");
  return line;
}

}  // namespace dfcov::runtime
