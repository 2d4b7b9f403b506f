// AxisDriver against a fake ODrive in simulated time: bring-up, streaming set-points, the three
// faults (error heartbeat, silence, bring-up timeout), estop, stop, clear errors and restart,
// and the rejection of foreign or non-finite input.
#include <vector>

#include "dfcov/drive/axis_driver.hpp"
#include "fake_drive.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Status;
using dfcov::can::CommandId;
using dfcov::can::Frame;
using dfcov::can::Message;
using dfcov::drive::AxisConfig;
using dfcov::drive::AxisDriver;
using dfcov::drive::AxisState;
using dfcov::drive::FaultReason;
using dfcov::drive::FrameOutbox;
using dfcov::test::FakeDrive;
namespace can = dfcov::can;

AxisConfig config_for(std::uint8_t node) {
  AxisConfig c;
  c.node_id = node;
  c.max_speed_revps = 5.0;
  return c;
}

// One axis, one fake drive, an ideal bus; 1 ms steps, poll every period_ms.
struct AxisBench {
  AxisDriver axis;
  FakeDrive drive{3};
  FrameOutbox outbox;
  long now_ms = 0;
  long period_ms = 20;
  bool polling = true;
  std::vector<std::vector<Message>> polls;  // what each poll sent

  AxisBench() { assert_status(axis.configure(config_for(3)), Status::ok); }
  double now_s() const { return static_cast<double>(now_ms) * 1e-3; }

  void step() {
    ++now_ms;
    const double t = now_s();
    std::vector<Frame> frames;
    drive.advance(t, frames);
    for (const Frame& f : frames) {
      Message m;
      assert_status(can::decode(f, m), Status::ok);
      assert_status(axis.on_message(m, t), Status::ok);
    }
    if (polling && now_ms % period_ms == 0) {
      assert_status(axis.poll(t, outbox), Status::ok);
      std::vector<Message> sent;
      for (const Frame& f : outbox) {
        Message m;
        assert_status(can::decode(f, m), Status::ok);
        sent.push_back(m);
        drive.receive(f, t);
      }
      polls.push_back(sent);
      outbox.clear();
    }
  }
  void run_for(double s) {
    const long end = now_ms + std::lround(s * 1e3);
    while (now_ms < end) step();
  }
  template <typename P>
  bool run_until(P&& p, double limit_s) {
    const long end = now_ms + std::lround(limit_s * 1e3);
    while (now_ms < end) {
      step();
      if (p()) return true;
    }
    return false;
  }
  void bring_up() {
    assert_status(axis.start(now_s()), Status::ok);
    assert_true(run_until([&] { return axis.running(); }, 1.0));
  }
};

void config_is_validated(void** /*state*/) {
  AxisConfig c = config_for(1);
  assert_status(dfcov::drive::validate(c), Status::ok);
  AxisConfig bad = c;
  bad.max_speed_revps = 0.0;  // the default: must be chosen
  assert_status(dfcov::drive::validate(AxisConfig{}), Status::invalid_argument);
  assert_status(dfcov::drive::validate(bad), Status::invalid_argument);
  bad = c;
  bad.node_id = 64;
  assert_status(dfcov::drive::validate(bad), Status::invalid_argument);
  bad = c;
  bad.heartbeat_timeout_s = std::nan("");
  assert_status(dfcov::drive::validate(bad), Status::not_finite);
  bad = c;
  bad.input_mode = 3;
  assert_status(dfcov::drive::validate(bad), Status::invalid_argument);
  bad = c;
  bad.input_mode = can::kInputModeVelocityRamp;
  assert_status(dfcov::drive::validate(bad), Status::ok);
  AxisDriver axis;
  FrameOutbox outbox;
  assert_status(axis.start(0.0), Status::not_configured);
  assert_status(axis.poll(0.0, outbox), Status::not_configured);
  assert_status(axis.configure(bad), Status::ok);
}

