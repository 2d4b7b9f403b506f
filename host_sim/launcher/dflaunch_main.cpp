// dflaunch: sends a scenario's mission to real robots over DDS, without the simulator, and
// stays up so that robots that start later still get it (docs/launcher.md). It also sends the
// operator's e-stops: commands on its standard input (estop all|ID, release all|ID, status,
// help) and SIGUSR1 (estop all).
//
//   dflaunch --scenario FILE [--domain-id D] [--listen-s S] [--config FILE] [--secure PKI_DIR [--identity NAME]]
//
// Exit status: 0 after SIGINT/SIGTERM, 2 on a bad command line or scenario file, 3 when DDS
// cannot be opened (or the first Mission not written), 4 when the first mission's id would be
// one the robots refuse (too far ahead of this host's clock).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <optional>
#include <string>
#include <vector>

#include "dfcov/agent/fault_bits.hpp"
#include "dfcov/runtime/synchronised_clock.hpp"
#include "dfcov/version.hpp"
#include "launcher/dds_environment.hpp"
#include "launcher/launcher_link.hpp"
#include "launcher/mission_id_choice.hpp"
#include "launcher/mission_plan.hpp"
#include "launcher/operator_console.hpp"
#include "launcher/robot_roster.hpp"
#include "processes/mission_message.hpp"
#include "scenario/scenario.hpp"

namespace {

using namespace dfcov;

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitNoDds = 3;
constexpr int kExitIdRefused = 4;

// The longest the launcher sleeps on its link before it looks at signals, the operator's
// console and the retask times: an operator's e-stop waits at most this long to go out.
constexpr double kLookEvery_s = 0.05;
constexpr double kReportEvery_s = 1.0;

volatile std::sig_atomic_t g_stop_requested = 0;
volatile std::sig_atomic_t g_estop_all_requested = 0;
void request_stop(int) { g_stop_requested = 1; }
void request_estop_all(int) { g_estop_all_requested = 1; }

// SIGUSR1 since the last call.
bool take_estop_all_request() {
  if (g_estop_all_requested == 0) return false;
  g_estop_all_requested = 0;
  return true;
}

double wall_now_s() { return 1e-9 * static_cast<double>(runtime::wall_since_epoch_ns()); }
double steady_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// "2026-12-24T06:40:01Z"
std::string utc_text() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  (void)gmtime_r(&now, &tm);
  char text[32];
  (void)std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

class Launch {
 public:
  Launch(const sim::Scenario& scenario, launcher::LauncherLink& link)
      : scenario_(scenario), link_(link), console_(STDIN_FILENO, link) {}

  // Takes every AgentStatus waiting into the roster and the e-stop confirmations.
  void drain() {
    dfcov_msg_AgentStatus status{};
    while (link_.take_status(status)) {
      const bool estopped = (status.faults & agent::kFaultEStop) != 0;
      const std::string warning =
          roster_.heard(status.agent_id, status.mission_id, steady_now_s(), wall_now_s(), estopped);
      if (!warning.empty()) std::fprintf(stderr, "dflaunch: warning: %s\n", warning.c_str());
      console_.heard(status.agent_id, status.faults);
    }
  }

  // The operator's commands and SIGUSR1, after drain().
  void serve_operator() { console_.serve(roster_, take_estop_all_request(), steady_now_s(), wall_now_s()); }

  // The roster's line, when it changed and the last one is at least kReportEvery_s old.
  void report() {
    const double now = steady_now_s();
    if (now - last_report_s_ < kReportEvery_s) return;
    const std::string line = roster_.report(now);
    if (line == last_line_) return;
    std::printf("dflaunch: %s\n", line.c_str());
    last_line_ = line;
    last_report_s_ = now;
  }

  // Empty when published; else why not, and `refused` says whether the id rule refused it.
  std::string publish(const launcher::PlannedMission& planned, double scenario_t_s, bool& refused) {
    refused = false;
    drain();
    std::optional<std::uint32_t> seen = roster_.highest_reported();
    if (last_issued_) seen = seen ? std::max(*seen, *last_issued_) : *last_issued_;
    const double now_s = wall_now_s();
    const launcher::MissionIdChoice choice = launcher::choose_mission_id(now_s, seen);
    if (!choice.ok) {
      refused = true;
      return choice.refusal;
    }
    const sim::MissionMessages messages = sim::mission_messages(choice.id, scenario_, planned.mission, planned.raster);
    if (const std::string e = link_.publish(messages); !e.empty()) return e;
    last_issued_ = choice.id;
    std::printf(
        "dflaunch: mission %u (%s) published at %s (%.3f s on the robots' clock), scenario time %.1f s, "
        "%u density tiles\n",
        choice.id, launcher::task_kind_name(planned.mission.task.kind), utc_text().c_str(), now_s, scenario_t_s,
        messages.mission.density_tile_count);
    return {};
  }

