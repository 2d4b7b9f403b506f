// dfdrives: emulated ODrive drives answering on a SocketCAN interface in real time, as the
// simulator's robots' motor drivers do — for testing firmware (dfbase, dfagent, or a real
// robot's own code) without hardware.
//
//   dfdrives --interface vcan0 --nodes 1,2 --fault 2:silent:3.0
//
// Runs until --duration-s or SIGINT/SIGTERM, then prints one line per axis with its state,
// error bits and counters.
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <string>

#include "dfcov/version.hpp"

#include "can/bus_frame_sink.hpp"
#include "dfcov/can_bus/socketcan_bus.hpp"
#include "dfcov/runtime/monotonic_clock.hpp"
#include "dfcov/runtime/periodic_timer.hpp"
#include "drives/drive_bank.hpp"

namespace {

volatile std::sig_atomic_t g_stop_requested = 0;
void request_stop(int) { g_stop_requested = 1; }

bool parse_fault_kind(const std::string& text, dfcov::sim::DriveFault& fault) {
  using dfcov::sim::DriveFault;
  if (text == "none") fault = DriveFault::none;
  else if (text == "silent") fault = DriveFault::silent;
  else if (text == "error") fault = DriveFault::error;
  else if (text == "corrupt") fault = DriveFault::corrupt_frames;
  else if (text == "flood") fault = DriveFault::flood;
  else return false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace dfcov;
  std::string interface_name = "vcan0";
  std::vector<int> nodes{1, 2};
  std::vector<std::string> faults;
  double duration_s = 0.0;
  double step_s = 0.001;
  sim::EmulatedAxisConfig axis_template;
  CLI::App app{"Emulated ODrive motor drives (CAN Simple) on a SocketCAN interface"};
  app.set_version_flag("--version", std::string("dfdrives ") + dfcov::kVersionLine);
  app.option_defaults()->always_capture_default();  // --help shows every default
  app.add_option("--interface", interface_name);
  app.add_option("--nodes", nodes, "node ids of the emulated axes")->delimiter(',');
  app.add_option("--fault", faults, "NODE:KIND:AT_S with KIND silent|error|corrupt|flood|none, "
                                    "AT_S seconds after start (repeatable)");
  app.add_option("--flood-period-s", axis_template.flood_period_s,
                 "flood: one frame every this long (250 us: a full 500 kbit/s bus)");
  app.add_option("--flood-can-id", axis_template.flood_can_id,
                 "flood: the CAN id babbled (-1: the flooding drive's own heartbeat id); while it "
                 "floods, frames with higher ids lose arbitration: no emulated drive hears or sends them");
  app.add_option("--duration-s", duration_s, "0: until SIGINT/SIGTERM");
  app.add_option("--step-s", step_s, "emulation step");
  app.add_option("--watchdog-timeout-s", axis_template.watchdog_timeout_s,
                 "watchdog timeout at power-up (the firmware writes its own at bring-up)");
  app.add_flag("--watchdog-enabled", axis_template.watchdog_enabled,
               "power up with the watchdog enabled (a real ODrive ships with it off)");
  app.add_option("--motor-tau-s", axis_template.motor.tau_s);
  app.add_option("--motor-accel-limit-revps2", axis_template.motor.accel_limit_revps2);
  app.add_option("--motor-vel-limit-revps", axis_template.motor.vel_limit_revps);
  CLI11_PARSE(app, argc, argv);

  std::vector<sim::EmulatedAxisConfig> axes;
  for (const int node : nodes) {
    sim::EmulatedAxisConfig axis = axis_template;
    axis.node_id = static_cast<std::uint8_t>(node < 0 || node > 63 ? 255 : node);
    axes.push_back(axis);
  }
  sim::DriveBank bank;
  if (const Status s = bank.configure(Span<const sim::EmulatedAxisConfig>(axes.data(), axes.size()));
      !is_ok(s)) {
    std::fprintf(stderr, "dfdrives: bad drive configuration: %s\n", status_name(s));
    return 2;
  }
  for (const std::string& text : faults) {
    int node = -1;
    char kind[16] = {};
    double at_s = 0.0;
    sim::DriveFault fault = sim::DriveFault::none;
    if (std::sscanf(text.c_str(), "%d:%15[a-z]:%lf", &node, kind, &at_s) != 3 ||
        !parse_fault_kind(kind, fault) || node < 0 || node > 63 ||
        !is_ok(bank.schedule_fault(static_cast<std::uint8_t>(node), fault, at_s))) {
      std::fprintf(stderr, "dfdrives: bad --fault '%s' (NODE:silent|error|corrupt|flood|none:AT_S, a node of --nodes)\n",
                   text.c_str());
      return 2;
    }
  }

  can_bus::SocketCanBus bus;
  if (const Status s = bus.open(interface_name.c_str(), {}); !is_ok(s)) {
    std::fprintf(stderr, "dfdrives: cannot open %s: %s (errno %d)\n", interface_name.c_str(),
                 status_name(s), bus.last_errno());
    return 2;
  }
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  sim::BusFrameSink sink(bus);

  // The bank's clock is seconds since start, so --fault times read naturally.
  runtime::PeriodicTimer timer(static_cast<std::int64_t>(step_s * 1e9));
  const double start_s = runtime::monotonic_now_s();
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::printf("dfdrives: %zu axes on %s\n", bank.axis_count(), interface_name.c_str());
  while (g_stop_requested == 0) {
    timer.wait_next();
    const double now_s = runtime::monotonic_now_s() - start_s;
    if (duration_s > 0.0 && now_s >= duration_s) break;
    can_bus::ReceivedFrame received;
    for (int i = 0; i < 256 && bus.receive(received) == can_bus::ReceiveOutcome::frame; ++i) {
      bank.on_frame(received.frame, now_s - received.age_s);
    }
    bank.advance(now_s, sink);
    bus.flush();
  }
  for (std::size_t i = 0; i < bank.axis_count(); ++i) {
    const sim::EmulatedAxis& axis = bank.axis(i);
    const sim::AxisCounters c = axis.counters();
    std::printf("axis node=%u state=%u error=0x%08x velocity_revps=%.4f received=%llu rejected=%llu "
                "watchdog_trips=%llu flood_frames=%llu\n",
                axes[i].node_id, axis.axis_state(), axis.axis_error(), axis.velocity_revps(),
                static_cast<unsigned long long>(c.frames_received),
                static_cast<unsigned long long>(c.frames_rejected),
                static_cast<unsigned long long>(c.watchdog_trips),
                static_cast<unsigned long long>(c.flood_frames_sent));
  }
  std::printf("dfdrives: overruns=%llu send_failures=%llu lost_to_flood=%llu\n",
              static_cast<unsigned long long>(timer.overruns()),
              static_cast<unsigned long long>(sink.send_failures()),
              static_cast<unsigned long long>(bank.frames_lost_to_flood()));
  return 0;
}
