// The SocketCAN bus on real vcan: kernel filters, receive ages, error frames acted on, and a
// flooded transmit path (a token-bucket qdisc makes the kernel answer ENOBUFS as a busy real
// controller does) that loses no axis's newest set-point.
#include <linux/can.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <string>

#include "can_frames.hpp"
#include "dfcov/can_bus/socketcan_bus.hpp"
#include "vcan_env.hpp"
#include "dfcov_test.hpp"

using dfcov::Span;
using dfcov::Status;
using dfcov::can::CommandId;
using dfcov::can::Frame;
using dfcov::can::Message;
using namespace dfcov::can_bus;

namespace {

using dfcov::test::heartbeat;
using dfcov::test::set_input_vel;

// Waits (bounded) for the next frame; the kernel delivers vcan frames within microseconds,
// the bound only keeps a broken build from hanging.
bool receive_within(SocketCanBus& bus, ReceivedFrame& out, int attempts = 2000) {
  for (int i = 0; i < attempts; ++i) {
    if (bus.receive(out) == ReceiveOutcome::frame) return true;
    usleep(500);
  }
  return false;
}

// A raw socket that can write what the bus class refuses to: error, remote and extended frames.
int raw_socket(const std::string& interface) {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  assert_true(fd >= 0);
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(if_nametoindex(interface.c_str()));
  assert_true(address.can_ifindex > 0);
  assert_int_equal(bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)), 0);
  return fd;
}

void write_raw(int fd, canid_t id, std::uint8_t length, std::uint8_t byte1 = 0) {
  can_frame frame{};
  frame.can_id = id;
  frame.len = length;
  frame.data[1] = byte1;
  assert_int_equal(write(fd, &frame, sizeof(frame)), static_cast<int>(sizeof(frame)));
}

void unknown_interface_is_an_error(void**) {
  SocketCanBus bus;
  assert_int_equal(bus.open("nosuchcan9", {}), static_cast<int>(Status::invalid_argument));
  assert_false(bus.is_open());
  assert_int_equal(bus.send(heartbeat(1, 8)), static_cast<int>(Status::not_configured));
}

void filters_pass_only_owned_nodes(void**) {
  const std::string interface = dfcov::test::vcan_interface(0);
  const std::uint8_t robot_nodes[] = {1, 3};
  SocketCanBus robot;
  SocketCanBus drives;
  assert_int_equal(robot.open(interface.c_str(), Span<const std::uint8_t>(robot_nodes)), 0);
  assert_int_equal(drives.open(interface.c_str(), {}), 0);

  for (std::uint8_t node = 0; node < 6; ++node) assert_int_equal(drives.send(heartbeat(node, 8)), 0);
  const int raw = raw_socket(interface);
  write_raw(raw, (1U << 5 | 1U) | CAN_RTR_FLAG, 0);   // remote frame with node 1's id
  write_raw(raw, (1U << 5 | 1U) | CAN_EFF_FLAG, 8);   // extended frame with node 1's low bits

  ReceivedFrame received;
  std::uint32_t seen = 0;
  while (receive_within(robot, received, 200)) {
    const std::uint32_t node = received.frame.id >> 5;
    assert_true(node == 1 || node == 3);
    assert_int_equal(received.frame.length, 8);
    assert_true(received.age_s >= 0.0 && received.age_s < 1.0);
    ++seen;
  }
  assert_int_equal(seen, 2);
  // The unfiltered side gets neither its own frames back nor remote or extended frames.
  assert_false(receive_within(drives, received, 50));
  close(raw);
}

void error_frames_drive_the_bus_state(void**) {
  const std::string interface = dfcov::test::vcan_interface(0);
  SocketCanBus robot;
  assert_int_equal(robot.open(interface.c_str(), {}), 0);
  const int raw = raw_socket(interface);
  ReceivedFrame received;

  write_raw(raw, CAN_ERR_FLAG | CAN_ERR_CRTL, CAN_ERR_DLC, CAN_ERR_CRTL_TX_PASSIVE);
  assert_false(receive_within(robot, received, 100));  // consumed, not a data frame
  assert_int_equal(static_cast<int>(robot.health().state()), static_cast<int>(BusState::error_passive));

  // Bus-off: nothing can be sent, and whatever was queued is discarded as stale.
  write_raw(raw, CAN_ERR_FLAG | CAN_ERR_BUSOFF, CAN_ERR_DLC);
  assert_false(receive_within(robot, received, 100));
  assert_int_equal(static_cast<int>(robot.health().state()), static_cast<int>(BusState::bus_off));
  assert_int_equal(robot.send(set_input_vel(1, 1.0f)), static_cast<int>(Status::not_configured));
  assert_int_equal(robot.health().counters().bus_off_events, 1);

  write_raw(raw, CAN_ERR_FLAG | CAN_ERR_RESTARTED, CAN_ERR_DLC);
  assert_false(receive_within(robot, received, 100));
  assert_int_equal(static_cast<int>(robot.health().state()), static_cast<int>(BusState::error_active));
  assert_true(robot.health().take_restart_event());
  assert_false(robot.health().take_restart_event());
  assert_int_equal(robot.send(set_input_vel(1, 1.0f)), 0);
  close(raw);
}

