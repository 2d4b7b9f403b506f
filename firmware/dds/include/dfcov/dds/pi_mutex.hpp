#pragma once
// A mutex with priority inheritance (PTHREAD_PRIO_INHERIT), for what the control loop shares
// with the DDS I/O thread. The loop may run at a SCHED_FIFO priority and the I/O thread at the
// normal one: with a plain mutex, an I/O thread preempted while holding the lock by any
// middle-priority thread would hold the loop up for as long (priority inversion). With
// inheritance the holder runs at the loop's priority until it lets go. BasicLockable, so
// std::lock_guard takes it. No allocation.
#include <pthread.h>

namespace dfcov::dds {

class PiMutex {
 public:
  PiMutex() {
    pthread_mutexattr_t attr;
    pthread_mutexattr_init(&attr);
    // Linux with glibc supports the protocol; should it not, the mutex stays a plain one.
    inherits_ = pthread_mutexattr_setprotocol(&attr, PTHREAD_PRIO_INHERIT) == 0 &&
                pthread_mutex_init(&mutex_, &attr) == 0;
    if (!inherits_) pthread_mutex_init(&mutex_, nullptr);
    pthread_mutexattr_destroy(&attr);
  }
  ~PiMutex() { pthread_mutex_destroy(&mutex_); }
  PiMutex(const PiMutex&) = delete;
  PiMutex& operator=(const PiMutex&) = delete;

  void lock() { pthread_mutex_lock(&mutex_); }
  void unlock() { pthread_mutex_unlock(&mutex_); }

  bool inherits_priority() const { return inherits_; }

 private:
  pthread_mutex_t mutex_;
  bool inherits_ = false;
};

}  // namespace dfcov::dds