void bring_up_then_stream_setpoints(void** /*state*/) {
  AxisBench b;
  // Off: nothing is sent.
  b.run_for(0.1);
  for (const auto& sent : b.polls) assert_true(sent.empty());
  b.polls.clear();
  assert_status(b.axis.start(b.now_s()), Status::ok);
  assert_int_equal(static_cast<int>(b.axis.state()), static_cast<int>(AxisState::bringing_up));
  b.run_for(0.02);
  // The first bring-up poll: mode (velocity, passthrough), zero set-point, closed loop.
  assert_int_equal(b.polls.size(), 1);
  const std::vector<Message>& first = b.polls[0];
  assert_int_equal(first.size(), 3);
  assert_int_equal(static_cast<int>(first[0].command), static_cast<int>(CommandId::set_controller_mode));
  assert_int_equal(first[0].control_mode, can::kControlModeVelocity);
  assert_int_equal(first[0].input_mode, can::kInputModePassthrough);
  assert_int_equal(static_cast<int>(first[1].command), static_cast<int>(CommandId::set_input_vel));
  assert_true(first[1].input_velocity_revps == 0.0f);
  assert_int_equal(static_cast<int>(first[2].command), static_cast<int>(CommandId::set_axis_state));
  assert_int_equal(first[2].requested_state, can::kAxisStateClosedLoop);
  assert_int_equal(first[0].node_id, 3);
  // The fake is in closed loop now; the driver waits for the heartbeat that says so (≤ 0.1 s).
  assert_int_equal(b.drive.axis_state, can::kAxisStateClosedLoop);
  assert_true(b.run_until([&] { return b.axis.running(); }, 0.12));
  assert_int_equal(b.axis.counters().faults, 0);
  // Running: one Set_Input_Vel per poll, clamped to ±max_speed.
  b.polls.clear();
  assert_status(b.axis.set_velocity(2.0), Status::ok);
  b.run_for(0.2);
  assert_int_equal(b.polls.size(), 10);
  for (const auto& sent : b.polls) {
    assert_int_equal(sent.size(), 1);
    assert_int_equal(static_cast<int>(sent[0].command), static_cast<int>(CommandId::set_input_vel));
    assert_true(sent[0].input_velocity_revps == 2.0f);
    assert_true(sent[0].torque_feedforward_nm == 0.0f);
  }
  assert_status(b.axis.set_velocity(-50.0), Status::ok);
  b.run_for(0.02);
  assert_true(b.polls.back()[0].input_velocity_revps == -5.0f);
  assert_close(b.drive.velocity_revps(), -5.0, 0.0, 0.0);
  // The watchdog stays fed for as long as we poll.
  b.run_for(2.0);
  assert_true(b.axis.running());
  assert_int_equal(b.drive.axis_error, 0);
  // Feedback streams at 100 Hz and is fresh.
  assert_true(b.axis.counters().encoder_frames > 200);
  assert_true(b.axis.feedback_fresh(b.now_s()));
  assert_close(b.axis.feedback().velocity_revps, -5.0, 1e-6, 0.0);
  assert_true(b.axis.counters().heartbeats >= 20);
  // A set-point that is not a number stops the wheel.
  assert_status(b.axis.set_velocity(std::nan("")), Status::not_finite);
  b.run_for(0.02);
  assert_true(b.polls.back()[0].input_velocity_revps == 0.0f);
}

void bring_up_request_is_repeated_every_half_second(void** /*state*/) {
  AxisBench b;
  AxisConfig patient = config_for(3);
  patient.bringup_timeout_s = 5.0;
  assert_status(b.axis.configure(patient), Status::ok);
  b.drive.refuse_closed_loop = true;
  assert_status(b.axis.start(b.now_s()), Status::ok);
  b.run_for(1.9);
  assert_int_equal(static_cast<int>(b.axis.state()), static_cast<int>(AxisState::bringing_up));
  // Requests at 0.02, 0.52, 1.02, 1.52 s; a zero set-point on every poll in between.
  assert_int_equal(b.drive.count(CommandId::set_axis_state), 4);
  assert_int_equal(b.drive.count(CommandId::set_controller_mode), 4);
  assert_int_equal(b.drive.count(CommandId::set_input_vel), b.polls.size());
  for (const Message& m : b.drive.of(CommandId::set_input_vel)) assert_true(m.input_velocity_revps == 0.0f);
  // The drive finally accepts: the next request brings it up.
  b.drive.refuse_closed_loop = false;
  assert_true(b.run_until([&] { return b.axis.running(); }, 0.2));
}

