// dfbase: brings up a robot base's motor drives over SocketCAN and drives it with a constant
// unicycle or body-velocity command, printing odometry and drive health. The smallest firmware
// process that exercises the whole CAN path (bring-up, streaming, feedback, supervision); the
// vcan tests and the latency benchmark run it, and an integrator can point it at real ODrives.
//
//   dfbase --interface can0 --nodes 1,2 --forward-mps 0.2 --duration-s 5
//
// Exit status: 0 when every drive was running at the end, 3 when a drive faulted, 2 on bad
// arguments or an interface that cannot be opened.
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <string>

#include "dfcov/version.hpp"

#include "dfcov/agent/agent_settings.hpp"
#include "dfcov/can_bus/drive_bus_link.hpp"
#include "dfcov/drive/robot_base.hpp"
#include "dfcov/runtime/monotonic_clock.hpp"
#include "dfcov/runtime/periodic_timer.hpp"

namespace {

volatile std::sig_atomic_t g_stop_requested = 0;
void request_stop(int) { g_stop_requested = 1; }

// The base and its drives are described as a robot's agent file describes them
// (agent::CanSettings, with its defaults); the rest is this program's.
struct Options {
  std::string interface_name = "vcan0";
  std::vector<int> nodes{1, 2};
  std::string kind = "differential";
  dfcov::agent::CanSettings can{};
  double forward_mps = 0.0;
  double sideways_mps = 0.0;
  double turn_radps = 0.0;
  double duration_s = 5.0;
  double period_s = 0.01;
  double report_period_s = 0.1;
  std::string watchdog = "verify";
  int watchdog_timeout_endpoint = dfcov::agent::CanSettings{}.watchdog_timeout_endpoint;
  int enable_watchdog_endpoint = dfcov::agent::CanSettings{}.enable_watchdog_endpoint;
  int recovery_max_attempts = static_cast<int>(dfcov::agent::CanSettings{}.recovery_max_attempts);
  bool estop_at_end = false;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace dfcov;
  Options o;
  CLI::App app{"Bring up a robot base over SocketCAN and drive it with a constant command"};
  app.set_version_flag("--version", std::string("dfbase ") + dfcov::kVersionLine);
  app.option_defaults()->always_capture_default();  // --help shows every default
  app.add_option("--interface", o.interface_name, "CAN interface (e.g. can0, vcan0)");
  app.add_option("--nodes", o.nodes, "drive node ids in wheel order (differential: left,right; "
                                     "mecanum: FL,FR,RL,RR)")->delimiter(',');
  app.add_option("--kind", o.kind, "differential or mecanum")->check(CLI::IsMember({"differential", "mecanum"}));
  app.add_option("--wheel-radius-m", o.can.wheel_radius_m);
  app.add_option("--track-width-m", o.can.track_width_m, "differential: distance between the wheels");
  app.add_option("--half-wheelbase-m", o.can.half_wheelbase_m, "mecanum: centre to front axle");
  app.add_option("--half-track-m", o.can.half_track_m, "mecanum: centre to a wheel, sideways");
  app.add_option("--max-wheel-revps", o.can.max_wheel_revps);
  app.add_option("--forward-mps", o.forward_mps);
  app.add_option("--sideways-mps", o.sideways_mps, "mecanum only");
  app.add_option("--turn-radps", o.turn_radps);
  app.add_option("--duration-s", o.duration_s, "0: until SIGINT/SIGTERM");
  app.add_option("--period-s", o.period_s, "control period");
  app.add_option("--report-period-s", o.report_period_s, "0: no periodic report");
  app.add_option("--heartbeat-timeout-s", o.can.heartbeat_timeout_s, "at least twice --heartbeat-period-s");
  app.add_option("--heartbeat-period-s", o.can.heartbeat_period_s,
                 "the drives' heartbeat_msg_rate_ms, in s (the node-conflict rule counts on it)");
  app.add_option("--encoder-period-s", o.can.encoder_period_s,
                 "the drives' encoder_msg_rate_ms, in s (the encoder timeouts are 5 and 10 of it)");
  app.add_option("--watchdog", o.watchdog,
                 "verify: configure the drives' watchdog and read it back before closed loop; "
                 "trust: leave it to the drives' saved configuration")
      ->check(CLI::IsMember({"verify", "trust"}));
  app.add_option("--drive-watchdog-timeout-s", o.can.drive_watchdog_timeout_s, "written to the drives at bring-up");
  app.add_option("--watchdog-timeout-endpoint", o.watchdog_timeout_endpoint,
                 "endpoint id of axis0.config.watchdog_timeout in the drives' flat_endpoints.json");
  app.add_option("--enable-watchdog-endpoint", o.enable_watchdog_endpoint,
                 "endpoint id of axis0.config.enable_watchdog in the drives' flat_endpoints.json");
  app.add_option("--recovery-max-attempts", o.recovery_max_attempts,
                 "automatic recoveries of a faulted drive per minute (0: none)");
  app.add_flag("--estop-at-end", o.estop_at_end, "send Estop instead of an orderly stop");
  CLI11_PARSE(app, argc, argv);

