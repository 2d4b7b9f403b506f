// The user-space clock that scripts/run-with-vcan.sh preloads inside user-mode Linux
// (scripts/lib/uml-clock.c, docs/processes.md "Clock reads inside user-mode Linux"), preloaded
// into this program (ctest's LD_PRELOAD, and the script's own inside user-mode Linux):
// - CLOCK_MONOTONIC never goes back, in a thread or across threads;
// - CLOCK_MONOTONIC, CLOCK_REALTIME, gettimeofday and time agree with the kernel's own reading
//   (a raw system call, which the library cannot intercept) within kTolerance_ns;
// - once calibrated, it answers from the counter: at most one read in a hundred asks the kernel.
#include <dlfcn.h>
#include <sys/syscall.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <thread>
#include <vector>

#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

constexpr std::int64_t kTolerance_ns = 500'000;
constexpr int kThreads = 3;
constexpr int kReadsPerThread = 200'000;
constexpr int kCompareEvery = 1000;

using KernelCalls = std::uint64_t (*)();

std::int64_t ns_of(const timespec& t) { return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec; }

std::int64_t library_ns(clockid_t clock) {
  timespec t{};
  (void)clock_gettime(clock, &t);
  return ns_of(t);
}

std::int64_t kernel_ns(clockid_t clock) {
  timespec t{};
  (void)syscall(SYS_clock_gettime, clock, &t);
  return ns_of(t);
}

struct ThreadResult {
  int went_back = 0;         // a read below this thread's previous one
  int behind_others = 0;     // a read below what another thread had read before it
  std::int64_t worst_ns = 0;  // the kernel's reading outside [before, after] of ours, by this much
};

void read_many(std::atomic<std::int64_t>& highest, ThreadResult& out) {
  std::int64_t previous = 0;
  for (int i = 0; i < kReadsPerThread; ++i) {
    const std::int64_t others = highest.load();
    const std::int64_t now = library_ns(CLOCK_MONOTONIC);
    if (now < previous) ++out.went_back;
    if (now < others) ++out.behind_others;
    previous = now;
    std::int64_t seen = highest.load();
    while (now > seen && !highest.compare_exchange_weak(seen, now)) {
    }
    if (i % kCompareEvery == 0) {
      const std::int64_t kernel = kernel_ns(CLOCK_MONOTONIC);
      const std::int64_t after = library_ns(CLOCK_MONOTONIC);
      out.worst_ns = std::max({out.worst_ns, now - kernel, kernel - after});
      previous = after;
    }
  }
}

void the_clock_agrees_with_the_kernel_and_rarely_asks_it(void** /*state*/) {
  const auto kernel_calls = reinterpret_cast<KernelCalls>(dlsym(RTLD_DEFAULT, "dfcov_uml_clock_kernel_calls"));
  assert_non_null(kernel_calls);  // the library is preloaded
  // Past the calibration (50 ms), with a few reads to take the first anchor.
  std::this_thread::sleep_for(std::chrono::milliseconds(80));
  (void)library_ns(CLOCK_MONOTONIC);

  const std::uint64_t calls_before = kernel_calls();
  std::atomic<std::int64_t> highest{0};
  std::vector<ThreadResult> results(kThreads);
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i) threads.emplace_back(read_many, std::ref(highest), std::ref(results[i]));
  for (std::thread& t : threads) t.join();
  const std::uint64_t calls = kernel_calls() - calls_before;

  const std::int64_t real_kernel = kernel_ns(CLOCK_REALTIME);
  const std::int64_t real_library = library_ns(CLOCK_REALTIME);
  timeval tv{};
  (void)gettimeofday(&tv, nullptr);
  const std::int64_t tv_ns = static_cast<std::int64_t>(tv.tv_sec) * 1'000'000'000 + tv.tv_usec * 1000;
  const std::time_t seconds = std::time(nullptr);
  const std::int64_t real_after = kernel_ns(CLOCK_REALTIME);

  const int reads = kThreads * (kReadsPerThread + kReadsPerThread / kCompareEvery);
  int went_back = 0;
  int behind_others = 0;
  std::int64_t worst_ns = 0;
  for (const ThreadResult& r : results) {
    went_back += r.went_back;
    behind_others += r.behind_others;
    worst_ns = std::max(worst_ns, r.worst_ns);
  }
  std::printf("%d reads, %llu of them asked the kernel; back %d, behind another thread %d; worst disagreement with "
              "the kernel %lld ns; real time %lld ns from the kernel's\n",
              reads, static_cast<unsigned long long>(calls), went_back, behind_others,
              static_cast<long long>(worst_ns), static_cast<long long>(real_library - real_kernel));
  assert_int_equal(went_back, 0);
  assert_int_equal(behind_others, 0);
  assert_true(worst_ns <= kTolerance_ns);
  assert_true(calls <= static_cast<std::uint64_t>(reads / 100));
  assert_true(real_library >= real_kernel - kTolerance_ns && real_library <= real_after + kTolerance_ns);
  assert_true(tv_ns >= real_kernel - kTolerance_ns - 1000 && tv_ns <= real_after + kTolerance_ns);
  assert_true(seconds >= real_kernel / 1'000'000'000 - 1 && seconds <= real_after / 1'000'000'000 + 1);
}

// Another clock goes to the kernel as it is, and an error stays an error.
void other_clocks_go_to_the_kernel(void** /*state*/) {
  timespec t{};
  assert_int_equal(clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t), 0);
  assert_true(ns_of(t) > 0);
  assert_int_equal(clock_gettime(static_cast<clockid_t>(12345), &t), -1);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(the_clock_agrees_with_the_kernel_and_rarely_asks_it),
      cmocka_unit_test(other_clocks_go_to_the_kernel),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
