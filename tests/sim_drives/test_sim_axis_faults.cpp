// Fault injection into an emulated axis (host_sim/drives/drive_fault.hpp): a silent drive,
// a drive error, and corrupted transmissions, each with its way back.
#include <cmath>

#include "drive_test_support.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Status;
using dfcov::can::CommandId;
using dfcov::can::Message;
using dfcov::sim::DriveFault;
using dfcov::sim::EmulatedAxis;
using dfcov::sim::TimedFrame;
using dfcov::sim::test::RecordingSink;
using dfcov::sim::test::axis_config;
using dfcov::sim::test::bare_command;
using dfcov::sim::test::set_axis_state;
using dfcov::sim::test::set_controller_mode;
using dfcov::sim::test::set_input_vel;
namespace can = dfcov::can;
namespace sim = dfcov::sim;

constexpr std::uint8_t kNode = 7;

// Closed loop at 2 rev/s, fed every 10 ms until `until_s`.
EmulatedAxis running_axis(RecordingSink& sink, double until_s) {
  EmulatedAxis axis;
  assert_status(axis.configure(axis_config(kNode)), Status::ok);
  assert_status(axis.advance(0.0, sink), Status::ok);
  dfcov::sim::test::enable_watchdog(axis, 0.25, 0.0);  // as the firmware's bring-up does
  assert_status(axis.on_frame(set_controller_mode(kNode, can::kControlModeVelocity, 1), 0.0), Status::ok);
  assert_status(axis.on_frame(set_axis_state(kNode, can::kAxisStateClosedLoop), 0.0), Status::ok);
  for (double t = 0.0; t <= until_s + 1e-9; t += 0.01) {
    assert_status(axis.on_frame(set_input_vel(kNode, 2.0f), t), Status::ok);
    assert_status(axis.advance(t, sink), Status::ok);
  }
  assert_int_equal(axis.axis_state(), can::kAxisStateClosedLoop);
  return axis;
}

Message decoded(const TimedFrame* f) {
  assert_non_null(f);
  Message m;
  assert_status(can::decode(f->frame, m), Status::ok);
  return m;
}

// Silent: nothing in, nothing out; the motor runs on until its own watchdog stops it.
void silent_drive_stops_only_through_its_watchdog(void** /*state*/) {
  RecordingSink sink;
  EmulatedAxis axis = running_axis(sink, 1.0);  // last frame at ≈ 1.0
  assert_status(axis.inject(DriveFault::silent, 1.0), Status::ok);
  assert_true(axis.fault() == DriveFault::silent);
  const auto before = axis.counters();
  sink.frames.clear();
  // Frames sent to it are lost: they neither act nor feed the watchdog.
  assert_status(axis.on_frame(set_input_vel(kNode, -5.0f), 1.1), Status::ok);
  assert_status(axis.on_frame(bare_command(kNode, CommandId::estop), 1.15), Status::ok);
  assert_status(axis.advance(1.2, sink), Status::ok);
  assert_true(sink.frames.empty());
  assert_int_equal(axis.counters().frames_unheard - before.frames_unheard, 2);
  assert_int_equal(axis.counters().frames_received, before.frames_received);
  assert_int_equal(axis.axis_state(), can::kAxisStateClosedLoop);
  assert_close(axis.velocity_revps(), 2.0, 1e-6, 0.0);  // keeps its last behaviour
  assert_int_equal(axis.axis_error(), 0);

  assert_status(axis.advance(2.0, sink), Status::ok);
  assert_true(sink.frames.empty());
  assert_int_equal(axis.counters().heartbeats_sent, before.heartbeats_sent);
  assert_int_equal(axis.counters().encoder_frames_sent, before.encoder_frames_sent);
  assert_int_equal(axis.axis_state(), can::kAxisStateIdle);
  assert_int_equal(axis.axis_error(), sim::kAxisErrorWatchdogTimerExpired);
  assert_true(std::fabs(axis.velocity_revps()) < 1e-3);

  // Back on the bus: it transmits again at its old cadence, and reports the trip.
  axis.clear_fault();
  assert_status(axis.advance(2.105, sink), Status::ok);
  assert_int_equal(sink.count(kNode, CommandId::heartbeat), 1);
  assert_int_equal(sink.count(kNode, CommandId::get_encoder_estimates), 10);
  const Message hb = decoded(sink.last(kNode, CommandId::heartbeat));
  assert_int_equal(hb.axis_error, sim::kAxisErrorWatchdogTimerExpired);
  assert_int_equal(hb.axis_state, can::kAxisStateIdle);
}

