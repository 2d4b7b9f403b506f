// dfestop: an operator's emergency stop over DDS, for one robot or for all (docs/agent.md,
// "E-stop"). Robots latch it: they stay stopped until released with --release. It waits for
// the robots to confirm in their AgentStatus (the EStop fault bit) before it says so.
//   dfestop --domain-id D (--robot ID | --all) [--release] [--timeout-s S]
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>
#include <thread>

#include "dfcov/agent/estop_confirmation.hpp"
#include "dfcov/dds/dds_link.hpp"
#include "dfcov/version.hpp"

namespace {

constexpr int kExitConfirmed = 0;
constexpr int kExitNotConfirmed = 1;
constexpr int kExitBadInput = 2;
// --all: robots heard within this long of the start are the team that must confirm.
constexpr double kListenForTeam_s = 1.0;

double realtime_s() {
  timespec ts{};
  (void)clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dfestop: engage or release the emergency stop of one robot or of every robot over DDS"};
  app.set_version_flag("--version", std::string("dfestop ") + dfcov::kVersionLine);
  app.option_defaults()->always_capture_default();
  std::uint32_t domain_id = 0;
  int robot = -1;
  bool all = false;
  bool release = false;
  double timeout_s = 5.0;
  app.add_option("--domain-id", domain_id, "the robots' DDS domain")->required();
  auto* robot_opt = app.add_option("--robot", robot, "the robot's agent id")->check(CLI::Range(1, 65534));
  auto* all_opt = app.add_flag("--all", all, "every robot on the domain");
  robot_opt->excludes(all_opt);
  app.add_flag("--release", release, "release instead of engage (a robot drives again once both its own and the "
                                     "every-robot stop are released)");
  app.add_option("--timeout-s", timeout_s, "how long to wait for the robots to confirm")->check(CLI::Range(0.0, 3600.0));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitConfirmed : kExitBadInput;
  }
  if (robot < 0 && !all) {
    std::fprintf(stderr, "dfestop: say --robot ID or --all\n");
    return kExitBadInput;
  }

  dfcov::dds::DdsLink link;
  dfcov::dds::LinkConfig config;
  config.domain_id = domain_id;
  config.publishes = dfcov::dds::topic_mask(dfcov::dds::Topic::estop);
  config.subscribes = dfcov::dds::topic_mask(dfcov::dds::Topic::agent_status);
  if (link.start(config) != dfcov::Status::ok) {
    std::fprintf(stderr, "dfestop: cannot join DDS domain %u\n", domain_id);
    return kExitNotConfirmed;
  }
  dfcov_msg_EStop stop{};
  stop.target_id = all ? dfcov_msg_kEStopEveryRobot : static_cast<std::uint16_t>(robot);
  stop.engaged = !release;
  stop.time_s = realtime_s();
  if (link.publish(stop) != dfcov::Status::ok) {
    std::fprintf(stderr, "dfestop: the EStop could not be published\n");
    return kExitNotConfirmed;
  }

  // The writer stays while we wait: the EStop is transient-local, so a robot whose reader
  // matches only now (discovery, a restart) still gets it. A release is confirmed by the bit
  // clearing, which for --robot needs the every-robot stop released too.
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed_s = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  dfcov::agent::EStopConfirmation confirmation =
      all ? dfcov::agent::EStopConfirmation::for_every_robot(!release, kListenForTeam_s)
          : dfcov::agent::EStopConfirmation::for_robot(static_cast<std::uint16_t>(robot), !release);
  bool done = false;
  while (!done && elapsed_s() < timeout_s) {
    const std::uint64_t seen = link.arrivals();
    dfcov_msg_AgentStatus status{};
    while (link.take(status)) confirmation.heard(status.agent_id, status.faults);
    done = confirmation.done(elapsed_s());
    if (!done) (void)link.wait_arrival(seen, 50'000'000);
  }
  link.stop();
  const std::map<std::uint16_t, bool>& confirmed = confirmation.robots();
  const char* what = release ? "released" : "ENGAGED";
  if (done) {
    std::printf("dfestop: %s, confirmed by", what);
    for (const auto& [id, ok] : confirmed) std::printf(" %u", id);
    std::printf(" (domain %u)\n", domain_id);
    return kExitConfirmed;
  }
  std::fprintf(stderr, "dfestop: %s on domain %u but not confirmed within %.1f s:", what, domain_id, timeout_s);
  if (confirmed.empty()) std::fprintf(stderr, " no robot heard");
  for (const auto& [id, ok] : confirmed) std::fprintf(stderr, " %u:%s", id, ok ? "yes" : "no");
  std::fprintf(stderr, "\n");
  return kExitNotConfirmed;
}
