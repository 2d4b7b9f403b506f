// FrameOutbox: a full outbox drops and counts instead of growing; messages are encoded with the
// codec (checked against SYSTEM.md's known vector).
#include "dfcov/drive/frame_outbox.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Status;
using dfcov::can::CommandId;
using dfcov::can::Frame;
using dfcov::can::Message;
using dfcov::drive::FrameOutbox;

void overflow_is_refused_and_counted(void** /*state*/) {
  FrameOutbox outbox;
  for (std::size_t i = 0; i < FrameOutbox::capacity(); ++i) {
    Frame f;
    f.id = static_cast<std::uint32_t>(i);
    assert_status(outbox.push(f), Status::ok);
  }
  assert_true(outbox.full());
  Frame extra;
  extra.id = 0x7FF;
  assert_status(outbox.push(extra), Status::capacity_exceeded);
  assert_status(outbox.push(extra), Status::capacity_exceeded);
  assert_int_equal(outbox.dropped(), 2);
  assert_int_equal(outbox.size(), FrameOutbox::capacity());
  // Nothing was overwritten: the frames are the first ones, in order.
  std::uint32_t expected_id = 0;
  for (const Frame& f : outbox) assert_int_equal(f.id, expected_id++);
  assert_int_equal(outbox.frames().size(), FrameOutbox::capacity());
  // clear() empties it for the next poll; the drop count is a lifetime counter.
  outbox.clear();
  assert_true(outbox.empty());
  assert_status(outbox.push(extra), Status::ok);
  assert_int_equal(outbox.dropped(), 2);
}

void messages_are_encoded(void** /*state*/) {
  FrameOutbox outbox;
  Message m;
  m.node_id = 1;
  m.command = CommandId::set_input_vel;
  m.input_velocity_revps = -2.5f;
  m.torque_feedforward_nm = 0.25f;
  assert_status(outbox.push(m), Status::ok);
  assert_int_equal(outbox.size(), 1);
  const Frame& f = outbox.frames()[0];
  assert_int_equal(f.id, 0x02D);
  assert_int_equal(f.length, 8);
  const std::uint8_t expected[8] = {0x00, 0x00, 0x20, 0xc0, 0x00, 0x00, 0x80, 0x3e};
  assert_memory_equal(f.data.data(), expected, 8);
  // A message the codec refuses is not queued and is not a drop.
  m.input_velocity_revps = std::nanf("");
  assert_status(outbox.push(m), Status::not_finite);
  m.input_velocity_revps = 1.0f;
  m.node_id = 64;
  assert_status(outbox.push(m), Status::out_of_range);
  assert_int_equal(outbox.size(), 1);
  assert_int_equal(outbox.dropped(), 0);
}

Frame frame_with_id(std::uint32_t id) {
  Frame f;
  f.id = id;
  return f;
}

void urgent_frames_go_first_and_replace_setpoints(void** /*state*/) {
  using dfcov::can::frame_id;
  FrameOutbox outbox;
  assert_status(outbox.push(frame_with_id(frame_id(1, CommandId::set_input_vel))), Status::ok);
  assert_status(outbox.push(frame_with_id(frame_id(2, CommandId::set_input_vel))), Status::ok);
  assert_status(outbox.push(frame_with_id(frame_id(2, CommandId::set_controller_mode))), Status::ok);
  assert_status(outbox.push(frame_with_id(frame_id(2, CommandId::set_input_torque))), Status::ok);
  assert_status(outbox.push_urgent(frame_with_id(frame_id(2, CommandId::estop))), Status::ok);
  assert_status(outbox.push_urgent(frame_with_id(frame_id(3, CommandId::set_axis_state))), Status::ok);
  // Urgent first in their order; node 2's two set-points gone; the rest in order.
  const std::uint32_t expected[] = {frame_id(2, CommandId::estop), frame_id(3, CommandId::set_axis_state),
                                    frame_id(1, CommandId::set_input_vel), frame_id(2, CommandId::set_controller_mode)};
  assert_int_equal(outbox.size(), 4);
  for (std::size_t i = 0; i < 4; ++i) assert_int_equal(outbox.frames()[i].id, expected[i]);
  assert_int_equal(outbox.urgent_count(), 2);
  assert_int_equal(outbox.superseded(), 2);
  assert_int_equal(outbox.dropped(), 0);
  // An ordinary frame pushed later stays behind the urgent ones.
  assert_status(outbox.push(frame_with_id(frame_id(4, CommandId::set_input_vel))), Status::ok);
  assert_int_equal(outbox.frames()[4].id, frame_id(4, CommandId::set_input_vel));
  // Full: an urgent frame displaces the newest ordinary set-point; with none left it is refused.
  while (!outbox.full()) assert_status(outbox.push(frame_with_id(frame_id(5, CommandId::clear_errors))), Status::ok);
  assert_status(outbox.push_urgent(frame_with_id(frame_id(6, CommandId::estop))), Status::ok);
  assert_int_equal(outbox.dropped(), 1);
  assert_int_equal(outbox.frames()[2].id, frame_id(6, CommandId::estop));
  assert_status(outbox.push_urgent(frame_with_id(frame_id(7, CommandId::estop))), Status::ok);  // node 1's goes
  assert_status(outbox.push_urgent(frame_with_id(frame_id(8, CommandId::estop))), Status::capacity_exceeded);
  assert_int_equal(outbox.dropped(), 3);
  assert_int_equal(outbox.size(), FrameOutbox::capacity());
  for (const Frame& f : outbox) {
    assert_false((f.id & 0x1F) == static_cast<std::uint32_t>(CommandId::set_input_vel));
  }
  // clear() resets the urgent part too.
  outbox.clear();
  assert_int_equal(outbox.urgent_count(), 0);
  Message m;
  m.node_id = 1;
  m.command = CommandId::estop;
  assert_status(outbox.push_urgent(m), Status::ok);
  m.command = CommandId::set_input_vel;
  m.input_velocity_revps = std::nanf("");
  assert_status(outbox.push_urgent(m), Status::not_finite);
  assert_int_equal(outbox.size(), 1);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(overflow_is_refused_and_counted),
      cmocka_unit_test(messages_are_encoded),
      cmocka_unit_test(urgent_frames_go_first_and_replace_setpoints),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
