// One-way latency of an AgentPose between two processes on this machine, loop thread to loop
// thread: publish() into the outbox, the I/O thread's write, Cyclone over UDP loopback, the
// receiver's I/O thread, its inbox, take() (busy-polled). Both processes read CLOCK_MONOTONIC,
// which is shared, so the difference is one-way. Not a test: figures for docs/benchmarks.md.
//   CYCLONEDDS_URI=file://$PWD/config/cyclonedds-loopback.xml build/bin/dds_pose_latency [samples]
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>
#include <vector>

#include "dfcov/dds/dds_link.hpp"

namespace {

using dfcov::dds::DdsLink;
using dfcov::dds::LinkConfig;
using dfcov::dds::Topic;
using dfcov::dds::topic_mask;

constexpr int kWarmup = 100;
constexpr std::uint32_t kDomain = 199;

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int send(int samples) {
  auto link = std::make_unique<DdsLink>();
  LinkConfig config;
  config.agent_id = 1;
  config.domain_id = kDomain;
  config.publishes = topic_mask(Topic::agent_pose);
  if (link->start(config) != dfcov::Status::ok) return 1;
  dfcov_msg_AgentPose pose{};
  pose.agent_id = 1;
  for (int i = 0; i < samples + kWarmup + 1000; ++i) {  // extra: discovery eats the first ones
    pose.time_s = now_s();
    pose.x_m = i;
    (void)link->publish(pose);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  link->stop();
  return 0;
}

int receive(int samples) {
  auto link = std::make_unique<DdsLink>();
  LinkConfig config;
  config.agent_id = 2;
  config.domain_id = kDomain;
  config.subscribes = topic_mask(Topic::agent_pose);
  if (link->start(config) != dfcov::Status::ok) return 1;
  std::vector<double> latency_s;
  latency_s.reserve(static_cast<std::size_t>(samples));
  const double give_up_s = now_s() + 20.0;
  int seen = 0;
  dfcov_msg_AgentPose pose{};
  while (static_cast<int>(latency_s.size()) < samples && now_s() < give_up_s) {
    if (!link->take(pose)) {
      std::this_thread::yield();
      continue;
    }
    const double t = now_s();
    if (++seen > kWarmup) latency_s.push_back(t - pose.time_s);
  }
  link->stop();
  if (latency_s.empty()) {
    std::printf("no poses received\n");
    return 1;
  }
  std::sort(latency_s.begin(), latency_s.end());
  const auto at = [&](double q) { return latency_s[static_cast<std::size_t>(q * (latency_s.size() - 1))] * 1e6; };
  std::printf("pose one-way latency over %zu samples: min %.1f us, median %.1f us, p90 %.1f us, p99 %.1f us, max %.1f us\n",
              latency_s.size(), at(0.0), at(0.5), at(0.9), at(0.99), at(1.0));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const int samples = argc > 1 ? std::atoi(argv[1]) : 1000;
  const pid_t child = fork();
  if (child == 0) return send(samples);
  const int rc = receive(samples);
  int child_status = 0;
  kill(child, SIGTERM);
  waitpid(child, &child_status, 0);
  return rc;
}
