// The emulated drives of one robot (host_sim/drives/drive_bank.hpp): routing by node id,
// advancing all, wheel velocities, the union of faults, and faults at scheduled instants.
#include <cmath>

#include "drive_test_support.hpp"
#include "drives/drive_bank.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Span;
using dfcov::Status;
using dfcov::can::CommandId;
using dfcov::can::Message;
using dfcov::sim::DriveBank;
using dfcov::sim::DriveFault;
using dfcov::sim::EmulatedAxisConfig;
using dfcov::sim::TimedFrame;
using dfcov::sim::fault_bit;
using dfcov::sim::test::RecordingSink;
using dfcov::sim::test::axis_config;
using dfcov::sim::test::set_axis_state;
using dfcov::sim::test::set_controller_mode;
using dfcov::sim::test::set_input_vel;
namespace can = dfcov::can;
namespace sim = dfcov::sim;

constexpr std::uint8_t kNodes[4] = {1, 2, 5, 9};

DriveBank four_drives() {
  EmulatedAxisConfig configs[4];
  for (int i = 0; i < 4; ++i) configs[i] = axis_config(kNodes[i]);
  DriveBank bank;
  assert_status(bank.configure(Span<const EmulatedAxisConfig>(configs)), Status::ok);
  assert_int_equal(bank.axis_count(), 4);
  return bank;
}

void all_closed_loop(DriveBank& bank, double t) {
  for (const std::uint8_t node : kNodes) {
    assert_status(bank.on_frame(set_controller_mode(node, can::kControlModeVelocity, 1), t), Status::ok);
    assert_status(bank.on_frame(set_axis_state(node, can::kAxisStateClosedLoop), t), Status::ok);
  }
}

void frames_routed_by_node_id(void** /*state*/) {
  DriveBank bank = four_drives();
  RecordingSink sink;
  all_closed_loop(bank, 0.0);
  assert_status(bank.on_frame(set_input_vel(5, 3.0f), 0.0), Status::ok);
  assert_status(bank.on_frame(set_input_vel(9, -1.5f), 0.0), Status::ok);
  assert_status(bank.on_frame(set_input_vel(3, 7.0f), 0.0), Status::unknown_id);  // nobody
  assert_int_equal(bank.frames_unrouted(), 1);
  assert_status(bank.advance(0.2, sink), Status::ok);
  const auto v = bank.velocities_revps();
  const double rise = 1.0 - std::exp(-0.2 / axis_config(1).motor.tau_s);
  assert_close(v[0], 0.0, 0.0, 0.0);
  assert_close(v[1], 0.0, 0.0, 0.0);
  assert_close(v[2], 3.0 * rise, 1e-12, 1e-12);
  assert_close(v[3], -1.5 * rise, 1e-12, 1e-12);
  assert_close(bank.find(5)->velocity_revps(), v[2], 0.0, 0.0);
  assert_null(bank.find(3));
  // Each drive transmits its own frames: 2 heartbeats and 20 encoder frames in 0.2 s.
  for (const std::uint8_t node : kNodes) {
    assert_true(sink.count(node, CommandId::heartbeat) >= 1 && sink.count(node, CommandId::heartbeat) <= 3);
    const std::size_t encoders = sink.count(node, CommandId::get_encoder_estimates);
    assert_true(encoders >= 19 && encoders <= 21);
    assert_int_equal(bank.find(node)->counters().frames_received, 2u + (node == 5 || node == 9 ? 1u : 0u));
  }
  Message last;
  assert_status(can::decode(sink.last(9, CommandId::get_encoder_estimates)->frame, last), Status::ok);
  assert_close(static_cast<double>(last.velocity_revps), v[3], 1e-5, 1e-5);
}

// Fault on node 2 at 1.5 s: exactly then, on that node only; then cleared at 3.0 s.
void scheduled_fault_lands_at_its_instant(void** /*state*/) {
  DriveBank bank = four_drives();
  RecordingSink sink;
  all_closed_loop(bank, 0.0);
  assert_status(bank.schedule_fault(2, DriveFault::error, 1.5), Status::ok);
  assert_status(bank.schedule_fault(2, DriveFault::none, 3.0), Status::ok);
  assert_int_equal(bank.faults_scheduled(), 2);
  for (int k = 1; k <= 40; ++k) {
    const double t = 0.1 * k - 0.03;  // steps that straddle the instants
    for (const std::uint8_t node : kNodes) (void)bank.on_frame(set_input_vel(node, 1.0f), t);
    assert_status(bank.advance(t, sink), Status::ok);
    const bool faulted = t >= 1.5 && t < 3.0;
    assert_int_equal(bank.active_faults(), faulted ? fault_bit(DriveFault::error) : 0);
  }
  assert_int_equal(bank.faults_scheduled(), 0);
  assert_int_equal(bank.axis_error_union(), sim::kAxisErrorDrvFault);  // latched, not cleared by anyone
  for (const std::uint8_t node : kNodes) {
    const bool victim = node == 2;
    assert_int_equal(bank.find(node)->axis_error(), victim ? sim::kAxisErrorDrvFault : 0u);
    assert_int_equal(bank.find(node)->axis_state(), victim ? can::kAxisStateIdle : can::kAxisStateClosedLoop);
  }
  // Node 2's heartbeats: error from the first one after 1.5 s on.
  for (const TimedFrame& f : sink.frames) {
    if (f.frame.id != can::frame_id(2, CommandId::heartbeat)) continue;
    Message m;
    assert_status(can::decode(f.frame, m), Status::ok);
    const bool after = f.at_s > 1.5 + 1e-9;
    assert_int_equal(m.axis_error, after ? sim::kAxisErrorDrvFault : 0u);
  }
}

