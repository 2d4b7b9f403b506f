// The whole motor path on real vcan: the firmware's RobotBase and DriveBusLink (in this process)
// against the simulator's emulated drives (dfdrives, a child process), and the firmware as a
// process of its own (dfbase) for what needs it killed. Waits are bounded by generous limits so
// a broken build fails instead of hanging; the times that matter (how long a fault took to be
// detected) are read from the firmware's own clock, not from the wall.
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "dfcov/can_bus/drive_bus_link.hpp"
#include "dfcov/drive/robot_base.hpp"
#include "dfcov/runtime/monotonic_clock.hpp"
#include "vcan_env.hpp"
#include "dfcov_test.hpp"

using dfcov::Span;
using dfcov::Status;
using dfcov::can_bus::DriveBusLink;
using dfcov::can_bus::ReceivedFrame;
using dfcov::can_bus::ReceiveOutcome;
using dfcov::can_bus::SocketCanBus;
using dfcov::drive::AxisConfig;
using dfcov::drive::AxisState;
using dfcov::drive::BaseGeometry;
using dfcov::drive::BaseKind;
using dfcov::drive::FaultReason;
using dfcov::drive::RobotBase;
using dfcov::runtime::monotonic_now_s;
using dfcov::test::ChildProcess;

namespace {

constexpr double kPeriod_s = 0.01;
constexpr double kHeartbeatTimeout_s = 0.35;
constexpr double kWheelRadius_m = 0.05;

std::string interface_name() { return dfcov::test::vcan_interface(0); }

std::string output_file(const char* name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir != nullptr ? dir : "/tmp") + "/dfcov_vcan_" + name + "_" +
         std::to_string(getpid()) + ".txt";
}

