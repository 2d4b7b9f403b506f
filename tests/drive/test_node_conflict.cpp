// The node-conflict rule (axis_driver.hpp): two drives answering for one node id, or a node
// babbling with a drive's ids, shows as more heartbeats or encoder estimates than one drive
// sends, window after window; the axis faults as node_conflict, the base stops every wheel, and
// no automatic recovery undoes it. A healthy drive, with delivery jitter and held-back bursts of
// up to a second, never trips it.
// Simulated time, fake drives (fake_drive.hpp), no sockets.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "dfcov/drive/axis_driver.hpp"
#include "dfcov/drive/robot_base.hpp"
#include "fake_drive.hpp"
#include "test_bases.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Span;
using dfcov::Status;
using dfcov::can::CommandId;
using dfcov::can::Message;
using dfcov::drive::AxisConfig;
using dfcov::drive::AxisDriver;
using dfcov::drive::AxisState;
using dfcov::drive::FaultReason;
using dfcov::drive::FrameOutbox;
using dfcov::test::Bench;
using dfcov::test::FakeDrive;
namespace can = dfcov::can;
namespace drive = dfcov::drive;

AxisConfig axis_config(std::uint8_t node) {
  AxisConfig c;
  c.node_id = node;
  c.max_speed_revps = 4.0;
  return c;
}

// A differential base on nodes 1 and 2 with one fake drive each, brought up and driving.
void make_running_bench(Bench& b) {
  const AxisConfig configs[] = {axis_config(1), axis_config(2)};
  b.drives.emplace_back(1);
  b.drives.emplace_back(2);
  assert_status(b.base.configure(dfcov::test::differential_base(true), Span<const AxisConfig>(configs)), Status::ok);
  b.before_poll = [](drive::RobotBase& base) { base.command_unicycle(0.2, 0.0); };
  b.run_for(0.6);  // the drives talk for a while before the robot starts
  assert_status(b.base.start(b.now_s()), Status::ok);
  assert_true(b.run_until([&] { return b.base.health().ok; }, 1.0));
  b.run_for(1.0);
}

// A second drive configured with node id 1, powered up now, on its own schedule.
void add_twin_of_node_1(Bench& b, double heartbeat_phase_s, double encoder_phase_s) {
  FakeDrive twin(1);
  twin.next_heartbeat_s = b.now_s() + heartbeat_phase_s;
  twin.next_encoder_s = b.now_s() + encoder_phase_s;
  twin.last_advance_s = b.now_s();
  // It heard node 1's bring-up as well (it came back onto the bus, or both powered up together):
  // in closed loop, following node 1's set-points.
  twin.watchdog_enabled = b.drives[0].watchdog_enabled;
  twin.watchdog_timeout_s = b.drives[0].watchdog_timeout_s;
  twin.last_rx_s = b.now_s();
  twin.control_mode = b.drives[0].control_mode;
  twin.input_mode = b.drives[0].input_mode;
  twin.axis_state = b.drives[0].axis_state;
  b.drives.push_back(twin);
}

std::size_t closed_loop_requests(const FakeDrive& d) {
  std::size_t n = 0;
  for (const Message& m : d.of(CommandId::set_axis_state)) n += m.requested_state == can::kAxisStateClosedLoop ? 1 : 0;
  return n;
}

