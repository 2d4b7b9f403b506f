// Two CAN fault campaigns end to end on real vcan: the firmware's RobotBase and DriveBusLink (in
// this process) against the simulator's emulated drives (dfdrives, child processes).
//  - a drive that answers for another node id: a second dfdrives with a drive on node 1 joins a
//    robot that has driven for seconds without a false alarm; the firmware faults node 1 as
//    node_conflict, stops every wheel and holds it (no automatic recovery);
//  - a drive that floods the bus: node 2 babbles under id 0 (dfdrives --fault 2:flood,
//    --flood-can-id 0), which on a real bus wins arbitration against every frame of the robot
//    and which dfdrives emulates by letting no higher id reach or leave its drives: both drives
//    fall silent to the firmware and their own watchdogs stop the wheels; and babbling under
//    its own heartbeat id, which passes the firmware's kernel filter and starves node 2's
//    estimates: encoder_stale at once, then a node conflict, held, and the control loop keeps
//    its period;
//  - the receive side is bounded: one service() reads at most kMaxFramesPerService frames and
//    what it leaves is read later or counted as dropped by the kernel.
// Waits are bounded so a broken build fails instead of hanging; detection times are read from
// the firmware's own clock.
#include <linux/can.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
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
using dfcov::can_bus::DriveBusLink;
using dfcov::drive::AxisConfig;
using dfcov::drive::AxisState;
using dfcov::drive::BaseGeometry;
using dfcov::drive::BaseKind;
using dfcov::drive::FaultReason;
using dfcov::drive::RobotBase;
using dfcov::runtime::monotonic_now_s;
using dfcov::test::ChildProcess;
namespace can = dfcov::can;

namespace {

constexpr double kPeriod_s = 0.01;

std::string interface_name() { return dfcov::test::vcan_interface(0); }

std::string output_file(const std::string& name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir != nullptr ? dir : "/tmp") + "/dfcov_vcan_faults_" + name + "_" +
         std::to_string(getpid()) + ".txt";
}

// Starts dfdrives and waits until it has bound its socket and started its clock (it says so
// on its first line), calling `wait` (2 ms of sleep, or a control period of a running robot)
// until then; *clock_origin_s is when that was seen, in this process's clock.
template <typename Wait>
ChildProcess start_drives(const std::string& tag, std::vector<std::string> args, double* clock_origin_s, Wait wait) {
  std::vector<std::string> argv{DFCOV_DFDRIVES_PATH, "--interface", interface_name()};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess drives(argv, output_file(tag));
  assert_true(drives.started());
  const double limit_s = monotonic_now_s() + 5.0;
  while (std::strstr(drives.output().c_str(), " axes on ") == nullptr && monotonic_now_s() < limit_s) wait();
  assert_non_null(std::strstr(drives.output().c_str(), " axes on "));
  if (clock_origin_s != nullptr) *clock_origin_s = monotonic_now_s();
  return drives;
}

ChildProcess start_drives(const std::string& tag, std::vector<std::string> args, double* clock_origin_s = nullptr) {
  return start_drives(tag, std::move(args), clock_origin_s, [] { usleep(2000); });
}

struct Firmware {
  RobotBase base;
  DriveBusLink link;
  double max_service_s = 0.0;  // the longest service() seen

  Firmware() {
    BaseGeometry geometry;
    geometry.kind = BaseKind::differential;
    geometry.wheel_radius_m = 0.05;
    geometry.track_width_m = 0.3;
    AxisConfig axes[2];
    for (int i = 0; i < 2; ++i) {
      axes[i].node_id = static_cast<std::uint8_t>(i + 1);
      axes[i].max_speed_revps = 10.0;
    }
    assert_int_equal(base.configure(geometry, Span<const AxisConfig>(axes)), 0);
    assert_int_equal(link.open(interface_name().c_str(), base), 0);
  }

