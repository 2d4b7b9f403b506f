// A clock read in user space, for the processes that scripts/run-with-vcan.sh runs inside
// user-mode Linux (docs/processes.md, "Clock reads inside user-mode Linux").
//
// A native kernel answers clock_gettime from its vDSO, in user space, in about 25 ns. User-mode
// Linux has no working vDSO: every read is a system call, which the user-mode kernel catches
// with ptrace, 30–70 µs on this machine. Cyclone DDS reads the clock on every send, receive and
// timed event, about a hundred times a step in a lockstep run: a few milliseconds a step spent
// learning the time. Preloaded into the run's processes, this library does what a vDSO does:
// it extrapolates the kernel's clock from the CPU's time-stamp counter, and asks the kernel again
// every kResync_ns of extrapolation.
//
// How far it can be off: the kernel's reading is taken between two counter reads and placed at
// their midpoint, so an anchor is off by at most half a system call (≈ 35 µs here), and the
// counter's rate is measured over the whole life of the process (at least kCalibrate_ns), so
// extrapolating kResync_ns adds kResync_ns · 2 · 35 µs / kCalibrate_ns ≤ 14 µs. A process never
// sees CLOCK_MONOTONIC go back, also across its threads (an atomic high-water mark). Before the
// first kCalibrate_ns of a process, on a counter that goes back or runs at an implausible rate,
// and for every other clock, it asks the kernel, as before.
//
// Only for x86-64 Linux, and never in a product binary: it is a tool of the test harness.
#define _GNU_SOURCE
#include <stdatomic.h>
#include <stdint.h>
#include <sys/syscall.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>
#include <x86intrin.h>

enum {
  kCalibrate_ns = 50 * 1000 * 1000,  // counter rate measured over at least this long
  kResync_ns = 10 * 1000 * 1000,     // extrapolate at most this far from a kernel reading
  kMaxRead_ns = 200 * 1000,          // a kernel reading that took longer is no anchor
};
static const double kMinNsPerTick = 0.05;  // 20 GHz: no counter runs faster
static const double kMaxNsPerTick = 10.0;  // 100 MHz: no counter of this class runs slower

// Every clock system call the library made, for tests (tests/vcan/test_uml_clock.cpp).
static _Atomic uint64_t kernel_calls;
uint64_t dfcov_uml_clock_kernel_calls(void) { return atomic_load_explicit(&kernel_calls, memory_order_relaxed); }

static long kernel_clock(clockid_t clock, struct timespec* ts) {
  atomic_fetch_add_explicit(&kernel_calls, 1, memory_order_relaxed);
  return syscall(SYS_clock_gettime, clock, ts);
}