void two_drives_on_one_node_id_are_a_node_conflict(void** /*state*/) {
  // Phases from in step with the first drive to half a period apart.
  const double phases[][2] = {{0.0, 0.0}, {0.043, 0.004}, {0.05, 0.005}};
  for (const auto& phase : phases) {
    Bench b;
    make_running_bench(b);
    assert_int_equal(b.base.axis(0).counters().crowded_frames, 0);
    const double joined_s = b.now_s();
    add_twin_of_node_1(b, phase[0], phase[1]);
    assert_true(b.run_until([&] { return !b.base.health().ok; }, 5.0));
    // Two drives send 200 estimates a second against a limit of 150: the window the second
    // one joins in is crowded if it joined in its first half, every window after it is, and
    // the third crowded window passes 150 three quarters in. So 2.75 s at most after a join in
    // a window's first half, 3.75 s otherwise.
    const double latency_s = b.now_s() - joined_s;
    std::printf("conflict caught %.3f s after the second drive joined\n", latency_s);
    assert_true(latency_s >= 1.75 && latency_s <= 3.76);
    const drive::BaseHealth h = b.base.health();
    assert_int_equal(h.node_id, 1);
    assert_int_equal(static_cast<int>(h.state), static_cast<int>(AxisState::faulted));
    assert_int_equal(static_cast<int>(h.reason), static_cast<int>(FaultReason::node_conflict));
    assert_string_equal(drive::fault_reason_name(h.reason), "node conflict");
    // Every wheel stops: both drives on node 1 hear the stop sequence and idle, node 2 is
    // commanded 0.
    b.run_for(0.1);
    assert_int_equal(b.drives[0].axis_state, can::kAxisStateIdle);
    assert_int_equal(b.drives[2].axis_state, can::kAxisStateIdle);
    assert_true(b.drives[1].velocity_revps() == 0.0);
    assert_true(b.base.axis(1).running());
    // A configuration error is not recovered automatically: still faulted after 10 s.
    assert_false(b.base.axis(0).recovery_pending());
    const std::size_t clears = b.drives[0].count(CommandId::clear_errors);
    b.run_for(10.0);
    assert_int_equal(static_cast<int>(b.base.axis(0).state()), static_cast<int>(AxisState::faulted));
    assert_int_equal(static_cast<int>(b.base.axis(0).fault_reason()), static_cast<int>(FaultReason::node_conflict));
    assert_int_equal(b.drives[0].count(CommandId::clear_errors), clears);
    assert_int_equal(b.base.axis(0).counters().recoveries, 0);
    // The owner's restart while the conflict lasts faults again at the next frame, before any
    // closed-loop request goes out.
    const std::size_t requests = closed_loop_requests(b.drives[0]);
    assert_status(b.base.clear_errors_and_restart(b.now_s()), Status::ok);
    b.run_for(0.03);
    assert_int_equal(static_cast<int>(b.base.axis(0).fault_reason()), static_cast<int>(FaultReason::node_conflict));
    b.run_for(1.0);
    assert_int_equal(closed_loop_requests(b.drives[0]), requests);
    assert_false(b.base.health().ok);
    // The second drive unplugged: once a window has gone by without a crowd, a restart works.
    b.drives.pop_back();
    b.run_for(2.05);
    assert_status(b.base.clear_errors_and_restart(b.now_s()), Status::ok);
    assert_true(b.run_until([&] { return b.base.health().ok; }, 1.0));
  }
}

// The right wheel's drive set to node 1 as well: node 1 has two drives, node 2 none. Both
// drives talk from power-up, so the conflict is known before start() and node 1 never gets a
// closed-loop request; node 2 times out in bring-up.
void a_drive_set_to_another_wheels_id_is_caught_before_closed_loop(void** /*state*/) {
  Bench b;
  const AxisConfig configs[] = {axis_config(1), axis_config(2)};
  b.drives.emplace_back(1);
  b.drives.emplace_back(1);
  b.drives[1].next_heartbeat_s = 0.031;
  b.drives[1].next_encoder_s = 0.003;
  assert_status(b.base.configure(dfcov::test::differential_base(true), Span<const AxisConfig>(configs)), Status::ok);
  b.run_for(3.0);
  // Counted while off, but an axis that was never started is not faulted (nor sent anything).
  assert_true(b.base.axis(0).counters().crowded_frames > 0);
  assert_int_equal(static_cast<int>(b.base.axis(0).state()), static_cast<int>(AxisState::off));
  assert_status(b.base.start(b.now_s()), Status::ok);
  b.run_for(0.03);
  assert_int_equal(static_cast<int>(b.base.axis(0).state()), static_cast<int>(AxisState::faulted));
  assert_int_equal(static_cast<int>(b.base.axis(0).fault_reason()), static_cast<int>(FaultReason::node_conflict));
  b.run_for(2.5);  // node 2's bring-up times out at 2 s, its first recovery is due at 3 s
  assert_int_equal(closed_loop_requests(b.drives[0]), 0);
  assert_int_equal(closed_loop_requests(b.drives[1]), 0);
  assert_int_equal(static_cast<int>(b.base.axis(1).fault_reason()), static_cast<int>(FaultReason::watchdog_unverified));
  assert_false(b.base.health().ok);
}

// Deterministic pseudo-random numbers in [0, 1) (a 64-bit LCG).
struct Lcg {
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  double next() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
  }
};

Message heartbeat_message(std::uint8_t node) {
  Message m;
  m.node_id = node;
  m.command = CommandId::heartbeat;
  m.axis_state = static_cast<std::uint8_t>(can::kAxisStateClosedLoop);
  return m;
}

Message encoder_message(std::uint8_t node, double position_rev) {
  Message m;
  m.node_id = node;
  m.command = CommandId::get_encoder_estimates;
  m.position_rev = static_cast<float>(position_rev);
  m.velocity_revps = 1.0f;
  return m;
}