  template <typename Done>
  bool run_until(double limit_s, double forward_mps, Done done) {
    const double end_s = monotonic_now_s() + limit_s;
    while (monotonic_now_s() < end_s) {
      base.command_unicycle(forward_mps, 0.0);
      const double before_s = monotonic_now_s();
      link.service(before_s);
      const double took_s = monotonic_now_s() - before_s;
      if (took_s > max_service_s) max_service_s = took_s;
      if (done()) return true;
      usleep(static_cast<useconds_t>(kPeriod_s * 1e6));
    }
    return false;
  }
  void run_for(double duration_s, double forward_mps) {
    run_until(duration_s, forward_mps, [] { return false; });
  }
  std::uint32_t crowded_frames() const {
    return base.axis(0).counters().crowded_frames + base.axis(1).counters().crowded_frames;
  }
};

void a_second_drive_on_node_1_is_a_node_conflict_and_the_robot_stops(void**) {
  ChildProcess drives = start_drives("conflict_robot", {"--nodes", "1,2"});
  Firmware fw;
  assert_int_equal(fw.base.start(monotonic_now_s()), 0);
  assert_true(fw.run_until(3.0, 0.0, [&] { return fw.base.health().ok; }));
  // A healthy run of several seconds, with the emulator's real periods and this host's jitter:
  // the rule never trips.
  fw.run_for(5.0, 0.2);
  assert_true(fw.base.health().ok);
  assert_int_equal(fw.crowded_frames(), 0);
  assert_true(fw.base.axis(0).counters().encoder_frames > 400);

  // A misconfigured drive on node 1 joins. It heard no bring-up: its first heartbeat (idle)
  // faults node 1 as a drive error at once; the automatic recovery then brings both drives
  // on node 1 up, and the doubled rate of node 1's frames is a node conflict, which is held.
  // The robot keeps driving while the second emulator starts.
  double joined_s = 0.0;
  ChildProcess twin = start_drives("conflict_twin", {"--nodes", "1"}, &joined_s, [&] { fw.run_for(kPeriod_s, 0.2); });
  // Three crowded windows of 1 s (AxisConfig::conflict_window_s): about 3 s after the twin
  // starts talking, plus its start-up.
  assert_true(fw.run_until(7.0, 0.2, [&] {
    return fw.base.axis(0).fault_reason() == FaultReason::node_conflict;
  }));
  const double detected_s = monotonic_now_s();
  assert_true(detected_s - joined_s < 5.0);
  assert_int_equal(fw.base.health().node_id, 1);
  assert_true(fw.crowded_frames() > 0);
  fw.run_for(3.0, 0.2);
  assert_int_equal(static_cast<int>(fw.base.axis(0).state()), static_cast<int>(AxisState::faulted));
  assert_int_equal(static_cast<int>(fw.base.axis(0).fault_reason()), static_cast<int>(FaultReason::node_conflict));
  assert_false(fw.base.axis(0).recovery_pending());
  const std::uint32_t recoveries = fw.base.axis(0).counters().recoveries;
  assert_true(recoveries <= 1);  // the one after the drive error, none after the conflict
  // Every wheel stands still: node 2 is commanded 0 and both drives on node 1 were idled.
  assert_true(std::fabs(fw.base.axis(1).velocity_setpoint_revps()) < 1e-12);
  assert_true(std::fabs(fw.base.axis(1).feedback().velocity_revps) < 0.02);
  assert_true(std::fabs(fw.base.axis(0).feedback().velocity_revps) < 0.02);

  twin.signal(SIGTERM);
  assert_int_equal(twin.wait(), 0);
  drives.signal(SIGTERM);
  assert_int_equal(drives.wait(), 0);
  assert_non_null(std::strstr(twin.output().c_str(), "axis node=1 state=1"));
  assert_non_null(std::strstr(drives.output().c_str(), "axis node=1 state=1"));
  std::printf("node conflict detected %.3f s after the second drive started (recoveries %u)\n",
              detected_s - joined_s, recoveries);
}

// Runs to steady speed, then lets node 2 flood from 2.0 s after dfdrives started.
// The number after `key` in dfdrives' report, or -1.
double report_value(const char* report, const char* key) {
  const char* at = std::strstr(report, key);
  return at == nullptr ? -1.0 : std::atof(at + std::strlen(key));
}