void bring_up_times_out(void** /*state*/) {
  AxisBench b;
  b.drive.refuse_closed_loop = true;
  assert_status(b.axis.start(b.now_s()), Status::ok);
  b.run_for(2.0);  // the timeout is 2.0 s: not yet
  assert_int_equal(static_cast<int>(b.axis.state()), static_cast<int>(AxisState::bringing_up));
  b.run_for(0.02);
  assert_int_equal(static_cast<int>(b.axis.state()), static_cast<int>(AxisState::faulted));
  assert_int_equal(static_cast<int>(b.axis.fault_reason()), static_cast<int>(FaultReason::bringup_timeout));
  assert_int_equal(b.axis.counters().faults, 1);
  // A faulted axis is sent nothing, and start() does not revive it.
  b.polls.clear();
  const std::size_t received = b.drive.received.size();
  b.run_for(1.0);
  assert_int_equal(b.drive.received.size(), received);
  assert_status(b.axis.start(b.now_s()), Status::invalid_argument);
}

void error_heartbeat_faults_and_keeps_the_bits(void** /*state*/) {
  AxisBench b;
  b.bring_up();
  assert_status(b.axis.set_velocity(1.0), Status::ok);
  b.run_for(0.5);
  b.drive.raise_error(dfcov::test::kFakeDrvFault);
  assert_true(b.run_until([&] { return !b.axis.running(); }, 0.11));  // the next heartbeat
  assert_int_equal(static_cast<int>(b.axis.state()), static_cast<int>(AxisState::faulted));
  assert_int_equal(static_cast<int>(b.axis.fault_reason()), static_cast<int>(FaultReason::drive_error));
  assert_int_equal(b.axis.fault_axis_error(), dfcov::test::kFakeDrvFault);
  assert_true(b.axis.velocity_setpoint_revps() == 0.0);
  const std::size_t received = b.drive.received.size();
  b.run_for(1.0);
  assert_int_equal(b.drive.received.size(), received);  // nothing while faulted
  // Clear errors and restart: Clear_Errors first, then the bring-up sequence.
  assert_status(b.axis.clear_errors_and_restart(b.now_s()), Status::ok);
  assert_true(b.run_until([&] { return b.axis.running(); }, 0.5));
  assert_int_equal(static_cast<int>(b.drive.received[received].command), static_cast<int>(CommandId::clear_errors));
  assert_int_equal(static_cast<int>(b.drive.received[received + 1].command),
                   static_cast<int>(CommandId::set_controller_mode));
  assert_int_equal(b.drive.count(CommandId::clear_errors), 1);
  assert_int_equal(b.axis.fault_axis_error(), 0);
  assert_int_equal(static_cast<int>(b.axis.fault_reason()), static_cast<int>(FaultReason::none));
}

void a_drive_that_is_not_closed_loop_is_a_fault(void** /*state*/) {
  AxisBench b;
  b.bring_up();
  // Somebody else put the axis in idle (no error bits): the drive no longer follows us.
  b.drive.axis_state = static_cast<std::uint8_t>(can::kAxisStateIdle);
  assert_true(b.run_until([&] { return !b.axis.running(); }, 0.11));
  assert_int_equal(static_cast<int>(b.axis.fault_reason()), static_cast<int>(FaultReason::drive_error));
  assert_int_equal(b.axis.last_reported_state(), can::kAxisStateIdle);
}