// A silent fault scheduled between two encoder instants cuts the stream exactly there, even
// inside one long step.
void scheduled_silence_is_exact_within_a_step(void** /*state*/) {
  DriveBank bank = four_drives();
  RecordingSink sink;
  assert_status(bank.advance(0.0, sink), Status::ok);
  assert_status(bank.schedule_fault(1, DriveFault::silent, 0.505), Status::ok);
  assert_status(bank.advance(1.0, sink), Status::ok);
  const TimedFrame* last = sink.last(1, CommandId::get_encoder_estimates);
  assert_non_null(last);
  assert_close(last->at_s, 0.50, 1e-12, 0.0);
  assert_true(sink.last(2, CommandId::get_encoder_estimates)->at_s > 0.99);
  assert_int_equal(bank.active_faults(), fault_bit(DriveFault::silent));
  // Union of two kinds.
  assert_status(bank.inject(9, DriveFault::corrupt_frames, 1.0), Status::ok);
  assert_int_equal(bank.active_faults(), fault_bit(DriveFault::silent) | fault_bit(DriveFault::corrupt_frames));
}

std::size_t count_in(const RecordingSink& sink, std::uint32_t id, double from_s, double to_s) {
  std::size_t n = 0;
  for (const TimedFrame& f : sink.frames) n += f.frame.id == id && f.at_s > from_s && f.at_s <= to_s ? 1 : 0;
  return n;
}

// A babbling drive (DriveFault::flood): its heartbeat back to back every 250 µs, and the
// emulated arbitration: while it floods, frames with higher ids neither reach nor leave any
// drive of the bank; lower ids go on.
void a_flood_takes_the_bus_from_every_higher_id(void** /*state*/) {
  DriveBank bank = four_drives();
  RecordingSink sink;
  all_closed_loop(bank, 0.0);
  assert_status(bank.advance(1.0, sink), Status::ok);
  assert_int_equal(bank.flood_id(), -1);
  assert_status(bank.inject(5, DriveFault::flood, 1.0), Status::ok);
  assert_int_equal(bank.flood_id(), static_cast<int>(can::frame_id(5, CommandId::heartbeat)));
  assert_int_equal(bank.active_faults(), fault_bit(DriveFault::flood));
  // Node 1 (ids below node 5's heartbeat) is heard, node 9 is not.
  const std::uint64_t heard_9 = bank.find(9)->counters().frames_received;
  assert_status(bank.on_frame(set_input_vel(1, 2.0f), 1.05), Status::ok);
  assert_status(bank.on_frame(set_input_vel(9, 2.0f), 1.05), Status::ok);
  assert_int_equal(bank.find(9)->counters().frames_received, heard_9);
  assert_status(bank.advance(1.1, sink), Status::ok);
  const std::uint32_t flood_id = can::frame_id(5, CommandId::heartbeat);
  // 0.1 s of flood at 4000 frames/s (the first at 1.0 s itself), plus its periodic heartbeats
  // at 1.0 and 1.1 s.
  assert_int_equal(count_in(sink, flood_id, 0.999, 1.1), 401 + 2);
  assert_int_equal(bank.find(5)->counters().flood_frames_sent, 401);
  Message m;
  assert_status(can::decode(sink.frames.back().frame, m), Status::ok);  // a well-formed heartbeat
  assert_int_equal(m.axis_state, can::kAxisStateClosedLoop);
  for (const std::uint8_t node : {1, 2}) {
    assert_int_equal(count_in(sink, can::frame_id(node, CommandId::get_encoder_estimates), 1.0, 1.1), 10);
  }
  assert_int_equal(count_in(sink, can::frame_id(5, CommandId::get_encoder_estimates), 1.0, 1.1), 0);
  assert_int_equal(count_in(sink, can::frame_id(9, CommandId::get_encoder_estimates), 1.0, 1.1), 0);
  assert_int_equal(count_in(sink, can::frame_id(9, CommandId::heartbeat), 1.0, 1.1), 0);
  assert_true(bank.frames_lost_to_flood() >= 1 + 10 + 10 + 1);
  assert_true(bank.find(1)->target_revps() == 2.0);
  // The flood over: everything goes through again.
  assert_status(bank.inject(5, DriveFault::none, 1.1), Status::ok);
  assert_status(bank.on_frame(set_input_vel(9, 2.0f), 1.15), Status::ok);
  assert_int_equal(bank.find(9)->counters().frames_received, heard_9 + 1);
  assert_status(bank.advance(1.25, sink), Status::ok);
  assert_int_equal(count_in(sink, flood_id, 1.1, 1.25), 1);  // its periodic heartbeat at 1.2 s only
  assert_true(count_in(sink, can::frame_id(9, CommandId::get_encoder_estimates), 1.1, 1.25) >= 14);

  // A flood under id 0 (the highest priority there is) takes the bus from everyone.
  EmulatedAxisConfig configs[2] = {axis_config(1), axis_config(2)};
  configs[1].flood_can_id = 0;
  DriveBank two;
  assert_status(two.configure(Span<const EmulatedAxisConfig>(configs)), Status::ok);
  RecordingSink all;
  assert_status(two.schedule_fault(2, DriveFault::flood, 0.5), Status::ok);
  assert_status(two.advance(0.0, all), Status::ok);  // power-up
  assert_status(two.advance(1.0, all), Status::ok);
  assert_int_equal(count_in(all, 0, 0.0, 1.0), 2001);
  assert_int_equal(count_in(all, can::frame_id(1, CommandId::heartbeat), 0.5, 1.0), 0);
  assert_int_equal(count_in(all, can::frame_id(1, CommandId::get_encoder_estimates), 0.5, 1.0), 0);
  assert_int_equal(count_in(all, can::frame_id(1, CommandId::get_encoder_estimates), 0.0, 0.5), 50);
  assert_status(two.on_frame(set_input_vel(1, 1.0f), 1.0), Status::ok);
  assert_int_equal(two.find(1)->counters().frames_received, 0);
  configs[1].flood_can_id = 0x800;
  assert_status(two.configure(Span<const EmulatedAxisConfig>(configs)), Status::invalid_argument);
  configs[1].flood_can_id = 0;
  configs[1].flood_period_s = 0.0;
  assert_status(two.configure(Span<const EmulatedAxisConfig>(configs)), Status::invalid_argument);
}

