// dfmonitor: an operator's live view of a fleet on a DDS domain (docs/monitor.md). It reads
// AgentPose and AgentStatus, as any robot of the team or the simulator would, and shows one
// line per robot, redrawn every --refresh-s: mode, pose, speed, ξ_i, overruns, worst cycle, rejected
// samples, faults, each drive's state and error, and how long ago it was last heard; a robot
// heard from nothing for longer than --silent-after-s is marked SILENT. It writes nothing to
// the domain.
//   dfmonitor [--domain-id D] [--config FILE] [--secure PKI_DIR [--identity NAME]] [--refresh-s S] [--silent-after-s S] [--duration-s S] [--plain]
// Exit status: 0 at the end of --duration-s or after SIGINT/SIGTERM, 1 when the DDS domain
// cannot be joined, 2 on a bad command line.
#include <sys/ioctl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "dfcov/dds/dds_link.hpp"
#include "dfcov/monitor/frame_format.hpp"
#include "dfcov/monitor/from_msg.hpp"
#include "dfcov/monitor/robot_table.hpp"
#include "dfcov/monitor/screen.hpp"
#include "dfcov/version.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitNoDomain = 1;
constexpr int kExitBadInput = 2;
// The link's inboxes hold ~64 poses: a team of 32 at 20 Hz fills them in 0.1 s, so the monitor
// drains at least this often whatever its refresh period.
constexpr std::int64_t kMaxWait_ns = 20'000'000;

volatile std::sig_atomic_t g_stop_requested = 0;
void request_stop(int) { g_stop_requested = 1; }

double steady_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The terminal's size, 0 × 0 when it cannot tell.
winsize terminal_size() {
  winsize size{};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) != 0) return winsize{};
  return size;
}

void write_out(const std::string& bytes) {
  (void)std::fwrite(bytes.data(), 1, bytes.size(), stdout);
  (void)std::fflush(stdout);
}

// Every sample waiting in the link, into the table, stamped with the monitor's clock.
void drain(dfcov::dds::DdsLink& link, dfcov::monitor::RobotTable& table, double now_s) {
  dfcov_msg_AgentPose pose{};
  while (link.take(pose)) table.on_pose(dfcov::monitor::from_msg(pose), now_s);
  dfcov_msg_AgentStatus status{};
  while (link.take(status)) table.on_status(dfcov::monitor::from_msg(status), now_s);
}