// One drive's frames over a long run as a loaded bus and a busy host deliver them: every frame
// late by up to 20 ms, and every 2.5 s everything held back for `hold_s` and then delivered at
// once (a stalled sender catching up). `rate_factor`: the drive sends that many times faster than
// the 100 Hz / 10 Hz the axis is configured for. The receive times are what the rule sees.
std::uint32_t crowded_frames_of_one_drive(double hold_s, double duration_s, double rate_factor = 1.0) {
  AxisDriver axis;
  assert_status(axis.configure(axis_config(3)), Status::ok);
  Lcg random;
  struct Timed {
    double rx_s;
    Message m;
  };
  std::vector<Timed> frames;
  const double period_s = 0.01 / rate_factor;
  const long encoders = static_cast<long>(duration_s / period_s);
  for (long k = 1; k <= encoders; ++k) {
    const double sent_s = period_s * static_cast<double>(k);
    frames.push_back({sent_s + 0.02 * random.next(), encoder_message(3, sent_s)});
    if (k % 10 == 0) frames.push_back({sent_s + 0.02 * random.next(), heartbeat_message(3)});
  }
  for (Timed& f : frames) {
    const double cycle_s = f.rx_s - 2.5 * static_cast<double>(static_cast<long>(f.rx_s / 2.5));
    if (f.rx_s > 1.0 && cycle_s < hold_s) f.rx_s += hold_s - cycle_s;  // delivered at the hold's end
  }
  // In order of arrival, as a socket hands them over.
  for (std::size_t i = 1; i < frames.size(); ++i) {
    for (std::size_t j = i; j > 0 && frames[j - 1].rx_s > frames[j].rx_s; --j) std::swap(frames[j - 1], frames[j]);
  }
  for (const Timed& f : frames) assert_status(axis.on_message(f.m, f.rx_s), Status::ok);
  return axis.counters().crowded_frames;
}

void a_healthy_drive_never_trips_the_rule(void** /*state*/) {
  // Held back for 0.2 s, or for a whole second (three times heartbeat_timeout_s), every 2.5 s,
  // for ten minutes of frames: a burst crowds one window, never three in a row.
  assert_int_equal(crowded_frames_of_one_drive(0.2, 600.0), 0);
  assert_int_equal(crowded_frames_of_one_drive(1.0, 600.0), 0);
  // The limit is 1.5 times the configured rate, whatever the bursts: a drive sending 1.4 times
  // faster than configured passes, one sending 1.6 times faster (encoder_msg_rate_ms 6 instead
  // of 10) is caught.
  assert_int_equal(crowded_frames_of_one_drive(0.2, 120.0, 1.4), 0);
  assert_true(crowded_frames_of_one_drive(0.0, 30.0, 1.6) > 0);

  // A whole healthy robot with fake drives for 20 s: running throughout, nothing counted.
  Bench b;
  make_running_bench(b);
  b.run_for(20.0);
  assert_true(b.base.health().ok);
  for (std::size_t i = 0; i < 2; ++i) assert_int_equal(b.base.axis(i).counters().crowded_frames, 0);
}

// A node babbling with node 3's heartbeat id (a well-formed closed-loop heartbeat, back to back
// at 4000 frames/s) from 0.5 s on. The windows start at the drive's first heartbeat (1 ms):
// [0.001, 1.001) and [1.001, 2.001) are crowded, and the third window's sixteenth heartbeat
// faults the axis, 4 ms into it.
void a_node_babbling_a_drives_heartbeat_is_a_node_conflict(void** /*state*/) {
  AxisDriver axis;
  AxisConfig c = axis_config(3);
  c.watchdog_policy = drive::WatchdogPolicy::trust_drive_config;
  assert_status(axis.configure(c), Status::ok);
  FrameOutbox outbox;
  assert_status(axis.start(0.0), Status::ok);
  assert_status(axis.poll(0.0, outbox), Status::ok);
  assert_status(axis.on_message(heartbeat_message(3), 0.001), Status::ok);
  assert_true(axis.running());
  long frames = 0;
  double t = 0.5;
  while (axis.running() && t < 5.0) {
    ++frames;
    t = 0.5 + 0.00025 * static_cast<double>(frames);
    assert_status(axis.on_message(heartbeat_message(3), t), Status::ok);
  }
  std::printf("babbler caught at %.5f s, its frame %ld\n", t, frames);
  assert_false(axis.running());
  assert_true(t > 2.001 + 15 * 0.00025 - 1e-9 && t <= 2.001 + 16 * 0.00025 + 1e-9);
  assert_int_equal(static_cast<int>(axis.fault_reason()), static_cast<int>(FaultReason::node_conflict));
  outbox.clear();
  assert_status(axis.poll(t, outbox), Status::ok);
  assert_int_equal(outbox.size(), 2);  // the stop sequence at once
  assert_true(dfcov::test::is_stop_sequence(outbox.begin()[0], outbox.begin()[1], 3));
}