void silence_is_detected_after_the_heartbeat_timeout(void** /*state*/) {
  AxisBench b;
  b.period_ms = 10;
  b.bring_up();
  b.run_for(0.5);
  // The last heartbeat the driver sees arrives at the next multiple of 0.1 s; then silence.
  assert_true(b.run_until([&] { return b.now_ms % 100 == 0; }, 0.2));
  const long last_heartbeat_ms = b.now_ms;
  b.drive.silent = true;
  // Not before heartbeat_timeout_s (0.35 s) of silence, and at the first poll after it.
  assert_false(b.run_until([&] { return !b.axis.running(); }, 0.34));
  assert_true(b.run_until([&] { return !b.axis.running(); }, 0.02));
  assert_int_equal(static_cast<int>(b.axis.state()), static_cast<int>(AxisState::faulted));
  assert_int_equal(static_cast<int>(b.axis.fault_reason()), static_cast<int>(FaultReason::drive_silent));
  const long silent_ms = b.now_ms - last_heartbeat_ms;
  assert_true(silent_ms == 350 || silent_ms == 360);
  assert_int_equal(b.axis.counters().faults, 1);
  // Encoder feedback went stale long before (0.1 s).
  assert_false(b.axis.feedback_fresh(b.now_s()));
}

void starved_watchdog_is_reported_by_the_drive(void** /*state*/) {
  AxisBench b;
  b.bring_up();
  b.polling = false;  // the control loop hangs: the drive's watchdog stops the motor
  assert_true(b.run_until([&] { return !b.axis.running(); }, 0.5));
  assert_int_equal(static_cast<int>(b.axis.fault_reason()), static_cast<int>(FaultReason::drive_error));
  assert_int_equal(b.axis.fault_axis_error(), can::kAxisErrorWatchdogExpired);
}

void estop_is_sent_once_and_sticks(void** /*state*/) {
  AxisBench b;
  b.bring_up();
  assert_status(b.axis.set_velocity(3.0), Status::ok);
  b.run_for(0.1);
  assert_status(b.axis.estop(b.now_s()), Status::ok);
  assert_status(b.axis.estop(b.now_s()), Status::ok);  // a second request sends nothing more
  assert_int_equal(static_cast<int>(b.axis.state()), static_cast<int>(AxisState::estopped));
  b.run_for(1.0);
  assert_int_equal(b.drive.count(CommandId::estop), 1);
  assert_int_equal(static_cast<int>(b.drive.received.back().command), static_cast<int>(CommandId::estop));
  assert_true(b.drive.axis_error & dfcov::test::kFakeEstopRequested);
  assert_status(b.axis.estop(b.now_s()), Status::ok);
  assert_status(b.axis.start(b.now_s()), Status::invalid_argument);  // sticky
  b.run_for(0.5);
  assert_int_equal(b.drive.count(CommandId::estop), 1);
  assert_int_equal(static_cast<int>(b.axis.state()), static_cast<int>(AxisState::estopped));
  // Restart clears the drive's estop error and brings it back.
  assert_status(b.axis.clear_errors_and_restart(b.now_s()), Status::ok);
  assert_true(b.run_until([&] { return b.axis.running(); }, 0.5));
  assert_int_equal(b.drive.axis_error, 0);
}

void estop_waits_for_room_in_the_outbox(void** /*state*/) {
  AxisDriver axis;
  assert_status(axis.configure(config_for(5)), Status::ok);
  FrameOutbox outbox;
  Frame filler;
  while (!outbox.full()) assert_status(outbox.push(filler), Status::ok);
  assert_status(axis.estop(0.0), Status::ok);
  assert_status(axis.poll(0.01, outbox), Status::capacity_exceeded);
  outbox.clear();
  assert_status(axis.poll(0.02, outbox), Status::ok);
  assert_int_equal(outbox.size(), 1);
  assert_int_equal(outbox.frames()[0].id, can::frame_id(5, CommandId::estop));
  outbox.clear();
  assert_status(axis.poll(0.03, outbox), Status::ok);
  assert_true(outbox.empty());
}