void flooding_keeps_the_newest_set_point_per_axis(void**) {
  const std::string interface = dfcov::test::vcan_interface(1);
  // A 125 kbit/s token bucket with a small queue: the kernel refuses frames with ENOBUFS once
  // it is full, as a real controller's queue does on a busy bus.
  const std::string tc = "tc qdisc replace dev " + interface +
                         " root tbf rate 125kbit burst 256 limit 512 2>&1";
  assert_int_equal(std::system(tc.c_str()), 0);

  const std::uint8_t nodes[] = {4, 5};
  SocketCanBus robot;
  SocketCanBus listener;
  assert_int_equal(robot.open(interface.c_str(), {}), 0);
  assert_int_equal(listener.open(interface.c_str(), Span<const std::uint8_t>(nodes)), 0);

  // The listener is drained as it goes: a socket whose receive buffer fills drops the newest
  // frames, which would hide exactly what this test checks.
  float last[2] = {0.0f, 0.0f};
  ReceivedFrame received;
  // attempts = 0: only what has already arrived, without waiting (the flood must outpace the
  // token bucket, so the sending loop never sleeps).
  const auto drain = [&](int attempts) {
    while (attempts == 0 ? listener.receive(received) == ReceiveOutcome::frame
                         : receive_within(listener, received, attempts)) {
      Message m;
      assert_int_equal(dfcov::can::decode(received.frame, m), 0);
      last[m.node_id - 4] = m.input_velocity_revps;
    }
  };
  constexpr int kSetPoints = 3000;
  for (int i = 1; i <= kSetPoints; ++i) {
    // Every other pair as one batch: send_all queues exactly as send() does once the kernel refuses.
    if (i % 2 == 0) {
      const Frame pair[] = {set_input_vel(4, static_cast<float>(i)), set_input_vel(5, static_cast<float>(-i))};
      assert_int_equal(robot.send_all(Span<const Frame>(pair)), 0);
    } else {
      assert_int_equal(robot.send(set_input_vel(4, static_cast<float>(i))), 0);
      assert_int_equal(robot.send(set_input_vel(5, static_cast<float>(-i))), 0);
    }
    assert_true(robot.queue().size() <= 2);  // one slot per axis, however long the burst
    if (i % 32 == 0) drain(0);
  }
  assert_true(robot.counters().frames_queued > 0);  // the flood did reach ENOBUFS
  assert_true(robot.queue().replaced() > 0);
  for (int i = 0; i < 4000 && robot.flush() > 0; ++i) {
    usleep(500);
    drain(1);
  }
  assert_int_equal(robot.queue().size(), 0);
  assert_int_equal(robot.counters().send_errors, 0);
  drain(200);
  // The last frame each axis received carries its newest set-point.
  assert_true(last[0] == static_cast<float>(kSetPoints));
  assert_true(last[1] == static_cast<float>(-kSetPoints));
  std::system(("tc qdisc del dev " + interface + " root 2>/dev/null").c_str());
}

void batches_keep_their_order_both_ways(void**) {
  const std::string interface = dfcov::test::vcan_interface(0);
  SocketCanBus sender;
  SocketCanBus receiver;
  assert_int_equal(sender.open(interface.c_str(), {}), 0);
  assert_int_equal(receiver.open(interface.c_str(), {}), 0);
  // 40 frames, more than two batches each way, with one the bus must refuse in the middle.
  Frame frames[40];
  for (int i = 0; i < 40; ++i) frames[i] = set_input_vel(1, static_cast<float>(i));
  frames[17].id = 0x800;  // beyond 11 bits
  assert_int_equal(sender.send_all(Span<const Frame>(frames)), 1);
  assert_int_equal(sender.counters().frames_sent, 39);
  assert_int_equal(sender.counters().send_errors, 0);

  ReceivedFrame received;
  int next = 0;
  while (receive_within(receiver, received, 200)) {
    if (next == 17) ++next;
    Message m;
    assert_int_equal(dfcov::can::decode(received.frame, m), 0);
    assert_true(m.input_velocity_revps == static_cast<float>(next));
    assert_true(received.age_s >= 0.0 && received.age_s < 1.0);
    ++next;
  }
  assert_int_equal(next, 40);
  assert_int_equal(receiver.counters().frames_received, 39);
}

}  // namespace

int main() {
  const CMUnitTest tests[] = {
      cmocka_unit_test(unknown_interface_is_an_error),
      cmocka_unit_test(filters_pass_only_owned_nodes),
      cmocka_unit_test(error_frames_drive_the_bus_state),
      cmocka_unit_test(flooding_keeps_the_newest_set_point_per_axis),
      cmocka_unit_test(batches_keep_their_order_both_ways),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