ChildProcess start_drives(const char* tag, std::vector<std::string> extra = {}) {
  std::vector<std::string> argv{DFCOV_DFDRIVES_PATH, "--interface", interface_name(), "--nodes", "1,2"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  ChildProcess drives(argv, output_file(tag));
  assert_true(drives.started());
  usleep(200000);  // the emulator binds its socket before the firmware's first frame
  return drives;
}

// The firmware side: a differential base on nodes 1 (left) and 2 (right).
struct Firmware {
  RobotBase base;
  DriveBusLink link;

  Firmware() {
    BaseGeometry geometry;
    geometry.kind = BaseKind::differential;
    geometry.wheel_radius_m = kWheelRadius_m;
    geometry.track_width_m = 0.3;
    AxisConfig axes[2];
    for (int i = 0; i < 2; ++i) {
      axes[i].node_id = static_cast<std::uint8_t>(i + 1);
      axes[i].max_speed_revps = 10.0;
      axes[i].heartbeat_timeout_s = kHeartbeatTimeout_s;
    }
    assert_int_equal(base.configure(geometry, Span<const AxisConfig>(axes)), 0);
    assert_int_equal(link.open(interface_name().c_str(), base), 0);
  }

  // Runs the control loop (command, service, sleep one period) until `done` or `limit_s`.
  template <typename Done>
  bool run_until(double limit_s, double forward_mps, Done done) {
    const double end_s = monotonic_now_s() + limit_s;
    while (monotonic_now_s() < end_s) {
      base.command_unicycle(forward_mps, 0.0);
      link.service(monotonic_now_s());
      if (done()) return true;
      usleep(static_cast<useconds_t>(kPeriod_s * 1e6));
    }
    return false;
  }
  void run_for(double duration_s, double forward_mps) {
    run_until(duration_s, forward_mps, [] { return false; });
  }
};

void bring_up_then_set_points_out_and_encoder_feedback_back(void**) {
  ChildProcess drives = start_drives("bringup");
  Firmware fw;
  assert_int_equal(fw.base.start(monotonic_now_s()), 0);
  assert_true(fw.run_until(3.0, 0.0, [&] { return fw.base.health().ok; }));
  for (std::size_t i = 0; i < 2; ++i) {
    assert_int_equal(static_cast<int>(fw.base.axis(i).state()), static_cast<int>(AxisState::running));
  }

  // 0.2 m/s on 5 cm wheels is 0.6366 rev/s per wheel; the emulated motors (τ = 50 ms) get
  // there well within a second and the encoders report it back.
  const double expected_revps = 0.2 / (2.0 * M_PI * kWheelRadius_m);
  fw.run_for(1.5, 0.2);
  for (std::size_t i = 0; i < 2; ++i) {
    const double measured = fw.base.axis(i).feedback().velocity_revps;
    assert_true(std::fabs(measured - expected_revps) < 0.02 * expected_revps);
    assert_true(fw.base.axis(i).feedback_fresh(monotonic_now_s()));
  }
  // Odometry moved forward, straight.
  const dfcov::Pose& pose = fw.base.odometry();
  assert_true(pose.x_m > 0.15 && pose.x_m < 0.35);
  assert_true(std::fabs(pose.y_m) < 0.01 && std::fabs(pose.theta_rad) < 0.02);
  assert_true(fw.base.counters().malformed == 0);

  // An orderly stop leaves both drives idle without error.
  fw.base.stop(monotonic_now_s());
  fw.run_for(0.3, 0.0);
  drives.signal(SIGTERM);
  assert_int_equal(drives.wait(), 0);
  const std::string report = drives.output();
  assert_non_null(std::strstr(report.c_str(), "axis node=1 state=1 error=0x00000000"));
  assert_non_null(std::strstr(report.c_str(), "axis node=2 state=1 error=0x00000000"));
}

// Reads heartbeats of nodes 1 and 2 until both report `error_bits` in idle, or the limit.
bool wait_for_heartbeats(SocketCanBus& listener, std::uint32_t error_bits, double limit_s) {
  bool seen[3] = {false, false, false};
  const double end_s = monotonic_now_s() + limit_s;
  ReceivedFrame received;
  while (monotonic_now_s() < end_s) {
    if (listener.receive(received) != ReceiveOutcome::frame) {
      usleep(1000);
      continue;
    }
    dfcov::can::Message m;
    if (!is_ok(dfcov::can::decode(received.frame, m)) || m.command != dfcov::can::CommandId::heartbeat) continue;
    if (m.node_id >= 1 && m.node_id <= 2) {
      seen[m.node_id] = (m.axis_error & error_bits) == error_bits && m.axis_state == dfcov::can::kAxisStateIdle;
    }
    if (seen[1] && seen[2]) return true;
  }
  return false;
}

void killed_firmware_is_stopped_by_the_drive_watchdogs(void**) {
  ChildProcess drives = start_drives("watchdog_drives");
  const std::uint8_t nodes[] = {1, 2};
  SocketCanBus listener;
  assert_int_equal(listener.open(interface_name().c_str(), Span<const std::uint8_t>(nodes)), 0);
  ChildProcess firmware({DFCOV_DFBASE_PATH, "--interface", interface_name(), "--nodes", "1,2",
                         "--forward-mps", "0.2", "--duration-s", "60"},
                        output_file("watchdog_firmware"));
  assert_true(firmware.started());
  // Running: both drives in closed loop without error.
  const double end_s = monotonic_now_s() + 3.0;
  bool closed_loop[3] = {false, false, false};
  ReceivedFrame received;
  while (!(closed_loop[1] && closed_loop[2]) && monotonic_now_s() < end_s) {
    if (listener.receive(received) != ReceiveOutcome::frame) {
      usleep(1000);
      continue;
    }
    dfcov::can::Message m;
    if (is_ok(dfcov::can::decode(received.frame, m)) && m.command == dfcov::can::CommandId::heartbeat &&
        m.node_id <= 2) {
      closed_loop[m.node_id] = m.axis_state == dfcov::can::kAxisStateClosedLoop && m.axis_error == 0;
    }
  }
  assert_true(closed_loop[1] && closed_loop[2]);
  usleep(500000);

  firmware.signal(SIGKILL);  // no orderly stop: the set-points simply cease
  assert_int_equal(firmware.wait(), 128 + SIGKILL);
  assert_true(wait_for_heartbeats(listener, dfcov::can::kAxisErrorWatchdogExpired, 2.0));

  drives.signal(SIGTERM);
  assert_int_equal(drives.wait(), 0);
  const std::string report = drives.output();
  assert_non_null(std::strstr(report.c_str(), "axis node=1 state=1 error=0x01000000"));
  assert_non_null(std::strstr(report.c_str(), "axis node=2 state=1 error=0x01000000"));
  assert_non_null(std::strstr(report.c_str(), "watchdog_trips=1"));
}

// Runs to steady speed, then waits for the scheduled drive fault and checks what the firmware
// concluded, how quickly (in its own clock) and that the healthy wheel was told to stop.
void expect_fault_detected(const char* tag, const std::string& fault, FaultReason reason,
                           double detect_within_s) {
  ChildProcess drives = start_drives(tag, {"--fault", fault});
  Firmware fw;
  fw.base.start(monotonic_now_s());
  assert_true(fw.run_until(3.0, 0.0, [&] { return fw.base.health().ok; }));
  const double fault_at_s = monotonic_now_s() - 0.2 + 1.0;  // dfdrives started ~0.2 s ago
  assert_true(fw.run_until(4.0, 0.2, [&] { return !fw.base.health().ok; }));
  const double detected_s = monotonic_now_s();

  const dfcov::drive::BaseHealth health = fw.base.health();
  assert_int_equal(health.node_id, 2);
  assert_int_equal(static_cast<int>(health.reason), static_cast<int>(reason));
  assert_true(detected_s - fault_at_s < detect_within_s);
  // The other wheel is commanded to zero and its motor comes to rest.
  fw.run_for(0.8, 0.2);
  assert_true(std::fabs(fw.base.axis(0).velocity_setpoint_revps()) < 1e-12 ||
              fw.base.axis(0).state() != AxisState::running);
  assert_true(std::fabs(fw.base.axis(0).feedback().velocity_revps) < 0.02);
}

void silent_drive_is_detected_and_the_other_wheel_stopped(void**) {
  // Silence is noticed after heartbeat_timeout_s without a heartbeat (one heartbeat period of
  // 0.1 s may already have passed since the last one, and the loop polls every 10 ms).
  expect_fault_detected("silent", "2:silent:1.0", FaultReason::drive_silent, kHeartbeatTimeout_s + 0.3);
}

void drive_error_is_detected_and_the_other_wheel_stopped(void**) {
  // An error shows in the next heartbeat: within one heartbeat period.
  expect_fault_detected("error", "2:error:1.0", FaultReason::drive_error, 0.1 + 0.3);
}

void malformed_frames_are_rejected_and_counted(void**) {
  ChildProcess drives = start_drives("corrupt", {"--fault", "2:corrupt:1.0"});
  Firmware fw;
  fw.base.start(monotonic_now_s());
  assert_true(fw.run_until(3.0, 0.0, [&] { return fw.base.health().ok; }));
  assert_int_equal(fw.base.counters().malformed, 0);
  // Corrupt heartbeats are no heartbeats: the drive falls silent to the firmware.
  assert_true(fw.run_until(3.0, 0.2, [&] { return !fw.base.health().ok; }));
  assert_true(fw.base.counters().malformed > 10);
  assert_int_equal(fw.base.health().node_id, 2);
  assert_int_equal(static_cast<int>(fw.base.health().reason), static_cast<int>(FaultReason::drive_silent));
  assert_true(fw.link.counters().frames_refused >= fw.base.counters().malformed);
}

void a_cleared_drive_error_is_recovered_by_restart(void**) {
  // The hardware fault lasts 0.7 s; the error bit stays latched until Clear_Errors, which the
  // firmware's recovery sends recovery_backoff_s (1 s) after it saw the fault.
  ChildProcess drives = start_drives("recover", {"--fault", "2:error:0.8", "--fault", "2:none:1.5"});
  Firmware fw;
  fw.base.start(monotonic_now_s());
  assert_true(fw.run_until(3.0, 0.0, [&] { return fw.base.health().ok; }));
  assert_true(fw.run_until(3.0, 0.0, [&] { return !fw.base.health().ok; }));
  assert_true(fw.base.axis(1).recovery_pending());
  const double due_s = fw.base.axis(1).recovery_due_s();  // the firmware's clock
  assert_true(fw.run_until(3.0, 0.0, [&] { return fw.base.axis(1).state() != AxisState::faulted; }));
  assert_true(monotonic_now_s() >= due_s);  // not before the recovery delay
  assert_true(fw.run_until(3.0, 0.0, [&] { return fw.base.health().ok; }));
  assert_int_equal(fw.base.axis(1).counters().recoveries, 1);
  // The owner's restart works as well, and is what brings back an exhausted axis.
  fw.base.estop(monotonic_now_s());
  fw.run_for(0.2, 0.0);
  fw.base.clear_errors_and_restart(monotonic_now_s());
  assert_true(fw.run_until(3.0, 0.0, [&] { return fw.base.health().ok; }));
}

void candump_reads_the_bus_traffic(void**) {
  ChildProcess drives = start_drives("candump_drives");
  ChildProcess candump({"/usr/bin/candump", interface_name()}, output_file("candump"));
  assert_true(candump.started());
  Firmware fw;
  fw.base.start(monotonic_now_s());
  assert_true(fw.run_until(3.0, 0.0, [&] { return fw.base.health().ok; }));
  fw.run_for(0.5, 0.2);
  candump.signal(SIGINT);  // candump's own way to stop: it flushes and exits 0
  assert_int_equal(candump.wait(), 0);
  const std::string dump = candump.output();
  // Node 2's heartbeat in closed loop (SYSTEM.md's known vector) and node 1's velocity
  // set-points (id 0x02D), as candump prints them.
  assert_non_null(std::strstr(dump.c_str(), "041   [8]  00 00 00 00 08 00 01 00"));
  assert_non_null(std::strstr(dump.c_str(), "02D   [8]"));
}

}  // namespace

int main() {
  const CMUnitTest tests[] = {
      cmocka_unit_test_teardown(bring_up_then_set_points_out_and_encoder_feedback_back, dfcov::test::kill_all_children),
      cmocka_unit_test_teardown(killed_firmware_is_stopped_by_the_drive_watchdogs, dfcov::test::kill_all_children),
      cmocka_unit_test_teardown(silent_drive_is_detected_and_the_other_wheel_stopped, dfcov::test::kill_all_children),
      cmocka_unit_test_teardown(drive_error_is_detected_and_the_other_wheel_stopped, dfcov::test::kill_all_children),
      cmocka_unit_test_teardown(malformed_frames_are_rejected_and_counted, dfcov::test::kill_all_children),
      cmocka_unit_test_teardown(a_cleared_drive_error_is_recovered_by_restart, dfcov::test::kill_all_children),
      cmocka_unit_test_teardown(candump_reads_the_bus_traffic, dfcov::test::kill_all_children),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