void stop_sends_zero_then_idle(void** /*state*/) {
  AxisBench b;
  b.bring_up();
  assert_status(b.axis.set_velocity(2.0), Status::ok);
  b.run_for(0.1);
  const std::size_t before = b.drive.received.size();
  assert_status(b.axis.stop(b.now_s()), Status::ok);
  assert_int_equal(static_cast<int>(b.axis.state()), static_cast<int>(AxisState::off));
  b.run_for(0.5);
  assert_int_equal(b.drive.received.size(), before + 2);
  assert_int_equal(static_cast<int>(b.drive.received[before].command), static_cast<int>(CommandId::set_input_vel));
  assert_true(b.drive.received[before].input_velocity_revps == 0.0f);
  assert_int_equal(static_cast<int>(b.drive.received[before + 1].command),
                   static_cast<int>(CommandId::set_axis_state));
  assert_int_equal(b.drive.received[before + 1].requested_state, can::kAxisStateIdle);
  assert_int_equal(b.drive.axis_state, can::kAxisStateIdle);
  // Off is not a fault, and start() works again from off.
  assert_int_equal(b.axis.counters().faults, 0);
  b.bring_up();
}

void foreign_and_non_finite_input_is_rejected(void** /*state*/) {
  AxisDriver axis;
  assert_status(axis.configure(config_for(7)), Status::ok);
  Message enc;
  enc.node_id = 8;
  enc.command = CommandId::get_encoder_estimates;
  enc.position_rev = 1.0f;
  assert_status(axis.on_message(enc, 0.0), Status::unknown_id);
  enc.node_id = 7;
  enc.position_rev = std::nanf("");
  assert_status(axis.on_message(enc, 0.0), Status::not_finite);
  enc.position_rev = 1.0f;
  enc.velocity_revps = INFINITY;
  assert_status(axis.on_message(enc, 0.0), Status::not_finite);
  enc.velocity_revps = 0.5f;
  assert_status(axis.on_message(enc, std::nan("")), Status::not_finite);
  assert_int_equal(axis.counters().rejected, 4);
  assert_false(axis.has_feedback());
  assert_false(axis.feedback_fresh(0.0));
  assert_status(axis.on_message(enc, 1.0), Status::ok);
  assert_true(axis.feedback_fresh(1.09));
  assert_false(axis.feedback_fresh(1.11));
  assert_close(axis.feedback().position_rev, 1.0, 0.0, 0.0);
  assert_close(axis.feedback().velocity_revps, 0.5, 0.0, 0.0);
  // Commands to the drive seen on the bus are ignored, not acted on.
  Message vel;
  vel.node_id = 7;
  vel.command = CommandId::set_input_vel;
  assert_status(axis.on_message(vel, 1.0), Status::ok);
  assert_int_equal(axis.counters().ignored, 1);
  // A heartbeat of another node cannot bring this axis up.
  assert_status(axis.start(1.0), Status::ok);
  FrameOutbox outbox;
  assert_status(axis.poll(1.0, outbox), Status::ok);
  Message hb;
  hb.node_id = 6;
  hb.command = CommandId::heartbeat;
  hb.axis_state = static_cast<std::uint8_t>(can::kAxisStateClosedLoop);
  assert_status(axis.on_message(hb, 1.01), Status::unknown_id);
  assert_false(axis.running());
  hb.node_id = 7;
  assert_status(axis.on_message(hb, 1.01), Status::ok);
  assert_true(axis.running());
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(config_is_validated),
      cmocka_unit_test(bring_up_then_stream_setpoints),
      cmocka_unit_test(bring_up_request_is_repeated_every_half_second),
      cmocka_unit_test(bring_up_times_out),
      cmocka_unit_test(error_heartbeat_faults_and_keeps_the_bits),
      cmocka_unit_test(a_drive_that_is_not_closed_loop_is_a_fault),
      cmocka_unit_test(silence_is_detected_after_the_heartbeat_timeout),
      cmocka_unit_test(starved_watchdog_is_reported_by_the_drive),
      cmocka_unit_test(estop_is_sent_once_and_sticks),
      cmocka_unit_test(estop_waits_for_room_in_the_outbox),
      cmocka_unit_test(stop_sends_zero_then_idle),
      cmocka_unit_test(foreign_and_non_finite_input_is_rejected),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
