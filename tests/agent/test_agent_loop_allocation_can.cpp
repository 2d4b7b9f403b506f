// The run phase of a real robot's loop does not touch the heap either: AgentLoop on its
// monotonic timer (runtime::PeriodicTimer, as dfagent's main() drives it) with a differential
// base over CAN (vcan, through scripts/run-with-vcan.sh), on this test's main thread for more
// than 2,000 control ticks, while
//  - the simulator's emulated drives (sim::DriveBank, nodes 1 and 2) answer on their own socket
//    of the same interface from a second thread: the base brings its axes up (watchdog written
//    and read back), runs, and hears heartbeats and encoder estimates;
//  - a peer's DdsLink on a third thread publishes a deployment Mission, its descriptor and a
//    pose every period, an EStop for this robot in the middle of the run and its release
//    later (the base e-stops, then is cleared and brought up again), and reads AgentStatus;
//  - later node 2 falls silent for a while (DriveFault::silent): the base faults it as silent,
//    its own watchdog idles it, and the base's recovery brings it up again.
// Only allocations made on the loop thread are counted (tests/dds/thread_counting_allocator.hpp),
// from after a warm-up (set-up, discovery, the first mission) to the end; the other threads
// allocate as they like. The run must have done all of the above, or the test proves nothing.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <thread>

#include "agent_test_support.hpp"
#include "can/bus_frame_sink.hpp"
#include "dds_test_support.hpp"
#include "dfcov/agent/agent_loop.hpp"
#include "dfcov/agent/fault_bits.hpp"
#include "dfcov/can_bus/socketcan_bus.hpp"
#include "dfcov/runtime/monotonic_clock.hpp"
#include "dfcov/runtime/periodic_timer.hpp"
#include "drives/axis_errors.hpp"
#include "drives/drive_bank.hpp"
#include "thread_counting_allocator.hpp"
#include "vcan_env.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Span;
using dfcov::Status;
using dfcov::agent::AgentLoop;
using dfcov::agent::AgentSettings;
using dfcov::agent::kFaultBaseUnhealthy;
using dfcov::agent::kFaultEStop;
using dfcov::dds::DdsLink;
using dfcov::dds::LinkConfig;
using dfcov::dds::Topic;
using dfcov::dds::topic_mask;
using dfcov::runtime::monotonic_now_s;
namespace sim = dfcov::sim;
namespace can = dfcov::can;

constexpr double kPeriod_s = 0.01;  // 100 Hz: 2,100 armed ticks are 21 s of wall time
constexpr std::uint64_t kWarmTicks = 20;
constexpr std::uint64_t kArmedTicks = 2100;
// In armed ticks (0 at arming).
constexpr std::uint64_t kEStopEngageTick = 500;
constexpr std::uint64_t kEStopReleaseTick = 700;
constexpr std::uint64_t kSilentTick = 1200;
constexpr std::uint64_t kSilentEndTick = 1260;  // 0.6 s: past the 0.35 s heartbeat timeout
constexpr std::uint8_t kSilentNode = 2;
constexpr double kStartX_m = 2.0;
constexpr double kStartY_m = 2.5;

AgentSettings settings_for(std::uint32_t domain, const std::string& interface_name) {
  AgentSettings s;
  s.agent_id = 1;
  s.domain_id = domain;
  s.clock = dfcov::agent::ClockKind::monotonic;
  s.period_s = kPeriod_s;
  s.robot.id = 1;
  s.robot.period_s = kPeriod_s;
  s.robot.dynamics = dfcov::ctrl::DynamicsKind::unicycle;
  s.robot.radii.safety_m = 0.5;
  s.robot.radii.detection_m = 2.0;
  s.start = dfcov::Pose{kStartX_m, kStartY_m, 0.0};
  // [can] as dfsim writes it for a unicycle (host_sim/processes/agent_file.cpp); the watchdog
  // policy stays the default (require_verified): the emulated drives answer its reads.
  std::memcpy(s.can.interface_name.data(), interface_name.c_str(),
              std::min(interface_name.size(), s.can.interface_name.size() - 1));
  s.can.base = dfcov::agent::BaseKindSetting::differential;
  (void)s.can.nodes.push_back(1);
  (void)s.can.nodes.push_back(2);
  s.can.wheel_radius_m = 0.05;
  s.can.track_width_m = 0.30;
  s.can.max_wheel_revps = 10.0;
  s.can.heartbeat_timeout_s = 0.35;
  return s;
}