 private:
  const sim::Scenario& scenario_;
  launcher::LauncherLink& link_;
  launcher::RobotRoster roster_;
  launcher::OperatorConsole console_;
  std::optional<std::uint32_t> last_issued_;
  std::string last_line_;
  double last_report_s_ = -1e9;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dflaunch: send a scenario's mission (and its retasks) to real robots over DDS, without the simulator"};
  app.set_version_flag("--version", std::string("dflaunch ") + dfcov::kVersionLine);
  app.option_defaults()->always_capture_default();  // --help shows every default
  std::string scenario_path;
  std::uint32_t domain_id = 0;
  double listen_s = 1.5;
  launcher::DdsEnvironment dds_env;
  dds_env.loopback_config = DFCOV_LAUNCHER_LOOPBACK_CONFIG;
  dds_env.secure_config = DFCOV_LAUNCHER_SECURE_CONFIG;
  app.add_option("--scenario", scenario_path, "scenario file (TOML, docs/scenario-format.md)")->required();
  app.add_option("--domain-id", domain_id, "the robots' DDS domain")->check(CLI::Range(0u, 232u));
  app.add_option("--listen-s", listen_s,
                 "seconds to hear the robots' mission ids (AgentStatus) before the first publish")
      ->check(CLI::Range(0.0, 600.0));
  app.add_option("--config", dds_env.config_path,
                 "Cyclone DDS XML configuration (without it, CYCLONEDDS_URI when set, else the loopback file)");
  auto* secure_option =
      app.add_option("--secure", dds_env.pki_dir,
                     "DDS Security: the PKI folder (scripts/make-test-pki.sh); the configuration defaults to "
                     "config/cyclonedds-secure.xml");
  app.add_option("--identity", dds_env.identity, "with --secure: whose certificate and permissions (docs/security.md)")
      ->needs(secure_option);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);

  sim::ScenarioLoad load = sim::load_scenario_file(scenario_path);
  for (const sim::ScenarioError& e : load.errors) std::fprintf(stderr, "%s\n", e.to_string().c_str());
  if (!load.scenario) {
    std::fprintf(stderr, "dflaunch: %s: not a scenario dflaunch can send\n", scenario_path.c_str());
    return kExitBadInput;
  }
  const sim::Scenario& scenario = *load.scenario;
  if (const std::string e = launcher::launch_refusal(scenario); !e.empty()) {
    std::fprintf(stderr, "dflaunch: %s: %s\n", scenario_path.c_str(), e.c_str());
    return kExitBadInput;
  }
  if (const std::string e = launcher::enter_dds_environment(dds_env); !e.empty()) {
    std::fprintf(stderr, "dflaunch: %s\n", e.c_str());
    return kExitBadInput;
  }

  launcher::LauncherLink link;
  if (const std::string e = link.start(domain_id); !e.empty()) {
    std::fprintf(stderr, "dflaunch: cannot join DDS domain %u: %s (CYCLONEDDS_URI=%s)\n", domain_id, e.c_str(),
                 std::getenv("CYCLONEDDS_URI"));
    return kExitNoDds;
  }
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  std::signal(SIGUSR1, request_estop_all);
  // Started in the background of a shell, reading the terminal would stop the launcher (and
  // its retasks); ignored, the read fails instead and is tried again later (console_reader.hpp).
  std::signal(SIGTTIN, SIG_IGN);
  const std::vector<launcher::PlannedMission> plan = launcher::mission_plan(scenario);
  std::printf("dflaunch: scenario %s (%s), domain %u%s: %zu mission(s); listening %.1f s for the robots' mission ids\n",
              scenario.name.c_str(), scenario_path.c_str(), domain_id, dds_env.pki_dir.empty() ? "" : ", secure",
              plan.size(), listen_s);

  Launch launch(scenario, link);
  const double listen_until = steady_now_s() + listen_s;
  while (g_stop_requested == 0 && steady_now_s() < listen_until) {
    link.wait_for_status(std::min(kLookEvery_s, std::max(0.0, listen_until - steady_now_s())));
    launch.drain();
    launch.serve_operator();
  }

  // Scenario time 0 is the first publish; retasks follow on the wall clock (steady, so a clock
  // step on the host does not move them).
  const double t0 = steady_now_s();
  std::size_t next = 0;
  while (g_stop_requested == 0) {
    const double t = steady_now_s() - t0;
    while (next < plan.size() && t + 1e-9 >= plan[next].at_s) {
      bool refused = false;
      const std::string e = launch.publish(plan[next], plan[next].at_s, refused);
      if (!e.empty()) {
        std::fprintf(stderr, "dflaunch: %s mission (scenario time %.1f s) not published: %s\n",
                     next == 0 ? "the first" : "the retask", plan[next].at_s, e.c_str());
        if (next == 0) {
          link.stop();
          return refused ? kExitIdRefused : kExitNoDds;
        }
        // A retask refused: the robots keep the mission they run.
      }
      ++next;
    }
    const double until_next = next < plan.size() ? plan[next].at_s - (steady_now_s() - t0) : kLookEvery_s;
    link.wait_for_status(std::clamp(until_next, 0.0, kLookEvery_s));
    launch.drain();
    launch.report();
    launch.serve_operator();
  }
  link.stop();
  std::printf("dflaunch: stopped\n");
  return kExitOk;
}
