#pragma once
// Shared by the DDS tests: a domain of their own and a bounded wait for something to arrive.
//
// Domain: one of 100..199 that no other test process on this machine holds (an flock on
// /tmp/dfcov-test-dds-domain-N.lock, kept for the life of the process), tried from 100 + pid
// mod 100: tests that ctest runs in parallel never share a domain (with the pid alone, two of
// them met about once in a hundred runs and one timed out on the other's samples), and none
// meets agents on the default domain 0. Waiting: discovery
// takes tens of milliseconds on loopback; every wait gives up after kWaitLimit_s so a broken
// link fails the test instead of hanging it (no assertion is made on how long it took).
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <thread>

#include "dfcov/dds/domain_claim.hpp"

namespace dfcov::test {

inline std::uint32_t private_domain_id() {
  // Held for the life of the process; every lock taken (or /tmp unwritable): 100 + pid mod 100.
  static const dds::DomainClaim claim("/tmp/dfcov-test-dds-domain-", 100u, 100u, static_cast<std::uint32_t>(getpid()));
  return claim.domain();
}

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