// A receive time that steps back (the robot's clock was set) starts the count over: the
// crowded windows before it do not add to the ones after.
void a_clock_stepped_back_starts_the_count_over(void** /*state*/) {
  drive::FrameRateWindows w;
  // Two crowded windows: 20 frames a window against a limit of 15.
  for (int k = 0; k < 40; ++k) assert_false(w.record(0.05 * k, 1.0, 15, 3));
  // The clock steps back 10 s: a third crowded window alone is not a conflict...
  for (int k = 0; k < 20; ++k) assert_false(w.record(-10.0 + 0.05 * k, 1.0, 15, 3));
  // ... but three in a row after the step are, at the third window's sixteenth frame.
  for (int k = 20; k < 40; ++k) assert_false(w.record(-10.0 + 0.05 * k, 1.0, 15, 3));
  for (int k = 40; k < 55; ++k) assert_false(w.record(-10.0 + 0.05 * k, 1.0, 15, 3));
  assert_true(w.record(-10.0 + 0.05 * 55, 1.0, 15, 3));
  // A window without a frame ends the run.
  drive::FrameRateWindows gap;
  for (int k = 0; k < 40; ++k) assert_false(gap.record(0.05 * k, 1.0, 15, 3));
  for (int k = 0; k < 20; ++k) assert_false(gap.record(3.0 + 0.05 * k, 1.0, 15, 3));
}

void the_rule_is_validated(void** /*state*/) {
  AxisConfig c = axis_config(1);
  assert_status(drive::validate(c), Status::ok);
  assert_int_equal(drive::node_conflict_limit(1.0, 0.1), 15);
  assert_int_equal(drive::node_conflict_limit(1.0, 0.01), 150);
  AxisConfig bad = c;
  bad.heartbeat_period_s = 0.6;  // a window shorter than two periods
  bad.heartbeat_timeout_s = 2.0;
  assert_status(drive::validate(bad), Status::invalid_argument);
  bad = c;
  bad.heartbeat_timeout_s = 0.19;  // one late heartbeat would be a silent drive
  assert_status(drive::validate(bad), Status::invalid_argument);
  bad.heartbeat_timeout_s = 0.2;
  assert_status(drive::validate(bad), Status::ok);
  // Other send rates: the periods, and the encoder timeouts scaled from the estimate period.
  AxisConfig slow = c;
  drive::set_send_periods(slow, 0.3, 0.08);
  assert_close(slow.heartbeat_period_s, 0.3, 0.0, 0.0);
  assert_close(slow.encoder_period_s, 0.08, 0.0, 0.0);
  assert_close(slow.encoder_stale_timeout_s, 0.4, 1e-15, 0.0);
  assert_close(slow.encoder_timeout_s, 0.8, 1e-15, 0.0);
  AxisConfig same = c;
  drive::set_send_periods(same, c.heartbeat_period_s, c.encoder_period_s);  // the defaults, exactly
  assert_true(same.encoder_stale_timeout_s == c.encoder_stale_timeout_s && same.encoder_timeout_s == c.encoder_timeout_s);
  bad = c;
  bad.conflict_windows = 0;
  assert_status(drive::validate(bad), Status::invalid_argument);
  bad = c;
  bad.conflict_windows = drive::kMaxConflictWindows + 1;
  assert_status(drive::validate(bad), Status::invalid_argument);
  bad = c;
  bad.heartbeat_period_s = 0.0;
  assert_status(drive::validate(bad), Status::invalid_argument);
  bad = c;
  bad.conflict_window_s = std::nan("");
  assert_status(drive::validate(bad), Status::not_finite);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(two_drives_on_one_node_id_are_a_node_conflict),
      cmocka_unit_test(a_drive_set_to_another_wheels_id_is_caught_before_closed_loop),
      cmocka_unit_test(a_healthy_drive_never_trips_the_rule),
      cmocka_unit_test(a_node_babbling_a_drives_heartbeat_is_a_node_conflict),
      cmocka_unit_test(a_clock_stepped_back_starts_the_count_over),
      cmocka_unit_test(the_rule_is_validated),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