void bank_configuration_checked(void** /*state*/) {
  DriveBank bank;
  RecordingSink sink;
  assert_status(bank.advance(0.0, sink), Status::not_configured);
  assert_status(bank.schedule_fault(1, DriveFault::silent, 1.0), Status::not_configured);
  EmulatedAxisConfig configs[5] = {axis_config(1), axis_config(2), axis_config(3), axis_config(4), axis_config(5)};
  assert_status(bank.configure(Span<const EmulatedAxisConfig>(configs, 5)), Status::capacity_exceeded);
  assert_status(bank.configure(Span<const EmulatedAxisConfig>(configs, 0)), Status::invalid_argument);
  configs[1].node_id = 1;
  assert_status(bank.configure(Span<const EmulatedAxisConfig>(configs, 2)), Status::invalid_argument);
  configs[1] = axis_config(70);
  assert_status(bank.configure(Span<const EmulatedAxisConfig>(configs, 2)), Status::out_of_range);
  assert_int_equal(bank.axis_count(), 0);
  configs[1] = axis_config(2);
  assert_status(bank.configure(Span<const EmulatedAxisConfig>(configs, 2)), Status::ok);
  assert_status(bank.schedule_fault(4, DriveFault::silent, 1.0), Status::unknown_id);
  assert_status(bank.schedule_fault(1, DriveFault::silent, std::nan("")), Status::not_finite);
  assert_status(bank.schedule_fault(1, static_cast<DriveFault>(7), 1.0), Status::invalid_argument);
  for (std::size_t i = 0; i < sim::kMaxScheduledFaults; ++i) {
    assert_status(bank.schedule_fault(1, DriveFault::silent, 10.0 + static_cast<double>(i)), Status::ok);
  }
  assert_status(bank.schedule_fault(1, DriveFault::none, 50.0), Status::capacity_exceeded);
  assert_status(bank.inject(4, DriveFault::silent, 0.0), Status::unknown_id);
  can::Frame extended = set_input_vel(1, 1.0f);
  extended.id = 0x12345;
  assert_status(bank.on_frame(extended, 0.0), Status::unknown_id);
  assert_int_equal(bank.frames_unrouted(), 1);
  const auto v = bank.velocities_revps();
  assert_close(v[2], 0.0, 0.0, 0.0);
  assert_close(v[3], 0.0, 0.0, 0.0);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(frames_routed_by_node_id),
      cmocka_unit_test(scheduled_fault_lands_at_its_instant),
      cmocka_unit_test(scheduled_silence_is_exact_within_a_step),
      cmocka_unit_test(a_flood_takes_the_bus_from_every_higher_id),
      cmocka_unit_test(bank_configuration_checked),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
