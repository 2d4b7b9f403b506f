// AxisDriver against a fake ODrive in simulated time: bring-up, streaming set-points, the four
// faults (error heartbeat, silence, stale encoder estimates, bring-up timeout), estop, stop,
// clear errors and restart, the fail-safe stop sequence (zero, then idle, every
// stop_resend_period_s to every unhealthy axis), and the rejection of foreign or non-finite input.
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
using dfcov::drive::SdoMessage;
using dfcov::drive::SdoOpcode;
using dfcov::test::FakeDrive;
using dfcov::test::is_stop_sequence;
namespace can = dfcov::can;

AxisConfig config_for(std::uint8_t node) {
  AxisConfig c;
  c.node_id = node;
  c.max_speed_revps = 5.0;
  // These tests watch faulted axes for longer than the first recovery delay; recovery has its
  // own tests, which configure it.
  c.recovery_max_attempts = 0;
  return c;
}

// A poll that sent exactly the stop sequence (and nothing else) to node 3.
bool only_stop_sequence(const std::vector<Message>& sent) {
  return sent.size() == 2 && is_stop_sequence(sent[0], sent[1], 3);
}

// One axis, one fake drive, an ideal bus; 1 ms steps, poll every period_ms.
struct AxisBench {
  AxisDriver axis;
  FakeDrive drive{3};
  FrameOutbox outbox;
  long now_ms = 0;
  long period_ms = 20;
  bool polling = true;
  std::vector<std::vector<Message>> polls;  // what each poll sent (endpoint accesses apart)
  std::vector<std::vector<SdoMessage>> endpoint_polls;  // ... and the endpoint accesses

  AxisBench() { assert_status(axis.configure(config_for(3)), Status::ok); }
  double now_s() const { return static_cast<double>(now_ms) * 1e-3; }

