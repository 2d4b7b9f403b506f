#pragma once
// Shared by the DDS tests: a domain of their own and a bounded wait for something to arrive.
//
// Domain: 100 + pid mod 100, so two copies of a test (two people running ctest on the shared
// machine) rarely meet, and none meets agents on the default domain 0. Waiting: discovery
// takes tens of milliseconds on loopback; every wait gives up after kWaitLimit_s so a broken
// link fails the test instead of hanging it (no assertion is made on how long it took).
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <thread>

namespace dfcov::test {

inline std::uint32_t private_domain_id() { return 100u + static_cast<std::uint32_t>(getpid()) % 100u; }

inline constexpr double kWaitLimit_s = 8.0;

// Calls step() every period until done() is true or the limit passes; returns done().
template <typename Done, typename Step>
bool wait_until(Done done, Step step, double period_s = 0.01) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(kWaitLimit_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > give_up) return false;
    step();
    std::this_thread::sleep_for(std::chrono::duration<double>(period_s));
  }
  return true;
}

}  // namespace dfcov::test