  agent::CanSettings& can = o.can;
  can.base = o.kind == "mecanum" ? agent::BaseKindSetting::mecanum : agent::BaseKindSetting::differential;
  for (const int node : o.nodes) {
    // Out-of-range ids become 255, which the base refuses.
    if (!is_ok(can.nodes.push_back(static_cast<std::uint8_t>(node < 0 || node > 63 ? 255 : node)))) {
      std::fprintf(stderr, "dfbase: at most %zu nodes\n", can.nodes.capacity());
      return 2;
    }
  }
  can.watchdog = o.watchdog == "trust" ? drive::WatchdogPolicy::trust_drive_config : drive::WatchdogPolicy::require_verified;
  // Out-of-range ids become 0, which the base refuses.
  const auto endpoint = [](int id) { return static_cast<std::uint16_t>(id > 0 && id < 65536 ? id : 0); };
  can.watchdog_timeout_endpoint = endpoint(o.watchdog_timeout_endpoint);
  can.enable_watchdog_endpoint = endpoint(o.enable_watchdog_endpoint);
  can.recovery_max_attempts = static_cast<std::uint32_t>(o.recovery_max_attempts < 0 ? 1000 : o.recovery_max_attempts);
  const drive::BaseGeometry geometry = agent::geometry_of(can);
  std::vector<drive::AxisConfig> axes;
  for (std::size_t i = 0; i < can.nodes.size(); ++i) axes.push_back(agent::axis_config_of(can, i));
  static drive::RobotBase base;  // fixed-size, allocation-free; static keeps it off the stack
  if (const Status s = base.configure(geometry, Span<const drive::AxisConfig>(axes.data(), axes.size()));
      !is_ok(s)) {
    std::fprintf(stderr, "dfbase: bad base configuration: %s\n", status_name(s));
    return 2;
  }
  can_bus::DriveBusLink link;
  if (const Status s = link.open(o.interface_name.c_str(), base); !is_ok(s)) {
    std::fprintf(stderr, "dfbase: cannot open %s: %s (errno %d)\n", o.interface_name.c_str(),
                 status_name(s), link.bus().last_errno());
    return 2;
  }
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);

  // A control loop commands every period; so does this one, with a constant command.
  const auto apply_command = [&]() {
    return geometry.kind == drive::BaseKind::mecanum
               ? base.command_body_velocity(o.forward_mps, o.sideways_mps, o.turn_radps)
               : base.command_unicycle(o.forward_mps, o.turn_radps);
  };
  if (const Status s = apply_command(); !is_ok(s)) {
    std::fprintf(stderr, "dfbase: command refused: %s\n", status_name(s));
    return 2;
  }

  runtime::PeriodicTimer timer(static_cast<std::int64_t>(o.period_s * 1e9));
  const double start_s = runtime::monotonic_now_s();
  base.start(start_s);
  double next_report_s = start_s;
  bool was_ok = false;
  can_bus::BusState last_bus_state = can_bus::BusState::error_active;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  for (;;) {
    timer.wait_next();
    const double now_s = runtime::monotonic_now_s();
    if (g_stop_requested != 0 || (o.duration_s > 0.0 && now_s - start_s >= o.duration_s)) break;
    apply_command();
    link.service(now_s);
    const drive::BaseHealth health = base.health();
    // Bus-off is reported the moment it is seen: nothing reaches the drives until the
    // controller restarts (the interface's restart-ms, docs/motor-drives.md).
    const can_bus::BusState bus_state = link.bus().health().state();
    if (bus_state != last_bus_state) {
      std::printf("t=%.3f bus=%s bus_off_events=%u restarts=%u\n", now_s - start_s,
                  can_bus::bus_state_name(bus_state), link.bus().health().counters().bus_off_events,
                  link.bus().health().counters().restarts);
      last_bus_state = bus_state;
    }
    if (health.ok != was_ok) {
      std::printf("t=%.3f health=%s node=%u state=%s reason=%s axis_error=0x%08x recovery_exhausted=%d\n",
                  now_s - start_s, health.ok ? "ok" : "not_ok", health.node_id, drive::axis_state_name(health.state),
                  drive::fault_reason_name(health.reason), health.axis_error, health.recovery_exhausted ? 1 : 0);
      was_ok = health.ok;
    }
    if (o.report_period_s > 0.0 && now_s >= next_report_s) {
      const Pose& pose = base.odometry();
      std::printf("t=%.3f x_m=%.4f y_m=%.4f theta_rad=%.4f bus=%s\n", now_s - start_s, pose.x_m,
                  pose.y_m, pose.theta_rad, can_bus::bus_state_name(link.bus().health().state()));
      next_report_s += o.report_period_s;
    }
  }

  // Leave the drives safe: an orderly stop (zero, then idle) or an Estop, flushed out.
  const double end_s = runtime::monotonic_now_s();
  const drive::BaseHealth final_health = base.health();
  if (o.estop_at_end) {
    base.estop(end_s);
  } else {
    base.stop(end_s);
  }
  for (int i = 0; i < 5; ++i) {
    timer.wait_next();
    link.service(runtime::monotonic_now_s());
  }
  const drive::BaseCounters& c = base.counters();
  std::printf("end health=%s frames=%u malformed=%u unknown_node=%u odometry_updates=%u overruns=%llu\n",
              final_health.ok ? "ok" : "not_ok", c.frames, c.malformed, c.unknown_node,
              c.odometry_updates, static_cast<unsigned long long>(timer.overruns()));
  return final_health.ok ? 0 : 3;
}