// Shared between the threads: the loop's progress, and what the others saw.
struct Shared {
  std::atomic<bool> stop{false};
  std::atomic<double> epoch_s{-1.0};            // the monotonic time of the loop's first tick
  std::atomic<std::uint64_t> armed_ticks{0};    // control ticks since arming (0 before)
  std::atomic<bool> armed{false};
  // Drives' side (written by the drive thread until it ends).
  std::array<std::uint64_t, 2> closed_loop_entries{};  // per node: entries into closed loop
  std::uint32_t axis_errors_seen = 0;                  // OR of every axis error seen
  std::uint64_t drive_polls = 0;
  std::uint64_t drive_send_failures = 0;
  bool silenced = false;
  bool unsilenced = false;
  // Peer's side.
  std::uint64_t statuses = 0;
  std::uint64_t statuses_estopped = 0;
  bool both_running_after_release = false;  // an AgentStatus after the release: 2 drives running, no estop
  bool silent_reason_seen = false;          // an AgentStatus naming node 2 drive_silent
};

// The emulated drives, polled every millisecond on their own socket.
void run_drives(sim::DriveBank& bank, dfcov::can_bus::SocketCanBus& bus, Shared& shared) {
  const double start_s = monotonic_now_s();
  std::array<bool, 2> was_closed{};
  dfcov::can_bus::ReceivedFrame received;
  sim::BusFrameSink sink(bus);
  while (!shared.stop.load()) {
    const double now_s = monotonic_now_s() - start_s;
    for (int i = 0; i < 256 && bus.receive(received) == dfcov::can_bus::ReceiveOutcome::frame; ++i) {
      (void)bank.on_frame(received.frame, now_s - received.age_s);
    }
    const std::uint64_t armed = shared.armed.load() ? shared.armed_ticks.load() : 0;
    if (!shared.silenced && armed >= kSilentTick) {
      (void)bank.inject(kSilentNode, sim::DriveFault::silent, now_s);
      shared.silenced = true;
    }
    if (shared.silenced && !shared.unsilenced && armed >= kSilentEndTick) {
      (void)bank.inject(kSilentNode, sim::DriveFault::none, now_s);
      shared.unsilenced = true;
    }
    (void)bank.advance(now_s, sink);
    (void)bus.flush();
    for (std::size_t i = 0; i < 2; ++i) {
      const sim::EmulatedAxis& axis = bank.axis(i);
      const bool closed = axis.axis_state() == can::kAxisStateClosedLoop;
      if (closed && !was_closed[i]) ++shared.closed_loop_entries[i];
      was_closed[i] = closed;
      shared.axis_errors_seen |= axis.axis_error();
    }
    ++shared.drive_polls;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  shared.drive_send_failures = sink.send_failures();
}

// The peer (agent 2) and the operator: the mission, the peer's descriptor and pose, the EStop.
void play_peer(DdsLink& peer, Shared& shared) {
  bool engaged = false;
  bool released = false;
  std::uint64_t k = 0;
  dfcov_msg_AgentStatus status{};
  while (!shared.stop.load()) {
    const double epoch_s = shared.epoch_s.load();
    const double t_s = monotonic_now_s() - epoch_s;
    if (k % 100 == 0) {
      // Again now and then: a reader matched late still gets them (the same id is ignored).
      (void)peer.publish(dfcov::test::mission_msg(1, 0));
      (void)peer.publish(dfcov::test::peer_descriptor(2));
    }
    if (epoch_s >= 0.0) {
      dfcov_msg_AgentPose pose{};
      pose.agent_id = 2;
      pose.time_s = t_s;
      pose.x_m = 6.0 + 0.001 * static_cast<double>(k % 100);
      pose.y_m = 6.0;
      (void)peer.publish(pose);
    }
    const std::uint64_t armed = shared.armed.load() ? shared.armed_ticks.load() : 0;
    if (!engaged && armed >= kEStopEngageTick) {
      dfcov_msg_EStop e{};
      e.target_id = 1;
      e.engaged = true;
      e.time_s = t_s;
      (void)peer.publish(e);
      engaged = true;
    }
    if (engaged && !released && armed >= kEStopReleaseTick) {
      dfcov_msg_EStop e{};
      e.target_id = 1;
      e.engaged = false;
      e.time_s = t_s;
      (void)peer.publish(e);
      released = true;
    }
    while (peer.take(status)) {
      if (status.agent_id != 1) continue;
      ++shared.statuses;
      if ((status.faults & kFaultEStop) != 0) ++shared.statuses_estopped;
      constexpr auto kRunning = static_cast<std::uint8_t>(dfcov::drive::AxisState::running);
      const bool both_running =
          status.drive_count == 2 && status.drives[0].state == kRunning && status.drives[1].state == kRunning;
      if (released && both_running && (status.faults & (kFaultEStop | kFaultBaseUnhealthy)) == 0) {
        shared.both_running_after_release = true;
      }
      for (std::size_t i = 0; i < status.drive_count && i < 4; ++i) {
        if (status.drives[i].node_id == kSilentNode &&
            status.drives[i].fault_reason == static_cast<std::uint8_t>(dfcov::drive::FaultReason::drive_silent)) {
          shared.silent_reason_seen = true;
        }
      }
    }
    ++k;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

// What the armed ticks showed, gathered on the loop thread without allocating.
struct TickLog {
  std::uint64_t armed = 0;
  std::uint64_t first_healthy = 0;  // armed tick of the first bring-up (0: none)
  bool brought_up = false;
  std::uint64_t healthy_after_bringup = 0;
  std::uint64_t ticks_after_bringup = 0;
  std::uint64_t unhealthy_while_estopped = 0;
  std::uint64_t estop_bit_ticks = 0;
  std::uint64_t restarted_at = 0;  // first healthy tick without EStop after the release
  bool silent_fault_seen = false;  // unhealthy after the drive fell silent ...
  std::uint64_t recovered_at = 0;  // ... and healthy again at this armed tick
  dfcov::Pose pose_at_bringup{};
  double max_moved_m = 0.0;
};

void note_tick(const AgentLoop& loop, TickLog& log) {
  const std::uint64_t a = ++log.armed;
  const std::uint32_t f = loop.faults();
  const bool healthy = (f & kFaultBaseUnhealthy) == 0;
  const bool estop = (f & kFaultEStop) != 0;
  if (estop) ++log.estop_bit_ticks;
  if (!log.brought_up && healthy) {
    log.brought_up = true;
    log.first_healthy = a;
    log.pose_at_bringup = loop.pose();
  }
  if (log.brought_up) {
    ++log.ticks_after_bringup;
    if (healthy) ++log.healthy_after_bringup;
    const double moved_m = std::hypot(loop.pose().x_m - log.pose_at_bringup.x_m, loop.pose().y_m - log.pose_at_bringup.y_m);
    if (moved_m > log.max_moved_m) log.max_moved_m = moved_m;
  }
  if (estop && !healthy) ++log.unhealthy_while_estopped;
  if (a > kEStopReleaseTick && log.restarted_at == 0 && log.unhealthy_while_estopped > 0 && healthy && !estop) {
    log.restarted_at = a;
  }
  if (a > kSilentTick && a < kSilentTick + 300 && !healthy) log.silent_fault_seen = true;
  if (log.silent_fault_seen && log.recovered_at == 0 && healthy) log.recovered_at = a;
}

void can_run_phase_never_allocates(void** /*state*/) {
  const double began_s = monotonic_now_s();
  const std::uint32_t domain = dfcov::test::private_domain_id();
  const std::string interface_name = dfcov::test::vcan_interface(0);
  Shared shared;

  // The drives' end of the bus: their own socket, hearing every standard frame.
  auto bank = std::make_unique<sim::DriveBank>();
  std::array<sim::EmulatedAxisConfig, 2> drives{};
  for (std::size_t i = 0; i < 2; ++i) drives[i].node_id = static_cast<std::uint8_t>(i + 1);
  assert_int_equal(static_cast<int>(bank->configure(Span<const sim::EmulatedAxisConfig>(drives.data(), drives.size()))),
                   static_cast<int>(Status::ok));
  auto drive_bus = std::make_unique<dfcov::can_bus::SocketCanBus>();
  assert_int_equal(static_cast<int>(drive_bus->open(interface_name.c_str(), {})), static_cast<int>(Status::ok));

  // The set-up phase: everything large, the bus, every DDS entity, before counting starts.
  auto loop = std::make_unique<AgentLoop>();
  assert_int_equal(static_cast<int>(loop->setup(settings_for(domain, interface_name))), static_cast<int>(Status::ok));
  assert_non_null(loop->bus());
  auto peer = std::make_unique<DdsLink>();
  LinkConfig peer_config;
  peer_config.agent_id = 2;
  peer_config.domain_id = domain;
  peer_config.publishes = topic_mask(Topic::agent_pose, Topic::agent_descriptor, Topic::mission, Topic::estop);
  peer_config.subscribes = topic_mask(Topic::agent_status);
  assert_int_equal(static_cast<int>(peer->start(peer_config)), static_cast<int>(Status::ok));

  std::thread drive_thread([&] { run_drives(*bank, *drive_bus, shared); });
  std::thread peer_thread([&] { play_peer(*peer, shared); });

  // dfagent's monotonic loop (firmware/agent/src/dfagent_main.cpp), without its extras.
  dfcov::runtime::PeriodicTimer timer(static_cast<std::int64_t>(dfcov::agent::monotonic_timer_period_s(loop->settings()) * 1e9));
  TickLog log;
  const auto tick_once = [&](bool armed) {
    timer.wait_next();
    const double now_s = monotonic_now_s();
    if (shared.epoch_s.load() < 0.0) shared.epoch_s.store(now_s);
    loop->tick_monotonic(now_s, timer.overruns());
    if (armed) {
      note_tick(*loop, log);
      shared.armed_ticks.store(log.armed);
    }
  };
  // Warm-up: the set-up phase's tail (discovery, the first mission) may allocate.
  const double warm_limit_s = monotonic_now_s() + 20.0;
  while ((loop->counters().ticks < kWarmTicks || !loop->has_mission()) && monotonic_now_s() < warm_limit_s) {
    tick_once(false);
  }
  const bool warmed = loop->has_mission() && loop->counters().ticks >= kWarmTicks;
  const std::uint64_t warm_ticks = loop->counters().ticks;
  const dfcov::can_bus::DriveBusCounters link_before = loop->bus()->counters();
  const dfcov::can_bus::BusCounters bus_before = loop->bus()->bus().counters();
  const double armed_at_s = monotonic_now_s();

  shared.armed.store(true);
  dfcov::test::thread_alloc::arm();
  if (warmed) {
    while (log.armed < kArmedTicks) tick_once(true);
  }
  dfcov::test::thread_alloc::disarm();
  const std::size_t allocations = dfcov::test::thread_alloc::allocations();
  const std::size_t deallocations = dfcov::test::thread_alloc::deallocations();
  const double armed_s = monotonic_now_s() - armed_at_s;

  shared.stop.store(true);
  drive_thread.join();
  peer_thread.join();
  const dfcov::agent::LoopCounters c = loop->counters();
  const dfcov::can_bus::DriveBusCounters link_after = loop->bus()->counters();
  const dfcov::can_bus::BusCounters bus_after = loop->bus()->bus().counters();
  const std::uint32_t routed = link_after.frames_routed - link_before.frames_routed;
  const std::uint32_t sent = bus_after.frames_sent - bus_before.frames_sent;
  const std::uint32_t received = bus_after.frames_received - bus_before.frames_received;
  const std::uint64_t unhealthy = c.base_unhealthy_ticks;
  std::printf("counting by %s: %zu allocations, %zu releases on the loop thread over %llu armed ticks (%.1f s; "
              "warm-up %llu ticks)\n",
              dfcov::test::thread_alloc::mechanism(), allocations, deallocations,
              static_cast<unsigned long long>(log.armed), armed_s, static_cast<unsigned long long>(warm_ticks));
  std::printf("CAN while armed: %u frames sent, %u received, %u routed, %u refused, %u send failures; "
              "drive polls %llu, drive send failures %llu\n",
              sent, received, routed, link_after.frames_refused - link_before.frames_refused,
              link_after.send_failures - link_before.send_failures,
              static_cast<unsigned long long>(shared.drive_polls), static_cast<unsigned long long>(shared.drive_send_failures));
  std::printf("base: up at armed tick %llu, healthy %llu of %llu ticks after; estop ticks %llu (unhealthy %llu), "
              "restarted at %llu; silent node %u fault seen %d, recovered at %llu; closed-loop entries %llu/%llu, "
              "axis errors seen 0x%08x\n",
              static_cast<unsigned long long>(log.first_healthy), static_cast<unsigned long long>(log.healthy_after_bringup),
              static_cast<unsigned long long>(log.ticks_after_bringup), static_cast<unsigned long long>(c.estop_ticks),
              static_cast<unsigned long long>(log.unhealthy_while_estopped), static_cast<unsigned long long>(log.restarted_at),
              kSilentNode, log.silent_fault_seen ? 1 : 0, static_cast<unsigned long long>(log.recovered_at),
              static_cast<unsigned long long>(shared.closed_loop_entries[0]),
              static_cast<unsigned long long>(shared.closed_loop_entries[1]), shared.axis_errors_seen);
  std::printf("loop: ticks %llu, unhealthy %llu, overruns %llu (held %llu), missions %llu (id %u), controller errors "
              "%llu, can transmit failures %llu, publish failures %llu; moved %.3f m, pose (%.3f, %.3f); statuses "
              "%llu (estopped %llu), running after release %d, silent reason seen %d; whole test %.1f s\n",
              static_cast<unsigned long long>(c.ticks), static_cast<unsigned long long>(unhealthy),
              static_cast<unsigned long long>(c.loop_overruns), static_cast<unsigned long long>(c.overrun_hold_ticks),
              static_cast<unsigned long long>(c.missions_applied), loop->mission_id(),
              static_cast<unsigned long long>(c.controller_errors), static_cast<unsigned long long>(c.can_transmit_failures),
              static_cast<unsigned long long>(c.publish_failures), log.max_moved_m, loop->pose().x_m, loop->pose().y_m,
              static_cast<unsigned long long>(shared.statuses), static_cast<unsigned long long>(shared.statuses_estopped),
              shared.both_running_after_release ? 1 : 0, shared.silent_reason_seen ? 1 : 0, monotonic_now_s() - began_s);
  loop->shutdown();
  peer->stop();

  assert_true(warmed);
  assert_int_equal(allocations, 0);
  assert_int_equal(deallocations, 0);
  assert_int_equal(log.armed, kArmedTicks);
  // The base came up over CAN early and was healthy for most of the run.
  assert_true(log.brought_up);
  assert_true(log.first_healthy < kEStopEngageTick);
  assert_true(log.healthy_after_bringup * 10 > log.ticks_after_bringup * 6);
  // The robot drove on its encoder odometry.
  assert_true(log.max_moved_m > 0.05);
  // Frames both ways every tick: the commands out, heartbeats and encoder estimates in.
  assert_true(sent >= kArmedTicks);
  assert_true(received >= kArmedTicks);
  assert_true(routed >= kArmedTicks);
  assert_int_equal(c.can_transmit_failures, 0);
  // The mission, applied once.
  assert_int_equal(c.missions_applied, 1);
  assert_int_equal(loop->mission_id(), 1);
  assert_int_equal(c.controller_errors, 0);
  // The EStop: ticks held, the drives e-stopped (the base unhealthy), brought up after release.
  assert_true(c.estop_ticks > 50);
  assert_true(log.unhealthy_while_estopped > 0);
  assert_true((shared.axis_errors_seen & sim::kAxisErrorEstopRequested) != 0);
  assert_true(log.restarted_at > kEStopReleaseTick && log.restarted_at < kSilentTick);
  assert_true(shared.both_running_after_release);
  // The silent drive: faulted, idled by its own watchdog, recovered.
  assert_true(shared.silenced && shared.unsilenced);
  assert_true(log.silent_fault_seen);
  assert_true(log.recovered_at > kSilentTick);
  assert_true((shared.axis_errors_seen & sim::kAxisErrorWatchdogTimerExpired) != 0);
  assert_true(shared.closed_loop_entries[0] >= 2);  // bring-up, after the release
  assert_true(shared.closed_loop_entries[1] >= 3);  // ... and after the recovery
}

void counter_sees_an_allocation(void** /*state*/) { assert_true(dfcov::test::thread_alloc::sees_an_allocation()); }

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(counter_sees_an_allocation),
      cmocka_unit_test(can_run_phase_never_allocates),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
