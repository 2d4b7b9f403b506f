// The transmit queue (firmware/can) with the frames of the drive's watchdog step: four endpoint
// accesses of one node share a CAN id, and all four must reach the drive, in order, even when
// the kernel's queue is full; a newer access of the same kind to the same endpoint supersedes.
#include "dfcov/can_bus/tx_queue.hpp"
#include "dfcov/drive/odrive_sdo.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::can::Frame;
using dfcov::drive::SdoMessage;
using dfcov::drive::SdoOpcode;

Frame access(std::uint8_t node, SdoOpcode opcode, std::uint16_t endpoint, std::uint32_t value) {
  SdoMessage m;
  m.node_id = node;
  m.opcode = opcode;
  m.endpoint_id = endpoint;
  m.value = value;
  Frame f;
  assert_int_equal(static_cast<int>(dfcov::drive::encode_sdo(m, f)), 0);
  return f;
}

void the_watchdog_step_survives_a_full_kernel_queue(void**) {
  using dfcov::drive::kEndpointEnableWatchdog;
  using dfcov::drive::kEndpointWatchdogTimeout;
  dfcov::can_bus::TxQueue queue;
  const Frame frames[] = {
      access(3, SdoOpcode::write, kEndpointWatchdogTimeout, dfcov::drive::sdo_value_of(0.25f)),
      access(3, SdoOpcode::write, kEndpointEnableWatchdog, 1),
      access(3, SdoOpcode::read, kEndpointWatchdogTimeout, 0),
      access(3, SdoOpcode::read, kEndpointEnableWatchdog, 0),
  };
  for (const Frame& f : frames) queue.push(f);
  assert_int_equal(queue.size(), 4);
  assert_int_equal(queue.replaced(), 0);
  // The resend half a second later finds them still queued: each replaces its own twin.
  for (const Frame& f : frames) queue.push(f);
  assert_int_equal(queue.size(), 4);
  assert_int_equal(queue.replaced(), 4);
  for (const Frame& f : frames) {
    assert_int_equal(queue.front().id, f.id);
    for (std::size_t i = 0; i < 8; ++i) assert_int_equal(queue.front().data[i], f.data[i]);
    queue.pop();
  }
  // A newer write to the same endpoint is the newest intent: it replaces the older value.
  queue.push(access(3, SdoOpcode::write, kEndpointWatchdogTimeout, dfcov::drive::sdo_value_of(0.25f)));
  queue.push(access(3, SdoOpcode::write, kEndpointWatchdogTimeout, dfcov::drive::sdo_value_of(0.5f)));
  assert_int_equal(queue.size(), 1);
  assert_true(dfcov::drive::sdo_float_of(static_cast<std::uint32_t>(queue.front().data[4] | (queue.front().data[5] << 8) |
                                                                    (queue.front().data[6] << 16) |
                                                                    (static_cast<std::uint32_t>(queue.front().data[7]) << 24))) ==
              0.5f);
  // Other commands keep newest-per-id: two set-points of one node are one slot.
  Frame vel;
  vel.id = (3u << 5) | 0x0Du;
  vel.length = 8;
  queue.push(vel);
  vel.data[0] = 1;
  queue.push(vel);
  assert_int_equal(queue.size(), 2);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {cmocka_unit_test(the_watchdog_step_survives_a_full_kernel_queue)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
