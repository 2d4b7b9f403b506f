// apply_realtime (firmware/runtime): memory locking as asked, refusals for what cannot be done,
// and the start-up line. Run in a child process each, since locking and scheduling change the
// whole process.
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "dfcov/runtime/realtime_setup.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::runtime::MemoryLock;
using dfcov::runtime::RealtimeReport;
using dfcov::runtime::RealtimeSettings;

// AddressSanitizer reserves terabytes of shadow memory; locking every current mapping would try
// to make it resident. The locking cases are for uninstrumented builds.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kLockingCannotBeTested = true;
#else
constexpr bool kLockingCannotBeTested = false;
#endif

// VmLck of this process in kB (/proc/self/status).
long locked_kb() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmLck:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

// Runs `body` in a child; its exit code (0..255), or -1 if it did not exit normally.
template <typename Body>
int in_child(Body body) {
  const pid_t pid = fork();
  if (pid == 0) _exit(body());
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void off_locks_nothing_and_asks_for_nothing(void** /*state*/) {
  const int code = in_child([] {
    const RealtimeReport r = dfcov::runtime::apply_realtime(RealtimeSettings{});
    if (r.memory_locked || r.fifo || r.pinned || r.refused || !r.problems.empty()) return 1;
    if (locked_kb() != 0) return 2;
    return dfcov::runtime::describe(RealtimeSettings{}, r) == "memory=pageable sched=other cpu=any" ? 0 : 3;
  });
  assert_int_equal(code, 0);
}

void a_lock_that_is_allowed_locks_the_static_storage(void** /*state*/) {
  if (kLockingCannotBeTested) skip();
  const int code = in_child([] {
    // Allow it where we may: unprivileged, the default limit (8 MiB on Debian) may be too small.
    // (CAP_IPC_LOCK ignores the limit; without either, locking is not ours to test: skip.)
    const rlimit unlimited{RLIM_INFINITY, RLIM_INFINITY};
    (void)setrlimit(RLIMIT_MEMLOCK, &unlimited);
    RealtimeSettings s;
    s.memory_lock = MemoryLock::require;
    const RealtimeReport r = dfcov::runtime::apply_realtime(s);
    if (!r.memory_locked && r.problems.find("mlockall") != std::string::npos) return 77;
    if (!r.memory_locked || r.refused) return 1;
    // Everything mapped at the call is locked: at least the touched stack.
    if (locked_kb() < static_cast<long>(dfcov::runtime::kPrefaultStack_bytes / 1024)) return 2;
    // Later mappings are locked as they are touched, not all at once.
    const std::size_t big = 64u << 20;
    void* p = mmap(nullptr, big, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) return 3;
    const long before = locked_kb();
    std::memset(p, 1, 4096);
    const long after = locked_kb();
    if (after - before > 32 * 1024) return 4;  // not the whole 64 MiB
    return dfcov::runtime::describe(s, r).rfind("memory=locked", 0) == 0 ? 0 : 5;
  });
  if (code == 77) skip();
  assert_int_equal(code, 0);
}

void a_required_lock_that_is_refused_stops_the_process(void** /*state*/) {
  if (kLockingCannotBeTested) skip();
  const int code = in_child([] {
    // Drop the privilege that ignores the limit, then forbid locking.
    if (geteuid() == 0 && setuid(65534) != 0) return 77;
    const rlimit none{0, 0};
    if (setrlimit(RLIMIT_MEMLOCK, &none) != 0) return 77;
    RealtimeSettings s;
    s.memory_lock = MemoryLock::require;
    const RealtimeReport required = dfcov::runtime::apply_realtime(s);
    if (required.memory_locked || !required.refused || required.problems.find("mlockall") == std::string::npos) return 1;
    s.memory_lock = MemoryLock::try_lock;
    const RealtimeReport tried = dfcov::runtime::apply_realtime(s);
    if (tried.memory_locked || tried.refused || tried.problems.empty()) return 2;  // runs, with a warning
    return 0;
  });
  if (code == 77) skip();
  assert_int_equal(code, 0);
}

void a_cpu_that_does_not_exist_is_a_refusal(void** /*state*/) {
  const int code = in_child([] {
    RealtimeSettings s;
    s.cpu = 1023;
    const RealtimeReport r = dfcov::runtime::apply_realtime(s);
    return !r.pinned && r.refused && r.problems.find("CPU 1023") != std::string::npos ? 0 : 1;
  });
  assert_int_equal(code, 0);
  const int pinned = in_child([] {
    RealtimeSettings s;
    s.cpu = 0;
    const RealtimeReport r = dfcov::runtime::apply_realtime(s);
    return r.pinned && !r.refused && sched_getcpu() == 0 ? 0 : 1;
  });
  assert_int_equal(pinned, 0);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(off_locks_nothing_and_asks_for_nothing),
      cmocka_unit_test(a_lock_that_is_allowed_locks_the_static_storage),
      cmocka_unit_test(a_required_lock_that_is_refused_stops_the_process),
      cmocka_unit_test(a_cpu_that_does_not_exist_is_a_refusal),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