// `held`: node 2's fault reason once the flood has lasted a few seconds (none: not checked).
void flooding_drive_stops_the_robot(const std::string& tag, const std::string& flood_can_id,
                                    FaultReason expected, double detect_within_s, FaultReason held,
                                    const char* node_1_at_exit, const char* node_2_at_exit) {
  double origin_s = 0.0;
  ChildProcess drives =
      start_drives(tag, {"--nodes", "1,2", "--fault", "2:flood:2.0", "--flood-can-id", flood_can_id}, &origin_s);
  const double flood_at_s = origin_s + 2.0;
  Firmware fw;
  fw.base.start(monotonic_now_s());
  assert_true(fw.run_until(1.5, 0.0, [&] { return fw.base.health().ok; }));
  assert_true(fw.run_until(4.0, 0.2, [&] { return !fw.base.health().ok; }));
  const double detected_s = monotonic_now_s();
  const FaultReason reason = fw.base.health().reason;
  std::printf("%s: %s %.3f s after the flood was due\n", tag.c_str(), dfcov::drive::fault_reason_name(reason),
              detected_s - flood_at_s);
  assert_int_equal(static_cast<int>(reason), static_cast<int>(expected));
  assert_true(detected_s - flood_at_s < detect_within_s);
  fw.max_service_s = 0.0;
  const std::uint32_t services = fw.link.counters().services;
  const std::uint32_t limit_hits = fw.link.counters().receive_limit_hits;
  fw.run_for(1.5, 0.2);
  const std::uint32_t flood_services = fw.link.counters().services - services;
  if (held != FaultReason::none) {
    assert_true(fw.run_until(4.0, 0.0, [&] { return fw.base.axis(1).fault_reason() == held; }));
  }
  // Both wheels at rest, as the firmware last heard them, and as the drives report at exit.
  assert_false(fw.base.health().ok);
  drives.signal(SIGTERM);
  assert_int_equal(drives.wait(), 0);
  const std::string report = drives.output();
  std::printf("%s: in 1.5 s of flood %u services (%u at the frame limit), the longest %.1f ms; %s", tag.c_str(),
              flood_services, fw.link.counters().receive_limit_hits - limit_hits, 1e3 * fw.max_service_s,
              report.c_str());
  // The loop goes on under the flood: every service reads at most kMaxFramesPerService frames.
  // (Under user-mode Linux the flooding emulator shares the one virtual CPU and every system
  // call costs tens of microseconds, so a service at the limit takes tens of milliseconds
  // there; on a board, 256 frames are a fraction of a millisecond.)
  assert_true(flood_services >= 10);
  assert_true(fw.max_service_s < 0.25);
  const char* node_1 = std::strstr(report.c_str(), "axis node=1 ");
  assert_non_null(node_1);
  assert_true(std::fabs(report_value(node_1, "velocity_revps=")) < 0.01);  // at rest
  if (node_1_at_exit != nullptr) assert_non_null(std::strstr(report.c_str(), node_1_at_exit));
  assert_non_null(std::strstr(report.c_str(), node_2_at_exit));
  assert_true(report_value(report.c_str(), "lost_to_flood=") > 0);
}

void a_drive_flooding_under_id_0_silences_the_bus_and_the_watchdogs_stop_the_wheels(void**) {
  // Silence: heartbeat_timeout_s (0.35 s) after the last heartbeat, up to a period before the
  // flood, plus a loaded host's latency (0.26 s seen).
  // Both drives idle with WATCHDOG_TIMER_EXPIRED: no set-point got through.
  flooding_drive_stops_the_robot("flood_id0", "0", FaultReason::drive_silent, 0.35 + 0.1 + 0.25,
                                 FaultReason::none, "axis node=1 state=1 error=0x01000000", "axis node=2 state=1 error=0x01000000");
}