std::uint64_t samples_dropped(const dfcov::dds::DdsLink& link) {
  using dfcov::dds::Topic;
  const auto dropped = [&](Topic topic) {
    const dfcov::dds::TopicCounters c = link.counters(topic);
    return static_cast<std::uint64_t>(c.inbox_dropped) + static_cast<std::uint64_t>(c.rejected);
  };
  return dropped(Topic::agent_pose) + dropped(Topic::agent_status);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dfmonitor: a live view of every robot on a DDS domain (pose, speed, xi, faults, drives, silence)"};
  app.set_version_flag("--version", std::string("dfmonitor ") + dfcov::kVersionLine);
  app.option_defaults()->always_capture_default();  // --help shows every default
  std::uint32_t domain_id = 0;
  std::string config_path = DFCOV_MONITOR_DEFAULT_CONFIG;
  double refresh_s = 0.5;
  double silent_after_s = 1.0;
  double duration_s = 0.0;
  bool plain = false;
  std::string pki_dir;
  std::string identity = "launcher";
  app.add_option("--domain-id", domain_id, "the fleet's DDS domain")->check(CLI::Range(0u, 232u));
  auto* config_option =
      app.add_option("--config", config_path,
                     "Cyclone DDS XML configuration (without --config, CYCLONEDDS_URI wins when it is set)")
          ->check(CLI::ExistingFile);
  app.add_option("--refresh-s", refresh_s, "seconds between two redraws")->check(CLI::Range(0.02, 3600.0));
  app.add_option("--silent-after-s", silent_after_s, "a robot heard from nothing for longer is marked SILENT")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--duration-s", duration_s, "stop after this long (0 = run until interrupted)")
      ->check(CLI::Range(0.0, 1e9));
  auto* secure_option = app.add_option(
      "--secure", pki_dir,
      "DDS Security: the PKI folder (scripts/make-test-pki.sh); the configuration defaults to config/cyclonedds-secure.xml")
                            ->check(CLI::ExistingDirectory);
  app.add_option("--identity", identity, "with --secure: whose certificate and permissions (docs/security.md)");
  app.add_flag("--plain", plain, "no cursor control: one block of text per refresh (also when not on a terminal)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }

  // Secure: the secure template (unless --config names another) reads the PKI and identity
  // from the environment (config/cyclonedds-secure.xml).
  if (secure_option->count() > 0) {
    if (config_option->count() == 0) config_path = DFCOV_MONITOR_SECURE_CONFIG;
    (void)setenv("DFCOV_PKI_DIR", std::filesystem::absolute(pki_dir).string().c_str(), 1);
    (void)setenv("DFCOV_IDENTITY", identity.c_str(), 1);
  }
  // The same choice as dfsim's launcher: the caller's CYCLONEDDS_URI, else the loopback file;
  // an explicit --config (or --secure) over both.
  if (config_option->count() > 0 || secure_option->count() > 0 || std::getenv("CYCLONEDDS_URI") == nullptr) {
    const std::string uri = "file://" + std::filesystem::absolute(config_path).string();
    (void)setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  }

  // The link holds ~0.5 MB of mailboxes: not on the stack.
  auto link = std::make_unique<dfcov::dds::DdsLink>();
  dfcov::dds::LinkConfig config;
  config.domain_id = domain_id;
  config.subscribes = dfcov::dds::topic_mask(dfcov::dds::Topic::agent_pose, dfcov::dds::Topic::agent_status);
  config.wake_on = config.subscribes;
  if (link->start(config) != dfcov::Status::ok) {
    std::fprintf(stderr, "dfmonitor: cannot join DDS domain %u (dds error %d, CYCLONEDDS_URI=%s)\n", domain_id,
                 link->last_dds_error(), std::getenv("CYCLONEDDS_URI"));
    return kExitNoDomain;
  }
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);

  dfcov::monitor::ScreenMode screen;
  screen.ansi = !plain && isatty(STDOUT_FILENO) == 1;
  dfcov::monitor::RobotTable table;
  dfcov::monitor::FrameContext context;
  context.domain_id = domain_id;
  context.silent_after_s = silent_after_s;
  const double start_s = steady_s();
  double next_draw_s = start_s;
  bool first = true;
  const auto draw = [&](double now_s) {
    const winsize size = screen.ansi ? terminal_size() : winsize{};  // follows a resized terminal
    screen.columns = size.ws_col;
    screen.rows = size.ws_row;
    context.now_s = now_s;
    context.samples_dropped = samples_dropped(*link);
    write_out(dfcov::monitor::render(dfcov::monitor::frame_lines(table, context), screen, first));
    first = false;
  };
  while (g_stop_requested == 0) {
    const std::uint64_t seen = link->arrivals();  // before draining: no arrival is slept through
    double now_s = steady_s();
    drain(*link, table, now_s);
    if (duration_s > 0.0 && now_s - start_s >= duration_s) break;
    if (now_s >= next_draw_s) {
      draw(now_s);
      // A monitor that fell behind draws the next frame one period from now, not in a burst.
      next_draw_s = std::max(next_draw_s + refresh_s, now_s);
    }
    now_s = steady_s();
    const double wait_s = std::min(next_draw_s - now_s, 1e-9 * static_cast<double>(kMaxWait_ns));
    if (wait_s > 0.0) (void)link->wait_arrival(seen, static_cast<std::int64_t>(wait_s * 1e9));
  }
  const double end_s = steady_s();
  drain(*link, table, end_s);
  draw(end_s);  // the last state, whatever the refresh period
  write_out(dfcov::monitor::render_end(screen));
  link->stop();
  return kExitOk;
}
