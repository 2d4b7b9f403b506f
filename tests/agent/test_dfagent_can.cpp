// dfagent with a real CAN bus (vcan, through scripts/run-with-vcan.sh) against the emulated
// drives (dfdrives), on its own monotonic timer: the base is brought up over CAN (the
// base-unhealthy fault bit clears, and AgentStatus tells both drives running), the coverage
// command reaches the wheels and the encoder odometry moves the agent's published pose, and
// SIGTERM ends it with exit 0 after the stop frames.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include "agent_test_support.hpp"
#include "child_process.hpp"
#include "dds_test_support.hpp"
#include "dfcov/agent/fault_bits.hpp"
#include "dfcov/dds/dds_link.hpp"
#include "vcan_env.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

#ifndef DFAGENT_PATH
#error "DFAGENT_PATH must name the dfagent binary"
#endif
#ifndef DFDRIVES_PATH
#error "DFDRIVES_PATH must name the dfdrives binary"
#endif

namespace {

using dfcov::Status;
using dfcov::dds::DdsLink;
using dfcov::dds::LinkConfig;
using dfcov::dds::Topic;
using dfcov::dds::topic_mask;

std::string agent_file(std::uint32_t domain, const std::string& interface_name) {
  std::string text = dfcov::test::agent_file_text(1, domain, 2.0, 2.5);
  const std::string lockstep = "clock = \"lockstep\"\nperiod_s = 0.05";
  text.replace(text.find(lockstep), lockstep.size(), "clock = \"monotonic\"\nperiod_s = 0.02");
  const std::string ideal = "interface = \"\"";
  text.replace(text.find(ideal), ideal.size(), "interface = \"" + interface_name + "\"");
  return text;
}

void dfagent_drives_its_wheels(void** /*state*/) {
  const std::uint32_t domain = dfcov::test::private_domain_id();
  const std::string interface_name = dfcov::test::vcan_interface(0);
  const std::string base = "/tmp/dfagent_can_test_" + std::to_string(getpid());
  {
    std::ofstream out(base + ".toml");
    out << agent_file(domain, interface_name);
  }
  auto sim = std::make_unique<DdsLink>();
  LinkConfig config;
  config.agent_id = 2;
  config.domain_id = domain;
  config.publishes = topic_mask(Topic::mission);
  config.subscribes = topic_mask(Topic::agent_pose, Topic::agent_status);
  assert_int_equal(static_cast<int>(sim->start(config)), static_cast<int>(Status::ok));
  assert_int_equal(static_cast<int>(sim->publish(dfcov::test::mission_msg(1, 0))), 0);

  dfcov::test::ChildProcess drives({DFDRIVES_PATH, "--interface", interface_name, "--nodes", "1,2"},
                                   base + "_drives.log");
  assert_true(drives.started());
  dfcov::test::ChildProcess agent({DFAGENT_PATH, "--config", base + ".toml"}, base + "_agent.log");
  assert_true(agent.started());

  dfcov_msg_AgentStatus status{};
  dfcov_msg_AgentPose pose{};
  bool healthy = false;
  dfcov_msg_AgentStatus healthy_status{};
  bool have_pose_when_healthy = false;
  dfcov_msg_AgentPose healthy_pose{};
  double moved_m = 0.0;
  const auto poll = [&] {
    while (sim->take(status)) {
      if (status.agent_id == 1 && (status.faults & dfcov::agent::kFaultBaseUnhealthy) == 0 &&
          (status.faults & dfcov::agent::kFaultNoMission) == 0) {
        if (!healthy) healthy_status = status;
        healthy = true;
      }
    }
    while (sim->take(pose)) {
      if (pose.agent_id != 1) continue;
      if (healthy && !have_pose_when_healthy) {
        healthy_pose = pose;
        have_pose_when_healthy = true;
      }
      if (have_pose_when_healthy) moved_m = std::hypot(pose.x_m - healthy_pose.x_m, pose.y_m - healthy_pose.y_m);
    }
  };
  const bool brought_up = dfcov::test::wait_until([&] { return have_pose_when_healthy; }, poll, 0.005);
  const bool moved = brought_up && dfcov::test::wait_until([&] { return moved_m > 0.05; }, poll, 0.005);

  agent.signal(SIGTERM);
  const int agent_status = agent.wait();
  drives.signal(SIGTERM);
  (void)drives.wait();
  const std::string output = agent.output();
  std::printf("agent:\n%s\ndrives:\n%s\nmoved %.3f m\n", output.c_str(), drives.output().c_str(), moved_m);
  sim->stop();
  std::remove((base + ".toml").c_str());
  std::remove((base + "_agent.log").c_str());
  std::remove((base + "_drives.log").c_str());

  assert_true(brought_up);
  // The status tells each drive: both axes running, in wheel order, no error.
  assert_int_equal(healthy_status.drive_count, 2);
  for (std::uint8_t i = 0; i < 2; ++i) {
    assert_int_equal(healthy_status.drives[i].node_id, i + 1);
    assert_int_equal(healthy_status.drives[i].state, 2);  // AxisState::running
    assert_int_equal(healthy_status.drives[i].fault_reason, 0);
    assert_int_equal(healthy_status.drives[i].axis_error, 0);
  }
  assert_true(moved);
  assert_int_equal(agent_status, 0);
  assert_true(output.find("interface=" + interface_name) != std::string::npos);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_teardown(dfagent_drives_its_wheels, dfcov::test::kill_all_children),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