// Error: DRV_FAULT, idle, in the heartbeat; not clearable until the fault is gone.
void drive_error_goes_idle_and_latches(void** /*state*/) {
  RecordingSink sink;
  EmulatedAxis axis = running_axis(sink, 0.5);
  assert_status(axis.inject(DriveFault::error, 0.5), Status::ok);
  assert_int_equal(axis.axis_state(), can::kAxisStateIdle);
  assert_int_equal(axis.axis_error(), sim::kAxisErrorDrvFault);
  assert_close(axis.target_revps(), 0.0, 0.0, 0.0);
  sink.frames.clear();
  assert_status(axis.advance(0.65, sink), Status::ok);
  const Message hb = decoded(sink.last(kNode, CommandId::heartbeat));
  assert_int_equal(hb.axis_error, sim::kAxisErrorDrvFault);
  assert_int_equal(hb.axis_state, can::kAxisStateIdle);

  assert_status(axis.on_frame(bare_command(kNode, CommandId::clear_errors), 0.6), Status::ok);
  assert_int_equal(axis.axis_error(), sim::kAxisErrorDrvFault);  // still there
  assert_status(axis.on_frame(set_axis_state(kNode, can::kAxisStateClosedLoop), 0.61), Status::ok);
  assert_int_equal(axis.axis_state(), can::kAxisStateIdle);

  axis.clear_fault();
  assert_int_equal(axis.axis_error(), sim::kAxisErrorDrvFault);  // latched until cleared
  assert_status(axis.on_frame(bare_command(kNode, CommandId::clear_errors), 0.62), Status::ok);
  assert_int_equal(axis.axis_error(), 0);
  assert_status(axis.on_frame(set_axis_state(kNode, can::kAxisStateClosedLoop), 0.63), Status::ok);
  assert_int_equal(axis.axis_state(), can::kAxisStateClosedLoop);
}

// Corrupt frames: every periodic frame fails the decoder; commands still work.
void corrupt_frames_are_all_rejected_by_the_decoder(void** /*state*/) {
  RecordingSink sink;
  EmulatedAxis axis;
  assert_status(axis.configure(axis_config(kNode)), Status::ok);
  assert_status(axis.inject(DriveFault::corrupt_frames, 0.0), Status::ok);
  assert_status(axis.on_frame(set_controller_mode(kNode, can::kControlModeVelocity, 1), 0.0), Status::ok);
  assert_status(axis.on_frame(set_axis_state(kNode, can::kAxisStateClosedLoop), 0.0), Status::ok);
  for (double t = 0.005; t < 1.0; t += 0.01) {
    assert_status(axis.on_frame(set_input_vel(kNode, 1.0f), t), Status::ok);
    assert_status(axis.advance(t, sink), Status::ok);
  }
  assert_status(axis.advance(1.005, sink), Status::ok);
  assert_int_equal(axis.axis_state(), can::kAxisStateClosedLoop);  // it still hears
  assert_true(axis.velocity_revps() > 0.99);
  std::size_t heartbeats = 0;
  std::size_t wrong_length = 0;
  std::size_t not_finite = 0;
  for (const TimedFrame& f : sink.frames) {
    Message m;
    const Status status = can::decode(f.frame, m);
    assert_true(status != Status::ok);
    wrong_length += status == Status::invalid_argument ? 1 : 0;
    not_finite += status == Status::not_finite ? 1 : 0;
    heartbeats += (f.frame.id & 0x1F) == 0x01 ? 1 : 0;
  }
  assert_int_equal(sink.frames.size(), 110);
  assert_int_equal(heartbeats, 10);
  assert_int_equal(wrong_length, 60);  // 10 heartbeats + 50 truncated encoder frames
  assert_int_equal(not_finite, 50);
  assert_int_equal(axis.counters().corrupt_frames_sent, 110);

  axis.clear_fault();
  sink.frames.clear();
  assert_status(axis.on_frame(set_input_vel(kNode, 1.0f), 1.0), Status::ok);
  assert_status(axis.advance(1.105, sink), Status::ok);
  assert_int_equal(sink.frames.size(), 11);
  for (const TimedFrame& f : sink.frames) (void)decoded(&f);
}

void fault_calls_checked(void** /*state*/) {
  EmulatedAxis axis;
  assert_status(axis.inject(DriveFault::silent, 0.0), Status::not_configured);
  assert_status(axis.configure(axis_config(kNode)), Status::ok);
  assert_status(axis.inject(static_cast<DriveFault>(9), 0.0), Status::invalid_argument);
  assert_status(axis.inject(DriveFault::silent, std::nan("")), Status::not_finite);
  assert_true(axis.fault() == DriveFault::none);
  assert_status(axis.inject(DriveFault::silent, 0.0), Status::ok);
  assert_status(axis.inject(DriveFault::none, 0.1), Status::ok);
  assert_true(axis.fault() == DriveFault::none);
  assert_string_equal(sim::fault_name(DriveFault::corrupt_frames), "corrupt_frames");
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(silent_drive_stops_only_through_its_watchdog),
      cmocka_unit_test(drive_error_goes_idle_and_latches),
      cmocka_unit_test(corrupt_frames_are_all_rejected_by_the_decoder),
      cmocka_unit_test(fault_calls_checked),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
