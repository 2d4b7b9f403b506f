// dfagent: one robot as a process (docs/processes.md, docs/agent.md).
//
//   dfagent --config agents/agent_3.toml [--agent-id N] [--can-interface IF] [--domain-id D]
//
// Exit status: 0 after SIGINT/SIGTERM, 2 on a bad command line or agent file, 3 when DDS or
// the CAN bus cannot be opened.
#include <csignal>
#include <cstdio>
#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>
#include <string>

#include "dfcov/version.hpp"

#include "dfcov/agent/agent_file.hpp"
#include "dfcov/agent/agent_loop.hpp"
#include "dfcov/agent/drive_status.hpp"
#include "dfcov/runtime/monotonic_clock.hpp"
#include "dfcov/runtime/realtime_setup.hpp"
#include "dfcov/runtime/periodic_timer.hpp"
#include "dfcov/runtime/service_notify.hpp"
#include "dfcov/runtime/synchronised_clock.hpp"

namespace {

// The wall time base: how often the kernel is asked about the clock's synchronisation.
constexpr std::int64_t kClockSyncCheck_ns = 1'000'000'000;

volatile std::sig_atomic_t g_stop_requested = 0;
void request_stop(int) { g_stop_requested = 1; }

// Static storage: the loop holds the controller and the DDS mailboxes (megabytes).
dfcov::agent::AgentLoop g_loop;

void print_counters(const dfcov::agent::AgentLoop& loop) {
  using dfcov::agent::Verdict;
  const dfcov::agent::LoopCounters& c = loop.counters();
  const dfcov::agent::VerdictCounters& v = loop.verdicts();
  std::printf("dfagent %u end: ticks=%llu last_step=%llu missions_applied=%llu missions_rejected=%llu "
              "mocap_fixes=%llu odometry_ticks=%llu controller_errors=%llu publish_failures=%llu "
              "loop_overruns=%llu clock_ignored=%llu faults=0x%08x rejected=%u",
              loop.settings().agent_id, static_cast<unsigned long long>(c.ticks),
              static_cast<unsigned long long>(c.last_step), static_cast<unsigned long long>(c.missions_applied),
              static_cast<unsigned long long>(c.missions_rejected), static_cast<unsigned long long>(c.mocap_fixes),
              static_cast<unsigned long long>(c.odometry_ticks), static_cast<unsigned long long>(c.controller_errors),
              static_cast<unsigned long long>(c.publish_failures), static_cast<unsigned long long>(c.loop_overruns),
              static_cast<unsigned long long>(c.clock_ignored), loop.faults(), v.rejected());
  std::printf(" consensus_rounds=%llu consensus_round_errors=%llu consensus_states_held=%llu "
              "consensus_states_dropped=%llu consensus_states_late=%llu lambda2_estimate=%.6g",
              static_cast<unsigned long long>(c.consensus_rounds), static_cast<unsigned long long>(c.consensus_round_errors),
              static_cast<unsigned long long>(c.consensus_states_held),
              static_cast<unsigned long long>(c.consensus_states_dropped),
              static_cast<unsigned long long>(c.consensus_states_late), loop.lambda2_estimate());
  std::printf(" estop_ticks=%llu overrun_hold_ticks=%llu worst_cycle_us=%lld", static_cast<unsigned long long>(c.estop_ticks),
              static_cast<unsigned long long>(c.overrun_hold_ticks),
              static_cast<long long>(loop.worst_cycle_ns() / 1000));
  std::printf(" velocity_unknown_ticks=%llu wrench_refusals=%llu", static_cast<unsigned long long>(c.velocity_unknown_ticks),
              static_cast<unsigned long long>(c.wrench_refusals));
  std::printf(" scans_used=%llu", static_cast<unsigned long long>(c.scans_used));
  // Each axis as node:state/fault_reason (the octets of AgentStatus.drives, docs/dds.md).
  dfcov_msg_AgentStatus drives{};
  dfcov::agent::fill_drive_status(loop.base(), drives);
  std::printf(" drives=");
  for (std::size_t i = 0; i < drives.drive_count; ++i) {
    std::printf("%s%u:%u/%u", i == 0 ? "" : ",", static_cast<unsigned>(drives.drives[i].node_id),
                static_cast<unsigned>(drives.drives[i].state), static_cast<unsigned>(drives.drives[i].fault_reason));
  }
  if (drives.drive_count == 0) std::printf("-");
  std::printf(" clock_untrusted_ticks=%llu missions_ahead=%llu", static_cast<unsigned long long>(c.clock_untrusted_ticks),
              static_cast<unsigned long long>(c.missions_ahead));
  std::printf(" id_conflicts=%llu last_conflict_id=%u", static_cast<unsigned long long>(loop.link().id_conflicts()),
              loop.link().last_conflict_id());
  std::printf(" wrong_partition=%llu", static_cast<unsigned long long>(loop.link().wrong_partition()));
  std::printf(" neighbours_known=%zu wait_for_neighbours=%u team_wait_ticks=%llu", loop.neighbours_known(),
              static_cast<unsigned>(loop.settings().comms.wait_for_neighbours),
              static_cast<unsigned long long>(c.team_wait_ticks));
  for (std::size_t i = 1; i < dfcov::agent::kVerdictCount; ++i) {
    const auto verdict = static_cast<Verdict>(i);
    std::printf(" %s=%u", dfcov::agent::verdict_name(verdict), v.of(verdict));
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace dfcov;
  std::string config_path;
  agent::SettingsOverrides overrides;
  std::int64_t agent_id = -1;
  std::string can_interface;
  std::int64_t domain_id = -1;
  CLI::App app{"One robot of the team: DDS to the team and the simulator, CAN to its drives"};
  app.set_version_flag("--version", std::string("dfagent ") + dfcov::kVersionLine);
  app.option_defaults()->always_capture_default();  // --help shows every default
  app.add_option("--config", config_path, "agent file (TOML, docs/processes.md)")->required();
  auto* id_option = app.add_option("--agent-id", agent_id, "overrides agent_id");
  auto* can_option = app.add_option("--can-interface", can_interface, "overrides can.interface (\"\" = ideal)");
  auto* domain_option = app.add_option("--domain-id", domain_id, "overrides dds.domain_id");
  CLI11_PARSE(app, argc, argv);
  if (id_option->count() > 0) overrides.agent_id = agent_id;
  if (can_option->count() > 0) overrides.can_interface = can_interface;
  if (domain_option->count() > 0) overrides.domain_id = domain_id;

  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  agent::AgentSettings settings;
  const std::string error = agent::load_agent_file(config_path, overrides, settings);
  if (!error.empty()) {
    std::fprintf(stderr, "%s", error.c_str());
    return 2;
  }
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);

  // Before setup: the DDS threads it starts inherit the locking rule, and no other thread runs.
  const runtime::RealtimeReport realtime = runtime::apply_realtime(settings.realtime);
  if (!realtime.problems.empty()) {
    std::fprintf(stderr, "dfagent %u: %s: %s\n", settings.agent_id, realtime.refused ? "refusing to run" : "warning",
                 realtime.problems.c_str());
  }
  if (realtime.refused) return 4;

  // Run by systemd (deploy/systemd/dfagent@.service): READY=1 after set-up, WATCHDOG=1 from the
  // loop itself, so a loop that stops ticking gets the process restarted.
  runtime::ServiceNotifier notifier = runtime::ServiceNotifier::from_environment();
  const std::int64_t watchdog_ping_ns = notifier.watchdog_period_ns() / 2;
  std::int64_t next_ping_ns = 0;
  const auto feed_watchdog = [&](std::int64_t now_ns) {
    if (now_ns < next_ping_ns) return;
    (void)notifier.watchdog();
    next_ping_ns = now_ns + watchdog_ping_ns;
  };

  const Status s = g_loop.setup(settings);
  const char* interface_name = settings.can.ideal() ? "(ideal)" : settings.can.interface_name.data();
  if (!is_ok(s)) {
    std::fprintf(stderr, "dfagent %u: set-up failed: %s (dds error %d, interface %s)\n", settings.agent_id,
                 status_name(s), g_loop.link().last_dds_error(), interface_name);
    return 3;
  }
  std::printf("dfagent %u: clock=%s time_base=%s period_s=%g domain=%u interface=%s %s\n", settings.agent_id,
              settings.clock == agent::ClockKind::lockstep ? "lockstep" : "monotonic",
              settings.time.base == agent::TimeBase::wall ? "wall" : "simulator", settings.period_s,
              settings.domain_id, interface_name, runtime::describe(settings.realtime, realtime).c_str());
  // The wall time base: the kernel's word on the clock, printed and handed to the loop (one
  // reading for both); the loop asks again about once a second.
  std::int64_t next_sync_check_ns = 0;
  if (settings.time.base == agent::TimeBase::wall) {
    const runtime::ClockSync sync = runtime::read_clock_sync();
    g_loop.note_clock_sync(sync.synchronised, sync.max_error_s);
    next_sync_check_ns = runtime::monotonic_now_ns() + kClockSyncCheck_ns;
    std::printf("dfagent %u: wall clock %s, error bound %.6f s (limit %.6f s, check %s)\n", settings.agent_id,
                sync.synchronised ? "synchronised" : "NOT synchronised", sync.max_error_s,
                settings.time.max_clock_error_s, settings.time.check == agent::ClockCheck::off ? "off" : "required");
  }
  (void)notifier.ready();

  // The run phase: no allocation from here on (the loop is tested for it).
  if (settings.clock == agent::ClockKind::lockstep) {
    // Between steps the loop sleeps until the DDS I/O thread has delivered the next clock.
    // No cycle times: the world waits for every agent, and each clock read is a system call
    // under user-mode Linux (no vDSO), on the path lockstep runs most.
    // The clock is read only for a service watchdog.
    while (g_stop_requested == 0) {
      (void)g_loop.serve_lockstep();
      if (watchdog_ping_ns > 0) feed_watchdog(runtime::monotonic_now_ns());
    }
  } else {
    // One call per consensus round: every R-th is the control tick (AgentLoop::tick_monotonic).
    // The timer and the cycle times run on the monotonic clock; on the wall time base the
    // stamps are the synchronised wall clock's, whose state the kernel is asked once a second.
    const bool wall = settings.time.base == agent::TimeBase::wall;
    runtime::PeriodicTimer timer(static_cast<std::int64_t>(agent::monotonic_timer_period_s(settings) * 1e9));
    while (g_stop_requested == 0) {
      timer.wait_next();
      const std::int64_t woke_ns = runtime::monotonic_now_ns();
      if (watchdog_ping_ns > 0) feed_watchdog(woke_ns);
      if (wall && woke_ns >= next_sync_check_ns) {
        const runtime::ClockSync sync = runtime::read_clock_sync();
        g_loop.note_clock_sync(sync.synchronised, sync.max_error_s);
        next_sync_check_ns = woke_ns + kClockSyncCheck_ns;
      }
      const std::int64_t stamp_ns = wall ? runtime::wall_since_epoch_ns() : woke_ns;
      g_loop.tick_monotonic(1e-9 * static_cast<double>(stamp_ns), timer.overruns());
      g_loop.note_cycle_ns(runtime::monotonic_now_ns() - woke_ns);
    }
  }
  (void)notifier.stopping();
  g_loop.shutdown();
  print_counters(g_loop);
  return 0;
}
