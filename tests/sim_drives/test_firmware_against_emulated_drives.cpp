// The firmware's RobotBase against the simulator's DriveBank with no sockets in between: the
// two sides' frames are exchanged every control period in simulated time, so the whole
// protocol (bring-up, streaming, feedback, faults, watchdog) is checked deterministically.
// The vcan tests repeat the important cases over real SocketCAN.
#include <cmath>

#include "dfcov/drive/robot_base.hpp"
#include "drives/drive_bank.hpp"
#include "drives/frame_sink.hpp"
#include "dfcov_test.hpp"

using dfcov::Span;
using namespace dfcov;

namespace {

constexpr double kPeriod_s = 0.01;
constexpr double kWheelRadius_m = 0.05;

struct Loop {
  drive::RobotBase base;
  drive::FrameOutbox outbox;
  sim::DriveBank bank;
  sim::FrameBuffer<256> drive_frames;
  // A second drive answering for node 1 (a misconfigured ODrive), when twin_on.
  sim::DriveBank twin;
  bool twin_on = false;
  double now_s = 0.0;
  bool firmware_alive = true;

  // What the drives send at (EmulatedAxisConfig's periods) and what the firmware is told
  // (drive::set_send_periods, with a heartbeat timeout of 3.5 periods), when not the defaults.
  struct Rates {
    double heartbeat_period_s = 0.1;
    double encoder_period_s = 0.01;
  };
  explicit Loop(drive::WatchdogPolicy policy = drive::WatchdogPolicy::require_verified, const Rates* drives = nullptr,
                const Rates* firmware = nullptr) {
    drive::BaseGeometry geometry;
    geometry.kind = drive::BaseKind::differential;
    geometry.wheel_radius_m = kWheelRadius_m;
    geometry.track_width_m = 0.3;
    drive::AxisConfig axes[2];
    sim::EmulatedAxisConfig emulated[2];
    for (int i = 0; i < 2; ++i) {
      axes[i].node_id = static_cast<std::uint8_t>(i + 1);
      axes[i].max_speed_revps = 10.0;
      axes[i].watchdog_policy = policy;
      emulated[i].node_id = axes[i].node_id;  // factory watchdog: off
      if (drives != nullptr) {
        emulated[i].heartbeat_period_s = drives->heartbeat_period_s;
        emulated[i].encoder_period_s = drives->encoder_period_s;
      }
      if (firmware != nullptr) {
        drive::set_send_periods(axes[i], firmware->heartbeat_period_s, firmware->encoder_period_s);
        axes[i].heartbeat_timeout_s = 3.5 * firmware->heartbeat_period_s;
      }
    }
    assert_int_equal(base.configure(geometry, Span<const drive::AxisConfig>(axes)), 0);
    assert_int_equal(bank.configure(Span<const sim::EmulatedAxisConfig>(emulated)), 0);
  }