// The kernel's reading, placed at the midpoint of the counter reads around it; *took is how
// many counter ticks the call lasted (a call the scheduler interrupted lasts milliseconds).
static int64_t kernel_ns(clockid_t clock, uint64_t* tick, uint64_t* took) {
  struct timespec ts;
  const uint64_t before = __rdtsc();
  if (kernel_clock(clock, &ts) != 0) return -1;
  const uint64_t after = __rdtsc();
  if (after < before) return -1;
  *tick = before + (after - before) / 2;
  *took = after - before;
  return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

// Taken once, before main: the base of every thread's rate measurement, the quickest of a few
// readings.
static uint64_t base_tick;
static int64_t base_mono_ns = -1;
static _Atomic int64_t highest_mono_ns;

__attribute__((constructor)) static void take_base(void) {
  uint64_t quickest = UINT64_MAX;
  for (int i = 0; i < 5; ++i) {
    uint64_t tick = 0, took = 0;
    const int64_t mono = kernel_ns(CLOCK_MONOTONIC, &tick, &took);
    if (mono >= 0 && took < quickest) {
      quickest = took;
      base_tick = tick;
      base_mono_ns = mono;
    }
  }
}

// Each thread's last kernel reading: no locks, and a thread's reads never wait on another's.
static __thread uint64_t anchor_tick;
static __thread int64_t anchor_mono_ns = -1;
static __thread int64_t realtime_minus_mono_ns;
static __thread double ns_per_tick;

// A new anchor from the kernel; returns its CLOCK_MONOTONIC reading, which the caller returns
// as it is, or -1 when the kernel must answer the call.
static int64_t resync(uint64_t now_tick) {
  anchor_mono_ns = -1;
  uint64_t tick = 0, took = 0;
  const int64_t mono = kernel_ns(CLOCK_MONOTONIC, &tick, &took);
  if (mono < 0 || base_mono_ns < 0 || tick <= base_tick || tick < now_tick) return -1;
  if (mono - base_mono_ns < kCalibrate_ns) return mono;
  const double rate = (double)(mono - base_mono_ns) / (double)(tick - base_tick);
  if (!(rate >= kMinNsPerTick && rate <= kMaxNsPerTick)) return -1;
  // An interrupted reading would misplace the anchor by half the interruption: the kernel's
  // answer is still right for this call, the next call tries again.
  if ((double)took * rate > kMaxRead_ns) return mono;
  // The real-time reading's own midpoint, a few microseconds later: the offset between the
  // two clocks is taken at one instant.
  uint64_t real_tick = 0, real_took = 0;
  const int64_t real = kernel_ns(CLOCK_REALTIME, &real_tick, &real_took);
  if (real < 0 || real_tick < tick) return -1;
  anchor_tick = tick;
  anchor_mono_ns = mono;
  ns_per_tick = rate;
  realtime_minus_mono_ns = real - (mono + (int64_t)((double)(real_tick - tick) * rate));
  return mono;
}

// CLOCK_MONOTONIC in ns, from the counter where it can be, or -1 when the kernel must answer.
static int64_t extrapolated_mono_ns(void) {
  const uint64_t now = __rdtsc();
  int64_t mono;
  if (anchor_mono_ns < 0 || now < anchor_tick ||
      (double)(now - anchor_tick) * ns_per_tick > kResync_ns) {
    mono = resync(now);
    if (mono < 0) return -1;
  } else {
    mono = anchor_mono_ns + (int64_t)((double)(now - anchor_tick) * ns_per_tick);
  }
  int64_t highest = atomic_load_explicit(&highest_mono_ns, memory_order_relaxed);
  while (mono > highest &&
         !atomic_compare_exchange_weak_explicit(&highest_mono_ns, &highest, mono,
                                                memory_order_relaxed, memory_order_relaxed)) {
  }
  return mono > highest ? mono : highest;
}

static void to_timespec(int64_t ns, struct timespec* ts) {
  ts->tv_sec = (time_t)(ns / 1000000000);
  ts->tv_nsec = (long)(ns % 1000000000);
}

int clock_gettime(clockid_t clock, struct timespec* ts) {
  const int monotonic = clock == CLOCK_MONOTONIC || clock == CLOCK_MONOTONIC_COARSE;
  const int realtime = clock == CLOCK_REALTIME || clock == CLOCK_REALTIME_COARSE;
  if (monotonic || realtime) {
    const int64_t mono = extrapolated_mono_ns();
    // During calibration there is no offset yet: the real-time reading comes from the kernel.
    if (mono >= 0 && (monotonic || anchor_mono_ns >= 0)) {
      to_timespec(realtime ? mono + realtime_minus_mono_ns : mono, ts);
      return 0;
    }
  }
  return (int)kernel_clock(clock, ts);
}

int gettimeofday(struct timeval* restrict tv, void* restrict tz) {
  if (tz != NULL) return (int)syscall(SYS_gettimeofday, tv, tz);
  struct timespec ts;
  if (clock_gettime(CLOCK_REALTIME, &ts) != 0) return -1;
  tv->tv_sec = ts.tv_sec;
  tv->tv_usec = ts.tv_nsec / 1000;
  return 0;
}

time_t time(time_t* out) {
  struct timespec ts;
  if (clock_gettime(CLOCK_REALTIME, &ts) != 0) return (time_t)-1;
  if (out != NULL) *out = ts.tv_sec;
  return ts.tv_sec;
}
