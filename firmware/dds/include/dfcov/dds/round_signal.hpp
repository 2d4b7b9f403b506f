#pragma once
// A counter one thread advances and others can sleep on: how the DDS I/O thread tells a
// waiting thread "another round is done" without that thread polling. The advance makes a
// system call (a futex wake) only while someone waits; the wait allocates nothing.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace dfcov::dds {

class RoundSignal {
 public:
  std::uint64_t count() const { return count_.load(std::memory_order_seq_cst); }

  void advance() {
    // Count first, then look for waiters (both sequentially consistent, as in wait_past): a
    // waiter either sees the new count before it sleeps, or is seen here and woken — the
    // notify comes after taking the mutex it holds from its check until it sleeps.
    count_.fetch_add(1, std::memory_order_seq_cst);
    if (waiters_.load(std::memory_order_seq_cst) == 0) return;
    { std::lock_guard<std::mutex> lock(mutex_); }
    changed_.notify_all();
  }

  // Wakes every waiter without advancing (the link is stopping).
  void release_all() {
    { std::lock_guard<std::mutex> lock(mutex_); }
    changed_.notify_all();
  }

  // Until count() > seen, `stop()` is true or timeout_ns passed; true when the count moved.
  // The object must outlive every waiter (DdsLink: the thread that stops it is the one that
  // waits, or has returned from its wait).
  template <typename StopFn>
  bool wait_past(std::uint64_t seen, std::int64_t timeout_ns, StopFn stop) {
    waiters_.fetch_add(1, std::memory_order_seq_cst);
    {
      std::unique_lock<std::mutex> lock(mutex_);
      (void)changed_.wait_for(lock, std::chrono::nanoseconds(timeout_ns), [&] { return count() > seen || stop(); });
    }
    waiters_.fetch_sub(1, std::memory_order_acq_rel);
    return count() > seen;
  }

 private:
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::uint32_t> waiters_{0};
  std::mutex mutex_;
  std::condition_variable changed_;
};

}  // namespace dfcov::dds