  // One control period: drive frames of the last period reach the firmware, which commands
  // and polls; its frames reach the drives, which then run to the end of the period.
  void step(double forward_mps) {
    if (firmware_alive) {
      for (const sim::TimedFrame& f : drive_frames) base.on_frame(f.frame, f.at_s);
      base.command_unicycle(forward_mps, 0.0);
      base.poll(now_s, outbox);
      for (const can::Frame& f : outbox) {
        bank.on_frame(f, now_s);
        if (twin_on) twin.on_frame(f, now_s);
      }
      outbox.clear();
    }
    drive_frames.clear();
    now_s += kPeriod_s;
    bank.advance(now_s, drive_frames);
    if (twin_on) twin.advance(now_s, drive_frames);
  }
  // From now on a second drive on node 1 powers up phase_s after the next period begins (its
  // heartbeats and encoder estimates run on their own schedule) and hears node 1's commands.
  void add_twin_on_node_1(double phase_s) {
    sim::EmulatedAxisConfig c;
    c.node_id = 1;
    assert_int_equal(twin.configure(Span<const sim::EmulatedAxisConfig>(&c, 1)), 0);
    assert_int_equal(twin.advance(now_s + phase_s, drive_frames), 0);
    twin_on = true;
  }
  template <typename Done>
  bool run_until(double limit_s, double forward_mps, Done done) {
    const double end_s = now_s + limit_s;
    while (now_s < end_s) {
      step(forward_mps);
      if (done()) return true;
    }
    return false;
  }
  void run_for(double duration_s, double forward_mps) {
    run_until(duration_s, forward_mps, [] { return false; });
  }
};

void bring_up_and_drive_forward(void**) {
  Loop loop;
  assert_int_equal(loop.base.start(loop.now_s), 0);
  assert_true(loop.run_until(1.0, 0.0, [&] { return loop.base.health().ok; }));
  loop.run_for(2.0, 0.2);
  const double expected_revps = 0.2 / (2.0 * M_PI * kWheelRadius_m);
  for (std::size_t i = 0; i < 2; ++i) {
    assert_true(std::fabs(loop.bank.axis(i).velocity_revps() - expected_revps) < 1e-3);
    assert_true(std::fabs(loop.base.axis(i).feedback().velocity_revps - expected_revps) < 1e-3);
  }
  // 2 s at 0.2 m/s less the motors' first-order lag (τ = 50 ms): about 0.39 m.
  assert_true(std::fabs(loop.base.odometry().x_m - (0.4 - 0.2 * 0.05)) < 0.01);
  assert_int_equal(loop.base.counters().malformed, 0);
}

void firmware_death_trips_both_watchdogs(void**) {
  Loop loop;
  loop.base.start(loop.now_s);
  assert_true(loop.run_until(1.0, 0.0, [&] { return loop.base.health().ok; }));
  loop.run_for(1.0, 0.2);
  loop.firmware_alive = false;
  loop.run_for(0.2, 0.0);  // within the 0.25 s watchdog: still running
  assert_int_equal(loop.bank.axis(0).axis_state(), can::kAxisStateClosedLoop);
  loop.run_for(0.1, 0.0);
  for (std::size_t i = 0; i < 2; ++i) {
    assert_int_equal(loop.bank.axis(i).axis_state(), can::kAxisStateIdle);
    assert_true((loop.bank.axis(i).axis_error() & can::kAxisErrorWatchdogExpired) != 0);
  }
  loop.run_for(1.0, 0.0);
  assert_true(std::fabs(loop.bank.axis(0).velocity_revps()) < 1e-3);  // coasted to rest
}

// The drives power up with their watchdog off, as real ones do; it is the firmware's bring-up
// that turns it on. Without that (a drive trusted to be configured, but not), the death of the
// firmware leaves the wheels turning.
void the_firmware_turns_the_drive_watchdog_on(void**) {
  Loop loop;
  for (std::size_t i = 0; i < 2; ++i) assert_false(loop.bank.axis(i).watchdog_enabled());
  loop.base.start(loop.now_s);
  assert_true(loop.run_until(1.0, 0.0, [&] { return loop.base.health().ok; }));
  for (std::size_t i = 0; i < 2; ++i) {
    assert_true(loop.bank.axis(i).watchdog_enabled());
    assert_close(loop.bank.axis(i).watchdog_timeout_s(), 0.25, 0.0, 0.0);
    assert_true(loop.base.axis(i).watchdog_ready());
  }

  Loop unconfigured(drive::WatchdogPolicy::trust_drive_config);
  unconfigured.base.start(unconfigured.now_s);
  assert_true(unconfigured.run_until(1.0, 0.0, [&] { return unconfigured.base.health().ok; }));
  unconfigured.run_for(1.0, 0.2);
  unconfigured.firmware_alive = false;
  unconfigured.run_for(5.0, 0.0);
  for (std::size_t i = 0; i < 2; ++i) {
    assert_int_equal(unconfigured.bank.axis(i).axis_state(), can::kAxisStateClosedLoop);
    assert_true(std::fabs(unconfigured.bank.axis(i).velocity_revps()) > 0.5);
  }
}

// A transient drive error (the emulator's fault injection, then the fault gone) is recovered
// without anyone calling clear_errors_and_restart; a lasting one is retried a bounded number of
// times, with growing delays, and then the robot stays stopped.
void a_transient_fault_is_recovered_and_a_lasting_one_is_given_up(void**) {
  Loop loop;
  loop.base.start(loop.now_s);
  assert_true(loop.run_until(1.0, 0.2, [&] { return loop.base.health().ok; }));
  loop.run_for(0.5, 0.2);
  assert_int_equal(loop.bank.inject(2, sim::DriveFault::error, loop.now_s), 0);
  assert_true(loop.run_until(0.2, 0.2, [&] { return !loop.base.health().ok; }));
  const double fault_s = loop.now_s;
  assert_true(loop.base.axis(1).recovery_pending());
  loop.run_for(0.3, 0.2);
  assert_int_equal(loop.bank.inject(2, sim::DriveFault::none, loop.now_s), 0);  // the hardware is fine again
  // Recovery 1 s after the fault; the bring-up takes a few periods and one heartbeat.
  assert_true(loop.run_until(2.0, 0.2, [&] { return loop.base.health().ok; }));
  assert_true(loop.now_s - fault_s >= 1.0 && loop.now_s - fault_s <= 1.0 + 0.2);
  assert_int_equal(loop.base.axis(1).counters().recoveries, 1);
  loop.run_for(1.0, 0.2);
  const double expected_revps = 0.2 / (2.0 * M_PI * kWheelRadius_m);
  assert_true(std::fabs(loop.bank.axis(1).velocity_revps() - expected_revps) < 1e-2);

  // A lasting gate-driver fault: Clear_Errors cannot clear it, so each recovery's bring-up
  // times out. The budget is 3 recoveries a minute and one is spent: two more (after 2 and
  // 4 s, the delay doubling with each), then the axis stays faulted.
  assert_int_equal(loop.bank.inject(2, sim::DriveFault::error, loop.now_s), 0);
  assert_true(loop.run_until(0.2, 0.2, [&] { return !loop.base.health().ok; }));
  assert_true(loop.run_until(30.0, 0.2, [&] { return loop.base.health().recovery_exhausted; }));
  assert_int_equal(loop.base.axis(1).counters().recoveries, 3);
  assert_int_equal(static_cast<int>(loop.base.health().reason), static_cast<int>(drive::FaultReason::bringup_timeout));
  assert_int_equal(loop.base.health().axis_error, 0x20);  // DRV_FAULT, still reported
  loop.run_for(20.0, 0.2);
  assert_int_equal(loop.base.axis(1).counters().recoveries, 3);
  assert_int_equal(static_cast<int>(loop.base.axis(1).state()), static_cast<int>(drive::AxisState::faulted));
  for (std::size_t i = 0; i < 2; ++i) assert_true(std::fabs(loop.bank.axis(i).velocity_revps()) < 1e-3);
}

void each_drive_fault_stops_the_robot(void**) {
  const sim::DriveFault faults[] = {sim::DriveFault::silent, sim::DriveFault::error,
                                    sim::DriveFault::corrupt_frames};
  const drive::FaultReason expected[] = {drive::FaultReason::drive_silent, drive::FaultReason::drive_error,
                                         drive::FaultReason::drive_silent};
  for (int k = 0; k < 3; ++k) {
    Loop loop;
    loop.base.start(loop.now_s);
    assert_true(loop.run_until(1.0, 0.0, [&] { return loop.base.health().ok; }));
    loop.run_for(1.0, 0.2);
    const double fault_s = loop.now_s;
    assert_int_equal(loop.bank.inject(2, faults[k], fault_s), 0);
    assert_true(loop.run_until(1.0, 0.2, [&] { return !loop.base.health().ok; }));
    assert_int_equal(loop.base.health().node_id, 2);
    assert_int_equal(static_cast<int>(loop.base.health().reason), static_cast<int>(expected[k]));
    // Detection within the stated bounds: an error in the next heartbeat (0.1 s), silence
    // after heartbeat_timeout_s (0.35 s) plus up to one heartbeat period.
    const double bound_s = faults[k] == sim::DriveFault::error ? 0.1 + 2 * kPeriod_s : 0.45 + 2 * kPeriod_s;
    assert_true(loop.now_s - fault_s <= bound_s);
    loop.run_for(1.0, 0.2);
    assert_true(std::fabs(loop.bank.axis(0).velocity_revps()) < 1e-3);  // the healthy wheel stopped
    if (faults[k] == sim::DriveFault::corrupt_frames) assert_true(loop.base.counters().malformed > 10);
  }
}

void scheduled_faults_act_on_time(void**) {
  Loop loop;
  assert_int_equal(loop.bank.schedule_fault(2, sim::DriveFault::silent, 1.0), 0);
  loop.base.start(loop.now_s);
  assert_true(loop.run_until(1.0, 0.2, [&] { return loop.base.health().ok; }));
  assert_true(loop.run_until(2.0, 0.2, [&] { return !loop.base.health().ok; }));
  assert_true(loop.now_s > 1.0 + 0.35 && loop.now_s <= 1.0 + 0.45 + 2 * kPeriod_s);
  assert_int_equal(static_cast<int>(loop.base.health().reason), static_cast<int>(drive::FaultReason::drive_silent));
}

// Two drives on node 1 (a misconfigured ODrive), both powered up with the robot and both
// obeying node 1's commands. Before the node-conflict rule the firmware took both drives'
// heartbeats and estimates as node 1's and drove on; now it faults node 1 as node_conflict once
// the estimates have come at twice the rate for three windows, stops every wheel (both drives on node 1 hear the stop
// sequence) and holds it: no automatic recovery.
void two_drives_on_one_node_id_stop_the_robot(void**) {
  Loop loop;
  loop.add_twin_on_node_1(0.0437);
  loop.base.start(loop.now_s);
  assert_true(loop.run_until(0.3, 0.2, [&] { return loop.base.health().ok; }));  // not yet told apart
  assert_true(loop.run_until(5.0, 0.2, [&] { return !loop.base.health().ok; }));
  std::printf("two drives on node 1: node conflict at %.3f s\n", loop.now_s);
  // Windows of 1 s from the first frame: two crowded, and the third's 151st estimate at 200 a
  // second, 0.75 s in.
  assert_true(loop.now_s >= 2.75 && loop.now_s <= 2.75 + 0.15);
  const drive::BaseHealth h = loop.base.health();
  assert_int_equal(h.node_id, 1);
  assert_int_equal(static_cast<int>(h.reason), static_cast<int>(drive::FaultReason::node_conflict));
  loop.run_for(1.0, 0.2);
  assert_true(std::fabs(loop.bank.axis(0).velocity_revps()) < 1e-3);
  assert_true(std::fabs(loop.bank.axis(1).velocity_revps()) < 1e-3);
  assert_true(std::fabs(loop.twin.axis(0).velocity_revps()) < 1e-3);
  assert_int_equal(loop.twin.axis(0).axis_state(), can::kAxisStateIdle);
  loop.run_for(10.0, 0.2);
  assert_int_equal(static_cast<int>(loop.base.axis(0).state()), static_cast<int>(drive::AxisState::faulted));
  assert_int_equal(static_cast<int>(loop.base.axis(0).fault_reason()), static_cast<int>(drive::FaultReason::node_conflict));
  assert_int_equal(loop.base.axis(0).counters().recoveries, 0);
  assert_int_equal(loop.bank.axis(0).axis_state(), can::kAxisStateIdle);
}

// Drives configured to send at other rates than ODrive's defaults. Told nothing, the firmware
// takes twice the rates for a second drive on the node (node_conflict), and estimates at 12.5 Hz
// for a stalled encoder (encoder_stale). Told the rates (agent file can.heartbeat_period_s and
// encoder_period_s), it drives them for ten seconds without one crowded frame or fault.
void drives_at_other_rates_run_once_the_firmware_knows_them(void**) {
  struct Case {
    Loop::Rates drives;
    drive::FaultReason untold;
  };
  const Case cases[] = {{{0.05, 0.005}, drive::FaultReason::node_conflict},
                        {{0.3, 0.08}, drive::FaultReason::encoder_stale}};
  for (const Case& c : cases) {
    {
      Loop untold(drive::WatchdogPolicy::require_verified, &c.drives);
      untold.base.start(untold.now_s);
      assert_true(untold.run_until(6.0, 0.2, [&] {
        return untold.base.axis(0).state() == drive::AxisState::faulted ||
               untold.base.axis(1).state() == drive::AxisState::faulted;
      }));
      const drive::BaseHealth h = untold.base.health();
      std::printf("drives at %.3f / %.3f s, firmware not told: %s at %.2f s\n", c.drives.heartbeat_period_s,
                  c.drives.encoder_period_s, drive::fault_reason_name(h.reason), untold.now_s);
      assert_int_equal(static_cast<int>(h.reason), static_cast<int>(c.untold));
    }
    Loop told(drive::WatchdogPolicy::require_verified, &c.drives, &c.drives);
    told.base.start(told.now_s);
    assert_true(told.run_until(3.0, 0.0, [&] { return told.base.health().ok; }));
    told.run_for(10.0, 0.2);
    assert_true(told.base.health().ok);
    const double expected_revps = 0.2 / (2.0 * M_PI * kWheelRadius_m);
    for (std::size_t i = 0; i < 2; ++i) {
      assert_int_equal(told.base.axis(i).counters().crowded_frames, 0);
      assert_int_equal(told.base.axis(i).counters().recoveries, 0);
      assert_true(std::fabs(told.bank.axis(i).velocity_revps() - expected_revps) < 1e-3);
    }
  }
}

// A babbling drive (DriveFault::flood). With its own heartbeat id, which wins arbitration against
// node 2's estimates: encoder_stale at the first heartbeat 50 ms after the last estimate, and
// once the flood has crowded three windows, the recovery's bring-up meets a node conflict,
// which is held. With id 0, which wins arbitration
// against every frame of the robot: no drive's frame reaches the firmware and no set-point
// reaches a drive, so the firmware finds both drives silent and the drives' own watchdogs (which
// bring-up configured) stop the wheels.
void a_flooding_drive_stops_the_robot(void**) {
  {
    Loop loop;
    loop.base.start(loop.now_s);
    assert_true(loop.run_until(1.0, 0.2, [&] { return loop.base.health().ok; }));
    loop.run_for(1.0, 0.2);
    const double flood_s = loop.now_s;
    assert_int_equal(loop.bank.inject(2, sim::DriveFault::flood, flood_s), 0);
    assert_true(loop.run_until(0.1, 0.2, [&] { return !loop.base.health().ok; }));
    std::printf("flood: %s at %.3f s\n", drive::fault_reason_name(loop.base.health().reason), loop.now_s - flood_s);
    assert_true(loop.now_s - flood_s <= 0.05 + 2 * kPeriod_s + 1e-9);
    assert_int_equal(loop.base.health().node_id, 2);
    assert_int_equal(static_cast<int>(loop.base.health().reason), static_cast<int>(drive::FaultReason::encoder_stale));
    loop.run_for(1.0, 0.2);
    assert_true(std::fabs(loop.bank.axis(0).velocity_revps()) < 1e-3);  // the healthy wheel stopped
    // Node 2 hears nothing of the robot under its own flood (every command id of node 2 is above
    // its heartbeat id): its watchdog idles it.
    assert_true(std::fabs(loop.bank.axis(1).velocity_revps()) < 1e-3);
    assert_true((loop.bank.axis(1).axis_error() & can::kAxisErrorWatchdogExpired) != 0);
    loop.run_for(3.0, 0.2);
    assert_int_equal(static_cast<int>(loop.base.axis(1).fault_reason()), static_cast<int>(drive::FaultReason::node_conflict));
    assert_false(loop.base.axis(1).recovery_pending());
    assert_true(std::fabs(loop.bank.axis(0).velocity_revps()) < 1e-3);
  }
  {
    Loop loop;
    sim::EmulatedAxisConfig emulated[2];
    for (int i = 0; i < 2; ++i) emulated[i].node_id = static_cast<std::uint8_t>(i + 1);
    emulated[1].flood_can_id = 0;
    assert_int_equal(loop.bank.configure(Span<const sim::EmulatedAxisConfig>(emulated)), 0);
    loop.base.start(loop.now_s);
    assert_true(loop.run_until(1.0, 0.2, [&] { return loop.base.health().ok; }));
    loop.run_for(1.0, 0.2);
    const double flood_s = loop.now_s;
    assert_int_equal(loop.bank.inject(2, sim::DriveFault::flood, flood_s), 0);
    assert_true(loop.run_until(1.0, 0.2, [&] { return !loop.base.health().ok; }));
    // Silence: after heartbeat_timeout_s (0.35 s) plus up to one heartbeat period.
    assert_true(loop.now_s - flood_s <= 0.45 + 2 * kPeriod_s);
    assert_int_equal(static_cast<int>(loop.base.health().reason), static_cast<int>(drive::FaultReason::drive_silent));
    loop.run_for(0.3, 0.2);
    for (std::size_t i = 0; i < 2; ++i) {
      assert_int_equal(static_cast<int>(loop.base.axis(i).fault_reason()), static_cast<int>(drive::FaultReason::drive_silent));
      assert_true((loop.bank.axis(i).axis_error() & can::kAxisErrorWatchdogExpired) != 0);
    }
    // The recoveries' bring-ups (1 s after the faults) reach no drive while the flood lasts.
    loop.run_for(2.0, 0.2);
    assert_false(loop.base.health().ok);
    for (std::size_t i = 0; i < 2; ++i) {
      assert_true(std::fabs(loop.bank.axis(i).velocity_revps()) < 1e-3);
      assert_int_equal(loop.bank.axis(i).axis_state(), can::kAxisStateIdle);
    }
    // The flood reached the firmware (no kernel filter here) and was refused: command 0 is none
    // of CAN Simple's.
    assert_true(loop.base.counters().malformed + loop.base.counters().unknown_node > 1000);
    assert_true(loop.bank.frames_lost_to_flood() > 100);
  }
}

}  // namespace

int main() {
  const CMUnitTest tests[] = {
      cmocka_unit_test(bring_up_and_drive_forward),
      cmocka_unit_test(firmware_death_trips_both_watchdogs),
      cmocka_unit_test(the_firmware_turns_the_drive_watchdog_on),
      cmocka_unit_test(a_transient_fault_is_recovered_and_a_lasting_one_is_given_up),
      cmocka_unit_test(each_drive_fault_stops_the_robot),
      cmocka_unit_test(scheduled_faults_act_on_time),
      cmocka_unit_test(two_drives_on_one_node_id_stop_the_robot),
      cmocka_unit_test(a_flooding_drive_stops_the_robot),
      cmocka_unit_test(drives_at_other_rates_run_once_the_firmware_knows_them),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