void a_drive_flooding_its_own_heartbeat_id_is_a_node_conflict(void**) {
  // The flood starves node 2's estimates (their id is above the flood's): encoder_stale within
  // milliseconds in simulated time (a_flooding_drive_stops_the_robot), here within the first
  // services that read the flood, which under user-mode Linux can take 0.1 s each. Once three
  // windows were crowded the recovery's bring-up faults as node_conflict, which is held.
  // Node 1 (ids below the flood's) is held at zero speed; node 2 hears nothing under its own
  // flood (all its command ids are higher) and its watchdog idled it. (Node 1 is not checked
  // further: under user-mode Linux the flood stretches the firmware's services to ~0.1 s,
  // and two of them in a row can let node 1's 0.25 s watchdog trip as well; at rest either way.)
  flooding_drive_stops_the_robot("flood_own", "-1", FaultReason::encoder_stale, 0.3, FaultReason::node_conflict, nullptr,
                                 "axis node=2 state=1 error=0x01000000");
}

// 1000 heartbeats of node 1 written back to back from another socket: one service() takes at
// most kMaxFramesPerService of them and counts the hit; the rest is read by the next services
// or was dropped by the kernel (counted), nothing is lost unaccounted.
void the_receive_side_is_bounded_per_service(void**) {
  Firmware fw;
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  assert_true(fd >= 0);
  ifreq request{};
  std::strncpy(request.ifr_name, interface_name().c_str(), IFNAMSIZ - 1);
  assert_true(::ioctl(fd, SIOCGIFINDEX, &request) == 0);
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = request.ifr_ifindex;
  assert_true(::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) == 0);
  const auto write_heartbeats = [&](int count) {
    for (int i = 0; i < count; ++i) {
      can_frame raw{};
      raw.can_id = can::frame_id(1, can::CommandId::heartbeat);
      raw.len = 8;
      raw.data[4] = static_cast<std::uint8_t>(can::kAxisStateIdle);
      while (::write(fd, &raw, sizeof(raw)) != static_cast<ssize_t>(sizeof(raw))) {
        assert_true(errno == ENOBUFS || errno == EAGAIN);
        usleep(100);
      }
    }
  };
  constexpr int kFlood = 1000;
  write_heartbeats(kFlood);
  fw.link.service(monotonic_now_s());
  const std::uint32_t first = fw.link.counters().frames_routed + fw.link.counters().frames_refused;
  assert_int_equal(first, dfcov::can_bus::kMaxFramesPerService);
  assert_int_equal(fw.link.counters().receive_limit_hits, 1);
  // The kernel reports its drops with the next frame it queues: one more.
  write_heartbeats(1);
  ::close(fd);
  for (int i = 0; i < 10; ++i) fw.link.service(monotonic_now_s());
  const std::uint32_t read = fw.link.counters().frames_routed + fw.link.counters().frames_refused;
  const std::uint32_t dropped = fw.link.bus().counters().frames_dropped_by_kernel;
  std::printf("read %u in %u services (limit hit %u times), dropped by the kernel %u\n", read,
              fw.link.counters().services, fw.link.counters().receive_limit_hits, dropped);
  assert_int_equal(read + dropped, kFlood + 1);
  // Never started: nothing was sent, and one burst, however large, crowds one window of the
  // node-conflict rule, not the three in a row it takes.
  assert_int_equal(static_cast<int>(fw.base.axis(0).state()), static_cast<int>(AxisState::off));
  assert_int_equal(fw.base.axis(0).counters().crowded_frames, 0);
  assert_int_equal(fw.link.bus().counters().frames_sent, 0);
}

}  // namespace

int main() {
  const CMUnitTest tests[] = {
      cmocka_unit_test_teardown(a_second_drive_on_node_1_is_a_node_conflict_and_the_robot_stops,
                                dfcov::test::kill_all_children),
      cmocka_unit_test_teardown(a_drive_flooding_under_id_0_silences_the_bus_and_the_watchdogs_stop_the_wheels,
                                dfcov::test::kill_all_children),
      cmocka_unit_test_teardown(a_drive_flooding_its_own_heartbeat_id_is_a_node_conflict, dfcov::test::kill_all_children),
      cmocka_unit_test_teardown(the_receive_side_is_bounded_per_service, dfcov::test::kill_all_children),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
