// The socket-free half of the CAN bus: the bounded transmit queue (newest frame per id wins,
// order of first arrival kept, oldest dropped when full) and the bus state from error frames.
#include <linux/can/error.h>

#include "dfcov/can_bus/bus_health.hpp"
#include "dfcov/can_bus/tx_queue.hpp"
#include "dfcov_test.hpp"

using dfcov::can::Frame;
using namespace dfcov::can_bus;

namespace {

Frame frame(std::uint32_t id, std::uint8_t value) {
  Frame f;
  f.id = id;
  f.length = 1;
  f.data[0] = value;
  return f;
}

void newest_frame_per_id_replaces_in_place(void**) {
  TxQueue queue;
  queue.push(frame(0x2D, 1));
  queue.push(frame(0x4D, 2));
  queue.push(frame(0x2D, 3));  // newer set-point for the first axis: same slot, same turn
  assert_int_equal(queue.size(), 2);
  assert_int_equal(queue.replaced(), 1);
  assert_int_equal(queue.front().id, 0x2D);
  assert_int_equal(queue.front().data[0], 3);
  queue.pop();
  assert_int_equal(queue.front().id, 0x4D);
  assert_int_equal(queue.front().data[0], 2);
  queue.pop();
  assert_true(queue.empty());
  queue.pop();  // popping an empty queue is harmless
  assert_true(queue.empty());
}

void a_full_queue_drops_its_oldest_frame(void**) {
  TxQueue queue;
  // Ids whose command bits are odd: none of them is an Estop (command 0x02), which never drops.
  const auto id_of = [](std::uint32_t k) { return 0x400 + 4 * k + 1; };
  for (std::uint32_t k = 0; k < kTxQueueCapacity + 3; ++k) queue.push(frame(id_of(k), 0));
  assert_int_equal(queue.size(), kTxQueueCapacity);
  assert_int_equal(queue.dropped(), 3);
  assert_int_equal(queue.front().id, id_of(3));
  // Wrap-around keeps the order.
  for (std::uint32_t k = 3; k < kTxQueueCapacity + 3; ++k) {
    assert_int_equal(queue.front().id, id_of(k));
    queue.pop();
  }
  assert_true(queue.empty());
}

// An Estop (node 1: id 0x022) never waits behind set-points: it goes first, and node 1's queued
// Set_Input_Vel (0x02D) and Set_Input_Torque (0x02E) leave with it; node 2's frames stay in order.
void an_estop_goes_first_and_takes_its_nodes_set_points(void**) {
  TxQueue queue;
  queue.push(frame(0x4D, 1));  // node 2 Set_Input_Vel
  queue.push(frame(0x2D, 2));  // node 1 Set_Input_Vel
  queue.push(frame(0x27, 3));  // node 1 Set_Axis_State: kept
  queue.push(frame(0x2E, 4));  // node 1 Set_Input_Torque
  queue.push(frame(0x22, 0));  // node 1 Estop
  assert_int_equal(queue.size(), 3);
  const std::uint32_t expected[] = {0x22, 0x4D, 0x27};
  for (std::uint32_t id : expected) {
    assert_int_equal(queue.front().id, id);
    queue.pop();
  }
  // In a full queue the Estop still gets in, at the front.
  for (std::uint32_t k = 0; k < kTxQueueCapacity; ++k) queue.push(frame(0x400 + 4 * k + 1, 0));
  queue.push(frame(0x42, 0));  // node 2 Estop
  assert_int_equal(queue.size(), kTxQueueCapacity);
  assert_int_equal(queue.front().id, 0x42);
}

std::array<std::uint8_t, 8> crtl(std::uint8_t bits) {
  std::array<std::uint8_t, 8> data{};
  data[1] = bits;
  return data;
}

void error_frames_set_the_worst_reported_state(void**) {
  BusHealth health;
  assert_int_equal(static_cast<int>(health.state()), static_cast<int>(BusState::error_active));
  health.on_error_frame(CAN_ERR_CRTL, crtl(CAN_ERR_CRTL_RX_WARNING));
  assert_int_equal(static_cast<int>(health.state()), static_cast<int>(BusState::error_warning));
  health.on_error_frame(CAN_ERR_CRTL, crtl(CAN_ERR_CRTL_TX_WARNING | CAN_ERR_CRTL_TX_PASSIVE));
  assert_int_equal(static_cast<int>(health.state()), static_cast<int>(BusState::error_passive));
  health.on_error_frame(CAN_ERR_CRTL, crtl(CAN_ERR_CRTL_ACTIVE));
  assert_int_equal(static_cast<int>(health.state()), static_cast<int>(BusState::error_active));
  assert_true(health.can_transmit());
  assert_false(health.take_restart_event());  // no bus-off happened
}

void bus_off_is_left_only_through_a_restart(void**) {
  BusHealth health;
  health.on_error_frame(CAN_ERR_BUSOFF, {});
  health.on_error_frame(CAN_ERR_BUSOFF, {});  // the same event reported twice counts once
  assert_int_equal(static_cast<int>(health.state()), static_cast<int>(BusState::bus_off));
  assert_false(health.can_transmit());
  assert_int_equal(health.counters().bus_off_events, 1);
  health.on_error_frame(CAN_ERR_CRTL, crtl(CAN_ERR_CRTL_ACTIVE));  // not a way out
  assert_int_equal(static_cast<int>(health.state()), static_cast<int>(BusState::bus_off));
  health.on_error_frame(CAN_ERR_RESTARTED, {});
  assert_int_equal(static_cast<int>(health.state()), static_cast<int>(BusState::error_active));
  assert_true(health.take_restart_event());
  assert_false(health.take_restart_event());
}

void error_classes_are_counted(void**) {
  BusHealth health;
  health.on_error_frame(CAN_ERR_ACK | CAN_ERR_TX_TIMEOUT, {});
  health.on_error_frame(CAN_ERR_PROT, {});
  health.on_error_frame(CAN_ERR_CRTL, crtl(CAN_ERR_CRTL_RX_OVERFLOW));
  const BusErrorCounters& c = health.counters();
  assert_int_equal(c.error_frames, 3);
  assert_int_equal(c.no_acks, 1);
  assert_int_equal(c.tx_timeouts, 1);
  assert_int_equal(c.protocol_violations, 1);
  assert_int_equal(c.rx_overflows, 1);
  assert_int_equal(static_cast<int>(health.state()), static_cast<int>(BusState::error_active));
  assert_string_equal(bus_state_name(BusState::bus_off), "bus_off");
}

}  // namespace

int main() {
  const CMUnitTest tests[] = {
      cmocka_unit_test(newest_frame_per_id_replaces_in_place),
      cmocka_unit_test(a_full_queue_drops_its_oldest_frame),
      cmocka_unit_test(an_estop_goes_first_and_takes_its_nodes_set_points),
      cmocka_unit_test(error_frames_set_the_worst_reported_state),
      cmocka_unit_test(bus_off_is_left_only_through_a_restart),
      cmocka_unit_test(error_classes_are_counted),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
