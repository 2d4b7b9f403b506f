// Robots on separate hosts (docs/processes.md, "Robots on separate hosts"): every dfagent in a
// network namespace of its own, the simulator in another, joined by veth links to a bridge
// (scripts/netns-team.sh), with the robots' own Cyclone configuration (deploy/cyclonedds/fleet.xml,
// its interface set to the namespaces' dfnet0): real UDP between hosts, multicast discovery, no
// loopback. The deployment must come out as the in-process run's, every robot must have heard the
// whole team, and each robot's interface must have carried the traffic.
// Needs root (namespaces); without it the test says so and is skipped (exit 77).
#include <sched.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "process_test_support.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

constexpr int kSkipped = 77;
constexpr int kRobots = 4;  // deployment_small.toml

std::string g_prefix;  // namespaces of this run

std::string team_script(const char* action) {
  return std::string(DFCOV_NETNS_SCRIPT) + " " + action + " " + g_prefix + " " + std::to_string(kRobots);
}

// The robots' file for hosts on one subnet, with the namespaces' interface and any domain.
std::string write_fleet_config(const std::string& dir) {
  std::ifstream in(DFCOV_FLEET_CONFIG);
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const auto replace = [&xml](const std::string& from, const std::string& to) {
    const std::size_t at = xml.find(from);
    if (at != std::string::npos) xml.replace(at, from.size(), to);
    return at != std::string::npos;
  };
  if (!replace("<NetworkInterface name=\"wlan0\"/>", "<NetworkInterface name=\"dfnet0\"/>") ||
      !replace("<Domain Id=\"10\">", "<Domain Id=\"any\">")) {
    return {};
  }
  const std::string path = dir + "/cyclonedds-netns.xml";
  std::ofstream(path) << xml;
  return path;
}

// Packets the namespace's dfnet0 received, from `ip -s -j link`.
long received_packets(const std::string& netns) {
  const std::string command = "ip -n " + netns + " -s -j link show dfnet0";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return -1;
  std::string out;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe.get())) > 0;) out.append(buffer, n);
  const nlohmann::json j = nlohmann::json::parse(out, nullptr, false);
  if (j.is_discarded() || !j.is_array() || j.empty()) return -1;
  return j[0]["stats64"]["rx"]["packets"].get<long>();
}

void robots_on_separate_hosts_deploy_like_in_process(void** /*state*/) {
  const std::string scenario = dfcov::test::scenario_path("deployment_small.toml");
  const std::string in_dir = dfcov::test::fresh_out_dir("netns-in");
  const std::string pr_dir = dfcov::test::fresh_out_dir("netns-pr");
  const std::string config = write_fleet_config(pr_dir);
  assert_false(config.empty());
  assert_int_equal(dfcov::test::run_dfsim(scenario, in_dir, "in-process"), 0);

  // From here on this program and dfsim, its child, are the simulator's host.
  const std::string world = "/run/netns/" + g_prefix + "world";
  const int world_fd = open(world.c_str(), O_RDONLY | O_CLOEXEC);
  assert_true(world_fd >= 0);
  assert_int_equal(setns(world_fd, CLONE_NEWNET), 0);
  close(world_fd);
  setenv("CYCLONEDDS_URI", ("file://" + config).c_str(), 1);
  assert_int_equal(dfcov::test::run_dfsim(scenario, pr_dir, "processes",
                                          {"--actuation", "ideal", "--netns-prefix", g_prefix, "--domain-id", "7"}),
                   0);

  const nlohmann::json si = dfcov::test::read_summary(in_dir);
  const nlohmann::json sp = dfcov::test::read_summary(pr_dir);
  for (const auto& [id, agent] : sp["processes"]["agents"].items()) {
    if (agent["dead"].get<bool>()) fail_msg("agent %s died", id.c_str());
  }
  const double xi_in = si["final"]["xi_norm"].get<double>();
  const double xi_pr = sp["final"]["xi_norm"].get<double>();
  const double closest_m = sp["run"]["min_pair_distance"].get<double>();
  std::printf("final xi/xi0: in-process %.4f, separate hosts %.4f; closest pair %.3f m\n", xi_in, xi_pr, closest_m);
  assert_true(std::fabs(xi_in - xi_pr) <= 0.05);
  assert_true(closest_m >= 0.5);  // r

  // Each robot heard the other three, over its own interface.
  for (int i = 0; i < kRobots; ++i) {
    const long packets = received_packets(g_prefix + std::to_string(i));
    std::printf("%s%d: dfnet0 received %ld packets\n", g_prefix.c_str(), i, packets);
    // 100 steps, each with at least the world's clock and three neighbours' poses, which Cyclone
    // may pack into one datagram per sender: ≥ 4 a step (about 10 were seen).
    assert_true(packets >= 400);
  }
  for (const auto& [id, agent] : sp["processes"]["agents"].items()) {
    std::ifstream log(pr_dir + "/agents/agent_" + id + ".log");
    std::stringstream text;
    text << log.rdbuf();
    if (text.str().find("neighbours_known=3 ") == std::string::npos) fail_msg("agent %s did not know its team", id.c_str());
  }
}

}  // namespace

int main() {
  g_prefix = "dfn" + std::to_string(getpid() % 100000) + "-";
  if (std::system(team_script("up").c_str()) != 0) {
    std::printf("skipped: network namespaces cannot be made here (needs root and iproute2)\n");
    (void)std::system(team_script("down").c_str());
    return kSkipped;
  }
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(robots_on_separate_hosts_deploy_like_in_process),
  };
  const int failed = cmocka_run_group_tests(tests, nullptr, nullptr);
  (void)std::system(team_script("down").c_str());
  return failed;
}