  void step() {
    ++now_ms;
    const double t = now_s();
    std::vector<Frame> frames;
    drive.advance(t, frames);
    for (const Frame& f : frames) {
      if (dfcov::drive::is_sdo_frame(f)) {
        SdoMessage answer;
        assert_status(dfcov::drive::decode_sdo(f, answer), Status::ok);
        assert_status(axis.on_sdo(answer, t), Status::ok);
        continue;
      }
      Message m;
      assert_status(can::decode(f, m), Status::ok);
      assert_status(axis.on_message(m, t), Status::ok);
    }
    if (polling && now_ms % period_ms == 0) {
      assert_status(axis.poll(t, outbox), Status::ok);
      std::vector<Message> sent;
      std::vector<SdoMessage> sent_endpoints;
      for (const Frame& f : outbox) {
        if (dfcov::drive::is_sdo_frame(f)) {
          SdoMessage request;
          assert_status(dfcov::drive::decode_sdo(f, request), Status::ok);
          sent_endpoints.push_back(request);
        } else {
          Message m;
          assert_status(can::decode(f, m), Status::ok);
          sent.push_back(m);
        }
        drive.receive(f, t);
      }
      polls.push_back(sent);
      endpoint_polls.push_back(sent_endpoints);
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
  // The first poll at or after now (the step that just ran may have polled already).
  const std::vector<Message>& next_poll() {
    if (now_ms % period_ms != 0) run_until([&] { return now_ms % period_ms == 0; }, 1.0);
    return polls.back();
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
  b.endpoint_polls.clear();
  assert_status(b.axis.start(b.now_s()), Status::ok);
  assert_int_equal(static_cast<int>(b.axis.state()), static_cast<int>(AxisState::bringing_up));
  b.run_for(0.02);
  // The first bring-up poll configures the drive's watchdog (timeout first, then the enable
  // flag), reads both back, and sends a zero set-point: no closed loop yet.
  assert_int_equal(b.polls.size(), 1);
  const std::vector<SdoMessage>& watchdog = b.endpoint_polls[0];
  assert_int_equal(watchdog.size(), 4);
  assert_int_equal(static_cast<int>(watchdog[0].opcode), static_cast<int>(SdoOpcode::write));
  assert_int_equal(watchdog[0].endpoint_id, dfcov::drive::kEndpointWatchdogTimeout);
  assert_true(dfcov::drive::sdo_float_of(watchdog[0].value) == 0.25f);
  assert_int_equal(static_cast<int>(watchdog[1].opcode), static_cast<int>(SdoOpcode::write));
  assert_int_equal(watchdog[1].endpoint_id, dfcov::drive::kEndpointEnableWatchdog);
  assert_int_equal(watchdog[1].value, 1);
  assert_int_equal(static_cast<int>(watchdog[2].opcode), static_cast<int>(SdoOpcode::read));
  assert_int_equal(watchdog[2].endpoint_id, dfcov::drive::kEndpointWatchdogTimeout);
  assert_int_equal(static_cast<int>(watchdog[3].opcode), static_cast<int>(SdoOpcode::read));
  assert_int_equal(watchdog[3].endpoint_id, dfcov::drive::kEndpointEnableWatchdog);
  assert_int_equal(b.polls[0].size(), 1);
  assert_int_equal(static_cast<int>(b.polls[0][0].command), static_cast<int>(CommandId::set_input_vel));
  assert_true(b.polls[0][0].input_velocity_revps == 0.0f);
  assert_true(b.drive.watchdog_enabled);
  assert_false(b.axis.watchdog_ready());
  // The answers came back a millisecond later; the next poll asks for mode (velocity,
  // passthrough), a zero set-point and closed loop, and configures nothing more.
  b.run_for(0.02);
  assert_true(b.axis.watchdog_ready());
  assert_int_equal(b.axis.counters().sdo_replies, 2);
  assert_int_equal(b.polls.size(), 2);
  assert_true(b.endpoint_polls[1].empty());
  const std::vector<Message>& first = b.polls[1];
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
  // Requests at 0.04, 0.54, 1.04, 1.54 s (the watchdog was confirmed after the first poll);
  // a zero set-point on every poll in between.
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
  // The poll that found the timeout told the drive to stop: zero, then idle.
  assert_true(only_stop_sequence(b.polls.back()));
  // A faulted axis gets that stop sequence every 0.1 s (every fifth 20 ms poll) and nothing
  // else, and start() does not revive it.
  b.polls.clear();
  b.run_for(1.0);
  assert_int_equal(b.polls.size(), 50);
  for (std::size_t i = 0; i < b.polls.size(); ++i) {
    if (i % 5 == 4) {
      assert_true(only_stop_sequence(b.polls[i]));
    } else {
      assert_true(b.polls[i].empty());
    }
  }
  assert_int_equal(b.axis.counters().stop_sequences, 11);
  assert_int_equal(b.drive.axis_state, can::kAxisStateIdle);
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
  // The first poll after the fault sends zero and idle; then every 0.1 s, nothing else.
  assert_true(only_stop_sequence(b.next_poll()));
  const std::size_t before = b.drive.received.size();
  b.run_for(1.0);
  assert_int_equal(b.drive.received.size(), before + 2 * 10);
  for (std::size_t i = before; i < b.drive.received.size(); i += 2) {
    assert_true(is_stop_sequence(b.drive.received[i], b.drive.received[i + 1], 3));
  }
  assert_int_equal(static_cast<int>(b.axis.fault_reason()), static_cast<int>(FaultReason::drive_error));
  assert_int_equal(b.axis.fault_axis_error(), dfcov::test::kFakeDrvFault);
  const std::size_t received = b.drive.received.size();
  // Clear errors and restart: Clear_Errors first, then the bring-up sequence.
  assert_status(b.axis.clear_errors_and_restart(b.now_s()), Status::ok);
  assert_true(b.run_until([&] { return b.axis.running(); }, 0.5));
  // (Between the two, the watchdog is configured again with a zero set-point.)
  assert_int_equal(static_cast<int>(b.drive.received[received].command), static_cast<int>(CommandId::clear_errors));
  assert_int_equal(static_cast<int>(b.drive.received[received + 1].command), static_cast<int>(CommandId::set_input_vel));
  assert_int_equal(static_cast<int>(b.drive.received[received + 2].command),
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
  // The poll that found the silence sent zero and idle instead of the set-point (a drive that
  // only lost its transmitter still hears them).
  assert_true(only_stop_sequence(b.polls.back()));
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
  const std::size_t before = b.drive.received.size();
  b.run_for(1.0);
  assert_int_equal(b.drive.count(CommandId::estop), 1);
  // Estop first, then the stop sequence, repeated every 0.1 s (Estop itself is sent once).
  assert_int_equal(b.drive.received.size(), before + 1 + 2 * 10);
  assert_int_equal(static_cast<int>(b.drive.received[before].command), static_cast<int>(CommandId::estop));
  for (std::size_t i = before + 1; i < b.drive.received.size(); i += 2) {
    assert_true(is_stop_sequence(b.drive.received[i], b.drive.received[i + 1], 3));
  }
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
  assert_int_equal(outbox.size(), 3);
  assert_int_equal(outbox.frames()[0].id, can::frame_id(5, CommandId::estop));
  assert_int_equal(outbox.frames()[0].length, 0);
  assert_true(is_stop_sequence(outbox.frames()[1], outbox.frames()[2], 5));
  outbox.clear();
  assert_status(axis.poll(0.03, outbox), Status::ok);
  assert_true(outbox.empty());  // the stop sequence is due again at 0.12 s
  assert_status(axis.poll(0.119, outbox), Status::ok);
  assert_true(outbox.empty());
  assert_status(axis.poll(0.12, outbox), Status::ok);
  assert_int_equal(outbox.size(), 2);
  assert_true(is_stop_sequence(outbox.frames()[0], outbox.frames()[1], 5));
}

void estop_goes_ahead_of_queued_setpoints(void** /*state*/) {
  // Set-points still in the outbox (this axis's and others') when the estop is polled: the
  // Estop and the stop sequence go first, this node's set-point is gone, and in a full
  // outbox they displace other set-points instead of waiting.
  AxisDriver axis;
  assert_status(axis.configure(config_for(5)), Status::ok);
  FrameOutbox outbox;
  assert_status(outbox.push(dfcov::test::set_input_vel(4, 2.0f)), Status::ok);
  assert_status(outbox.push(dfcov::test::set_input_vel(5, 3.0f)), Status::ok);
  assert_status(outbox.push(dfcov::test::set_axis_state(6, can::kAxisStateClosedLoop)), Status::ok);
  while (!outbox.full()) assert_status(outbox.push(dfcov::test::set_input_vel(7, 1.0f)), Status::ok);
  assert_status(axis.estop(0.0), Status::ok);
  assert_status(axis.poll(0.01, outbox), Status::ok);
  assert_int_equal(outbox.size(), FrameOutbox::capacity());
  assert_int_equal(outbox.urgent_count(), 3);
  assert_int_equal(outbox.frames()[0].id, can::frame_id(5, CommandId::estop));
  assert_true(is_stop_sequence(outbox.frames()[1], outbox.frames()[2], 5));
  // Node 5's set-point of 3 rev/s was removed; the others kept their order.
  assert_int_equal(outbox.superseded(), 1);
  assert_int_equal(outbox.frames()[3].id, can::frame_id(4, CommandId::set_input_vel));
  assert_int_equal(outbox.frames()[4].id, can::frame_id(6, CommandId::set_axis_state));
  for (std::size_t i = 5; i < outbox.size(); ++i) assert_int_equal(outbox.frames()[i].id, can::frame_id(7, CommandId::set_input_vel));
  // Room for the three urgent frames: one superseded, two of node 7's set-points displaced.
  assert_int_equal(outbox.dropped(), 2);
  for (const Frame& f : outbox) assert_false(f.id == can::frame_id(5, CommandId::set_input_vel) && f.data[0] != 0);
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
  // Zero then idle at the first poll, repeated every 0.1 s while the axis stays stopped.
  assert_int_equal(b.drive.received.size(), before + 2 * 5);
  for (std::size_t i = before; i < b.drive.received.size(); i += 2) {
    assert_true(is_stop_sequence(b.drive.received[i], b.drive.received[i + 1], 3));
  }
  assert_int_equal(b.drive.axis_state, can::kAxisStateIdle);
  // Off is not a fault, and start() works again from off; then the stop sequence ends.
  assert_int_equal(b.axis.counters().faults, 0);
  b.bring_up();
  b.polls.clear();
  b.run_for(0.5);
  for (const auto& sent : b.polls) {
    assert_int_equal(sent.size(), 1);
    assert_int_equal(static_cast<int>(sent[0].command), static_cast<int>(CommandId::set_input_vel));
  }
}

void stop_reaches_faulted_and_never_started_axes(void** /*state*/) {
  // A faulted axis: stop() keeps the fault (state, reason, bits) and sends the stop sequence at
  // the next poll, even though the last one went out less than a resend period ago.
  AxisBench b;
  b.bring_up();
  b.drive.raise_error(dfcov::test::kFakeDrvFault);
  assert_true(b.run_until([&] { return !b.axis.running(); }, 0.11));
  assert_true(only_stop_sequence(b.next_poll()));
  assert_status(b.axis.stop(b.now_s()), Status::ok);
  b.run_for(0.02);
  assert_true(only_stop_sequence(b.polls.back()));
  assert_int_equal(static_cast<int>(b.axis.state()), static_cast<int>(AxisState::faulted));
  assert_int_equal(static_cast<int>(b.axis.fault_reason()), static_cast<int>(FaultReason::drive_error));
  assert_int_equal(b.axis.fault_axis_error(), dfcov::test::kFakeDrvFault);
  // An axis never started is sent nothing until stop(), which makes it a stopped one.
  AxisBench idle;
  idle.run_for(0.2);
  for (const auto& sent : idle.polls) assert_true(sent.empty());
  assert_status(idle.axis.stop(idle.now_s()), Status::ok);
  idle.run_for(0.02);
  assert_true(only_stop_sequence(idle.polls.back()));
  assert_true(idle.axis.holding_stopped());
}

void stop_sequence_rate_is_bounded_by_the_resend_period(void** /*state*/) {
  // Polled every 5 ms, an estopped axis still gets the stop sequence only every 0.1 s; with a
  // chosen period of 0.05 s, every 50 ms.
  for (const double period_s : {0.1, 0.05}) {
    AxisBench b;
    b.period_ms = 5;
    AxisConfig c = config_for(3);
    c.stop_resend_period_s = period_s;
    assert_status(b.axis.configure(c), Status::ok);
    b.bring_up();
    assert_status(b.axis.estop(b.now_s()), Status::ok);
    b.polls.clear();
    b.run_for(1.0);
    assert_int_equal(b.polls.size(), 200);
    std::size_t sequences = 0;
    for (const auto& sent : b.polls) {
      if (sent.empty()) continue;
      const std::size_t first = static_cast<int>(sent[0].command) == static_cast<int>(CommandId::estop) ? 1 : 0;
      assert_int_equal(sent.size(), first + 2);
      assert_true(is_stop_sequence(sent[first], sent[first + 1], 3));
      ++sequences;
    }
    assert_int_equal(sequences, static_cast<std::size_t>(std::lround(1.0 / period_s)));
  }
  AxisConfig bad = config_for(3);
  bad.stop_resend_period_s = 0.0;
  assert_status(dfcov::drive::validate(bad), Status::invalid_argument);
  bad = config_for(3);
  bad.encoder_stale_timeout_s = std::nan("");
  assert_status(dfcov::drive::validate(bad), Status::not_finite);
}

void stale_encoder_with_live_heartbeats_is_a_fault(void** /*state*/) {
  AxisBench b;
  b.bring_up();
  assert_status(b.axis.set_velocity(2.0), Status::ok);
  b.run_for(0.5);
  // Right after a heartbeat, the encoder stream stops; heartbeats go on.
  assert_true(b.run_until([&] { return b.now_ms % 100 == 0; }, 0.2));
  const long stopped_ms = b.now_ms;
  const std::uint32_t heartbeats = b.axis.counters().heartbeats;
  b.drive.encoder_silent = true;
  // Stale after encoder_stale_timeout_s (0.05 s); the next heartbeat (0.1 s later) proves the
  // drive is alive, and the first poll after it faults the axis.
  assert_false(b.run_until([&] { return !b.axis.running(); }, 0.099));
  assert_true(b.run_until([&] { return !b.axis.running(); }, 0.021));
  assert_true(b.now_ms - stopped_ms <= 120);
  assert_int_equal(static_cast<int>(b.axis.state()), static_cast<int>(AxisState::faulted));
  assert_int_equal(static_cast<int>(b.axis.fault_reason()), static_cast<int>(FaultReason::encoder_stale));
  assert_string_equal(dfcov::drive::fault_reason_name(b.axis.fault_reason()), "encoder stale");
  assert_int_equal(b.axis.fault_axis_error(), 0);
  assert_true(b.axis.counters().heartbeats > heartbeats);
  // Treated like a silent drive: zero and idle, at once and then every 0.1 s.
  assert_true(only_stop_sequence(b.polls.back()));
  assert_int_equal(b.drive.axis_state, can::kAxisStateIdle);
  assert_true(b.drive.velocity_revps() == 0.0);
  // Encoders back and the errors cleared: the axis runs again.
  b.drive.encoder_silent = false;
  assert_status(b.axis.clear_errors_and_restart(b.now_s()), Status::ok);
  assert_true(b.run_until([&] { return b.axis.running(); }, 0.5));
  b.run_for(1.0);
  assert_true(b.axis.running());
  // A shorter timeout still tolerates the 10 ms stream: no false alarm in 2 s.
  AxisBench tight;
  AxisConfig c = config_for(3);
  c.encoder_stale_timeout_s = 0.025;
  assert_status(tight.axis.configure(c), Status::ok);
  tight.bring_up();
  tight.run_for(2.0);
  assert_true(tight.axis.running());
}

void foreign_and_non_finite_input_is_rejected(void** /*state*/) {
  AxisDriver axis;
  AxisConfig trusting = config_for(7);
  trusting.watchdog_policy = dfcov::drive::WatchdogPolicy::trust_drive_config;  // no drive here
  assert_status(axis.configure(trusting), Status::ok);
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
  // Endpoint answers: another node's is rejected, a request of another client on the bus is
  // ignored, and only answers read after this bring-up's requests went out count.
  AxisDriver strict;
  assert_status(strict.configure(config_for(7)), Status::ok);
  SdoMessage answer;
  answer.node_id = 8;
  answer.reply = true;
  answer.endpoint_id = dfcov::drive::kEndpointEnableWatchdog;
  answer.value = 1;
  assert_status(strict.on_sdo(answer, 0.0), Status::unknown_id);
  answer.node_id = 7;
  assert_status(strict.on_sdo(answer, std::nan("")), Status::not_finite);
  SdoMessage request = answer;
  request.reply = false;
  assert_status(strict.on_sdo(request, 0.0), Status::ok);
  assert_int_equal(strict.counters().ignored, 1);
  assert_status(strict.start(1.0), Status::ok);
  SdoMessage timeout = answer;
  timeout.endpoint_id = dfcov::drive::kEndpointWatchdogTimeout;
  timeout.value = dfcov::drive::sdo_value_of(0.25f);
  assert_status(strict.on_sdo(answer, 1.0), Status::ok);  // read before the requests went out
  assert_status(strict.on_sdo(timeout, 1.0), Status::ok);
  assert_false(strict.watchdog_ready());
  FrameOutbox requests;
  assert_status(strict.poll(1.0, requests), Status::ok);
  // Stamped a little before the request (a receive time's error), but read after it: counts.
  assert_status(strict.on_sdo(answer, 0.9995), Status::ok);
  assert_false(strict.watchdog_ready());
  assert_status(strict.on_sdo(timeout, 0.9995), Status::ok);
  assert_true(strict.watchdog_ready());
}

// The factory watchdog is off; the firmware must not bring up a drive it could not configure.
void a_drive_that_does_not_confirm_its_watchdog_is_not_brought_up(void** /*state*/) {
  AxisBench b;
  b.drive.answers_endpoints = false;
  assert_status(b.axis.start(b.now_s()), Status::ok);
  b.run_for(2.0);
  assert_int_equal(static_cast<int>(b.axis.state()), static_cast<int>(AxisState::bringing_up));
  // Never asked for closed loop; the configuration is repeated every 0.5 s (4 frames each);
  // a zero set-point on every poll.
  assert_int_equal(b.drive.count(CommandId::set_axis_state), 0);
  assert_int_equal(b.drive.count(CommandId::set_controller_mode), 0);
  assert_int_equal(b.drive.endpoint_requests.size(), 4 * 4);
  assert_int_equal(b.drive.count(CommandId::set_input_vel), b.polls.size());
  assert_int_equal(b.drive.axis_state, can::kAxisStateIdle);
  // After bringup_timeout_s: faulted, with its own reason, and told to stop.
  b.run_for(0.02);
  assert_int_equal(static_cast<int>(b.axis.state()), static_cast<int>(AxisState::faulted));
  assert_int_equal(static_cast<int>(b.axis.fault_reason()), static_cast<int>(FaultReason::watchdog_unverified));
  assert_string_equal(dfcov::drive::fault_reason_name(b.axis.fault_reason()), "watchdog unverified");
  assert_true(only_stop_sequence(b.polls.back()));

  // A drive that answers with another value (a different firmware's endpoint table, or a
  // refused write) is no better: the mismatches are counted and the axis stays down.
  AxisBench wrong;
  wrong.drive.stored_timeout_override = 0.5f;
  assert_status(wrong.axis.start(wrong.now_s()), Status::ok);
  wrong.run_for(2.02);
  assert_int_equal(static_cast<int>(wrong.axis.fault_reason()), static_cast<int>(FaultReason::watchdog_unverified));
  assert_true(wrong.axis.counters().watchdog_mismatches >= 4);
  assert_int_equal(wrong.drive.count(CommandId::set_axis_state), 1);  // the stop sequence's idle only

  // The other policy touches no endpoint and asks for closed loop on the first poll.
  AxisBench trusting;
  AxisConfig c = config_for(3);
  c.watchdog_policy = dfcov::drive::WatchdogPolicy::trust_drive_config;
  assert_status(trusting.axis.configure(c), Status::ok);
  trusting.drive.answers_endpoints = false;
  assert_status(trusting.axis.start(trusting.now_s()), Status::ok);
  trusting.run_for(0.02);
  assert_int_equal(trusting.polls[0].size(), 3);
  assert_int_equal(static_cast<int>(trusting.polls[0][2].command), static_cast<int>(CommandId::set_axis_state));
  assert_true(trusting.run_until([&] { return trusting.axis.running(); }, 0.12));
  assert_true(trusting.drive.endpoint_requests.empty());
  assert_false(trusting.drive.watchdog_enabled);

  AxisConfig bad = config_for(3);
  bad.enable_watchdog_endpoint = bad.watchdog_timeout_endpoint;
  assert_status(dfcov::drive::validate(bad), Status::invalid_argument);
  bad = config_for(3);
  bad.drive_watchdog_timeout_s = 0.0;
  assert_status(dfcov::drive::validate(bad), Status::invalid_argument);
}

// Each reconfiguration after a restart: the watchdog set by the firmware is what stops the drive
// when the firmware stops (starved_watchdog_is_reported_by_the_drive), and a drive that
// rebooted (factory watchdog again) is configured anew by the next bring-up.
void every_bring_up_configures_the_watchdog_again(void** /*state*/) {
  AxisBench b;
  b.bring_up();
  const std::size_t writes = b.drive.endpoint_writes();
  assert_int_equal(writes, 2);
  // The drive reboots: watchdog off again, idle.
  b.drive.watchdog_enabled = false;
  b.drive.watchdog_timeout_s = 0.0;
  b.drive.axis_state = static_cast<std::uint8_t>(can::kAxisStateIdle);
  assert_true(b.run_until([&] { return !b.axis.running(); }, 0.11));
  assert_status(b.axis.clear_errors_and_restart(b.now_s()), Status::ok);
  assert_true(b.run_until([&] { return b.axis.running(); }, 0.5));
  assert_int_equal(b.drive.endpoint_writes(), 4);
  assert_true(b.drive.watchdog_enabled);
  assert_close(b.drive.watchdog_timeout_s, 0.25, 0.0, 0.0);
}

// A fault is recovered on its own: after recovery_backoff_s, doubling with every recovery in the
// window, at most recovery_max_attempts times per recovery_window_s; then the axis stays down.
void faults_recover_with_backoff_within_a_bound(void** /*state*/) {
  AxisBench b;
  AxisConfig c = config_for(3);
  c.recovery_max_attempts = 3;
  c.recovery_window_s = 60.0;
  c.recovery_backoff_s = 1.0;
  assert_status(b.axis.configure(c), Status::ok);
  b.bring_up();
  const double delays_s[] = {1.0, 2.0, 4.0};
  for (int attempt = 0; attempt < 3; ++attempt) {
    b.drive.raise_error(dfcov::test::kFakeDrvFault);
    assert_true(b.run_until([&] { return !b.axis.running(); }, 0.11));
    const double fault_s = b.now_s();
    assert_true(b.axis.recovery_pending());
    assert_close(b.axis.recovery_due_s(), fault_s + delays_s[attempt], 1e-9, 0.0);
    // Until then: faulted, told to stop, no restart.
    assert_false(b.run_until([&] { return b.axis.state() != AxisState::faulted; }, delays_s[attempt] - 0.021));
    assert_int_equal(b.drive.axis_state, can::kAxisStateIdle);
    // Then Clear_Errors and a bring-up, which the drive accepts: running again.
    const std::size_t clears = b.drive.count(CommandId::clear_errors);
    assert_true(b.run_until([&] { return b.axis.running(); }, 0.2));
    assert_int_equal(b.drive.count(CommandId::clear_errors), clears + 1);
    assert_int_equal(b.axis.counters().recoveries, attempt + 1);
  }
  // A fourth fault within the minute: the budget is spent, the axis stays faulted and keeps
  // being told to stop.
  b.drive.raise_error(dfcov::test::kFakeDrvFault);
  assert_true(b.run_until([&] { return !b.axis.running(); }, 0.11));
  assert_true(b.axis.recovery_exhausted());
  assert_false(b.axis.recovery_pending());
  const std::uint32_t stops = b.axis.counters().stop_sequences;
  b.run_for(10.0);
  assert_int_equal(static_cast<int>(b.axis.state()), static_cast<int>(AxisState::faulted));
  assert_int_equal(b.axis.counters().recoveries, 3);
  assert_int_equal(b.axis.counters().stop_sequences, stops + 100);
  // The owner's restart brings it back; the history stays, so a fault soon after is not
  // recovered automatically...
  assert_status(b.axis.clear_errors_and_restart(b.now_s()), Status::ok);
  assert_false(b.axis.recovery_exhausted());
  assert_true(b.run_until([&] { return b.axis.running(); }, 0.5));
  b.drive.raise_error(dfcov::test::kFakeDrvFault);
  assert_true(b.run_until([&] { return !b.axis.running(); }, 0.11));
  assert_true(b.axis.recovery_exhausted());
  // ... but once the recoveries are older than the window, a fault is recovered again.
  b.run_for(60.0);
  assert_status(b.axis.clear_errors_and_restart(b.now_s()), Status::ok);
  assert_true(b.run_until([&] { return b.axis.running(); }, 0.5));
  b.drive.raise_error(dfcov::test::kFakeDrvFault);
  assert_true(b.run_until([&] { return !b.axis.running(); }, 0.11));
  assert_true(b.axis.recovery_pending());
  assert_true(b.run_until([&] { return b.axis.running(); }, 1.2));
  assert_int_equal(b.axis.counters().recoveries, 4);
}

// Recovery never overrides the owner: an estop stays, and stop() on a faulted axis cancels it.
void estop_and_stop_are_never_recovered(void** /*state*/) {
  AxisConfig c = config_for(3);
  c.recovery_max_attempts = 3;
  AxisBench estopped;
  assert_status(estopped.axis.configure(c), Status::ok);
  estopped.bring_up();
  assert_status(estopped.axis.estop(estopped.now_s()), Status::ok);
  assert_false(estopped.axis.recovery_pending());
  estopped.run_for(5.0);
  assert_int_equal(static_cast<int>(estopped.axis.state()), static_cast<int>(AxisState::estopped));
  assert_int_equal(estopped.drive.count(CommandId::clear_errors), 0);

  AxisBench stopped;
  assert_status(stopped.axis.configure(c), Status::ok);
  stopped.bring_up();
  stopped.drive.raise_error(dfcov::test::kFakeDrvFault);
  assert_true(stopped.run_until([&] { return !stopped.axis.running(); }, 0.11));
  assert_true(stopped.axis.recovery_pending());
  assert_status(stopped.axis.stop(stopped.now_s()), Status::ok);
  assert_false(stopped.axis.recovery_pending());
  stopped.run_for(5.0);
  assert_int_equal(static_cast<int>(stopped.axis.state()), static_cast<int>(AxisState::faulted));
  assert_int_equal(stopped.axis.counters().recoveries, 0);
  assert_int_equal(stopped.drive.count(CommandId::clear_errors), 0);

  AxisConfig bad = c;
  bad.recovery_max_attempts = dfcov::drive::kMaxRecoveryAttempts + 1;
  assert_status(dfcov::drive::validate(bad), Status::invalid_argument);
  bad = c;
  bad.recovery_backoff_s = 0.0;
  assert_status(dfcov::drive::validate(bad), Status::invalid_argument);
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
      cmocka_unit_test(estop_goes_ahead_of_queued_setpoints),
      cmocka_unit_test(stop_sends_zero_then_idle),
      cmocka_unit_test(stop_reaches_faulted_and_never_started_axes),
      cmocka_unit_test(stop_sequence_rate_is_bounded_by_the_resend_period),
      cmocka_unit_test(stale_encoder_with_live_heartbeats_is_a_fault),
      cmocka_unit_test(foreign_and_non_finite_input_is_rejected),
      cmocka_unit_test(a_drive_that_does_not_confirm_its_watchdog_is_not_brought_up),
      cmocka_unit_test(every_bring_up_configures_the_watchdog_again),
      cmocka_unit_test(faults_recover_with_backoff_within_a_bound),
      cmocka_unit_test(estop_and_stop_are_never_recovered),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
