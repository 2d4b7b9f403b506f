// Command-to-feedback latency over SocketCAN (docs/benchmarks.md, "Motor path on vcan").
// Runs against dfdrives (the emulated ODrives, a separate process as in the real system) on
// the interface given and reports two distributions:
//   frame:    one-way latency of a frame, write() in this process to the kernel's receive stamp
//             of the drive's next frame is not measurable, so this is our own frame looped to a
//             second socket of ours: the kernel path alone;
//   feedback: from writing a new velocity set-point to the first encoder estimate that shows
//             the motor moving towards it (≥ 1 % of the step): bus + emulator step (1 ms) +
//             encoder period (10 ms) + motor response.
//   bench_can_latency INTERFACE DFDRIVES_PATH [SAMPLES]
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "can_frames.hpp"
#include "dfcov/can_bus/socketcan_bus.hpp"
#include "dfcov/runtime/monotonic_clock.hpp"

extern char** environ;

namespace {

using dfcov::can::CommandId;
using dfcov::can::Frame;
using dfcov::can::Message;
using dfcov::can_bus::ReceivedFrame;
using dfcov::can_bus::ReceiveOutcome;
using dfcov::can_bus::SocketCanBus;
using dfcov::runtime::monotonic_now_s;

using dfcov::test::command_message;
using dfcov::test::frame_of;

void print_distribution(const char* name, std::vector<double> samples_s) {
  if (samples_s.empty()) {
    std::printf("%-9s no samples\n", name);
    return;
  }
  std::sort(samples_s.begin(), samples_s.end());
  const auto at = [&](double q) { return 1e6 * samples_s[static_cast<std::size_t>(q * (samples_s.size() - 1))]; };
  std::printf("%-9s n=%zu  min %.0f us  median %.0f us  p90 %.0f us  p99 %.0f us  max %.0f us\n", name,
              samples_s.size(), at(0.0), at(0.5), at(0.9), at(0.99), at(1.0));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s INTERFACE DFDRIVES_PATH [SAMPLES]\n", argv[0]);
    return 2;
  }
  const std::string interface = argv[1];
  const int samples = argc > 3 ? std::atoi(argv[3]) : 200;
  constexpr std::uint8_t kNode = 1;

  // Kernel path: our frame to a second socket of ours.
  SocketCanBus a;
  SocketCanBus b;
  if (!is_ok(a.open(interface.c_str(), {})) || !is_ok(b.open(interface.c_str(), {}))) {
    std::fprintf(stderr, "cannot open %s\n", interface.c_str());
    return 2;
  }
  std::vector<double> frame_s;
  for (int i = 0; i < samples; ++i) {
    const double sent_s = monotonic_now_s();
    a.send(frame_of(command_message(60, CommandId::clear_errors)));
    ReceivedFrame r;
    while (b.receive(r) != ReceiveOutcome::frame) {
    }
    frame_s.push_back(monotonic_now_s() - r.age_s - sent_s);
    usleep(1000);
  }
  b.close();

  // The emulated drive, as a process of its own.
  std::vector<std::string> args{argv[2], "--interface", interface, "--nodes", "1", "--watchdog-timeout-s", "1.0"};
  std::vector<char*> cargs;
  for (std::string& s : args) cargs.push_back(s.data());
  cargs.push_back(nullptr);
  pid_t drives = -1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", 1, 0);
  if (posix_spawn(&drives, argv[2], &actions, nullptr, cargs.data(), environ) != 0) {
    std::fprintf(stderr, "cannot start %s\n", argv[2]);
    return 2;
  }
  usleep(300000);
  const std::uint8_t nodes[] = {kNode};
  SocketCanBus robot;
  robot.open(interface.c_str(), dfcov::Span<const std::uint8_t>(nodes));
  // Bring-up: ask until a heartbeat confirms closed loop (the emulator may still be starting).
  Message mode = command_message(kNode, CommandId::set_controller_mode);
  mode.control_mode = dfcov::can::kControlModeVelocity;
  mode.input_mode = dfcov::can::kInputModePassthrough;
  Message closed = command_message(kNode, CommandId::set_axis_state);
  closed.requested_state = dfcov::can::kAxisStateClosedLoop;
  bool running = false;
  for (int attempt = 0; attempt < 50 && !running; ++attempt) {
    robot.send(frame_of(mode));
    robot.send(frame_of(command_message(kNode, CommandId::set_input_vel)));
    robot.send(frame_of(closed));
    const double until_s = monotonic_now_s() + 0.2;
    ReceivedFrame hb;
    while (!running && monotonic_now_s() < until_s) {
      Message m;
      if (robot.receive(hb) == ReceiveOutcome::frame && is_ok(dfcov::can::decode(hb.frame, m)) &&
          m.command == CommandId::heartbeat && m.axis_state == dfcov::can::kAxisStateClosedLoop) {
        running = true;
      }
    }
  }
  if (!running) {
    std::fprintf(stderr, "the emulated drive never entered closed loop\n");
    kill(drives, SIGKILL);
    return 1;
  }

  std::vector<double> feedback_s;
  int timeouts = 0;
  double current_revps = 0.0;
  ReceivedFrame r;
  for (int i = 0; i < samples; ++i) {
    const double target_revps = (i % 2 == 0) ? 2.0 : 0.0;
    // Let the motor settle (τ = 50 ms), draining the bus so the next reading is fresh.
    const double settle_end_s = monotonic_now_s() + 0.3;
    while (monotonic_now_s() < settle_end_s) {
      Message keep = command_message(kNode, CommandId::set_input_vel);
      keep.input_velocity_revps = static_cast<float>(current_revps);
      robot.send(frame_of(keep));
      while (robot.receive(r) == ReceiveOutcome::frame) {
      }
      usleep(5000);
    }
    Message set = command_message(kNode, CommandId::set_input_vel);
    set.input_velocity_revps = static_cast<float>(target_revps);
    const double sent_s = monotonic_now_s();
    robot.send(frame_of(set));
    const double threshold = 0.01 * std::fabs(target_revps - current_revps);
    for (;;) {
      if (monotonic_now_s() - sent_s > 1.0) {
        ++timeouts;
        break;
      }
      if (robot.receive(r) != ReceiveOutcome::frame) continue;
      Message m;
      if (!is_ok(dfcov::can::decode(r.frame, m)) || m.command != CommandId::get_encoder_estimates) continue;
      const double received_s = monotonic_now_s() - r.age_s;
      if (received_s < sent_s) continue;  // already on its way before the command
      if (std::fabs(static_cast<double>(m.velocity_revps) - current_revps) >= threshold) {
        feedback_s.push_back(received_s - sent_s);
        break;
      }
    }
    current_revps = target_revps;
  }
  kill(drives, SIGTERM);
  waitpid(drives, nullptr, 0);
  print_distribution("frame", frame_s);
  print_distribution("feedback", feedback_s);
  std::printf("feedback timeouts (no response within 1 s): %d\n", timeouts);
  return 0;
}
