// DDS Security end to end (docs/security.md): dfsim's process mode with ideal actuation
// (scenarios/effective_coverage_small.toml, three dfagents) under --secure, with a stranger
// beside it — tests/security/dfsec_intruder.c, a participant built from idl/dfcov.idl alone.
//  (a) without a certificate the stranger reads nothing and injects nothing: no sample of it
//      reaches any agent or the simulator (every counter that would show one stays 0, while
//      the same probe in a plain run is heard), and the run covers as a plain run does;
//  (b) with a valid certificate, robot 1's, it cannot publish as robot 2 (its writer in robot
//      2's partition is refused) nor Mission or SimClock; a pose it publishes in its own
//      partition under robot 2's id is dropped and counted by the receivers;
//  (d) dfmonitor --secure (the launcher's identity) sees the three robots of a secure run;
//      dfmonitor without security, watching the same run, sees none;
//  (c) a secure run covers like a plain one (the tolerances test_processes_ideal uses between
//      the modes: the runs are not bit-identical, the order in which reliable samples land
//      between ticks varies from run to run, secure or not).
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "dds_test_support.hpp"
#include "process_test_support.hpp"
#include "dfcov_test.hpp"  // last

namespace {

using Fields = std::map<std::string, long long>;

const std::string kScenario = "effective_coverage_small.toml";
const std::vector<int> kAgentIds = {1, 2, 3};

int domain_id() { return static_cast<int>(dfcov::test::private_domain_id()); }

const std::string& pki_dir() {
  static const std::string dir = [] {
    const std::string d = dfcov::test::fresh_out_dir("pki");
    const std::string command = std::string("'") + DFCOV_MAKE_PKI + "' '" + d + "' 1 2 3 > '" + d + ".log' 2>&1";
    return std::system(command.c_str()) == 0 ? d : std::string();
  }();
  return dir;
}

std::vector<std::string> run_args(bool secure) {
  std::vector<std::string> a = {"--actuation", "ideal", "--domain-id", std::to_string(domain_id())};
  if (secure) {
    a.push_back("--secure");
    a.push_back(pki_dir());
  }
  return a;
}

// "k1=v1 k2=v2 ..." after a prefix, numbers only.
Fields parse_fields(const std::string& line) {
  Fields f;
  std::istringstream in(line);
  std::string word;
  while (in >> word) {
    const auto eq = word.find('=');
    if (eq == std::string::npos) continue;
    char* end = nullptr;
    const std::string value = word.substr(eq + 1);
    const long long v = std::strtoll(value.c_str(), &end, 0);
    if (end != value.c_str()) f[word.substr(0, eq)] = v;
  }
  return f;
}

// The stranger, started before the run and stopped after it. `identity` empty: the loopback
// configuration without security (no certificate at all).
struct Intruder {
  pid_t pid = -1;
  std::string out_path;
};

Intruder start_intruder(const std::string& tag, const std::string& identity, const std::vector<std::string>& extra) {
  Intruder in;
  in.out_path = pki_dir() + "/intruder-" + tag + ".txt";
  std::vector<std::string> args = {"dfsec_intruder", "--domain", std::to_string(domain_id()), "--seconds", "120"};
  args.insert(args.end(), extra.begin(), extra.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  in.pid = fork();
  if (in.pid == 0) {
    // Single-threaded test program: setenv between fork and exec is safe here.
    if (!identity.empty()) {
      setenv("CYCLONEDDS_URI", (std::string("file://") + DFCOV_SECURE_CONFIG).c_str(), 1);
      setenv("DFCOV_PKI_DIR", pki_dir().c_str(), 1);
      setenv("DFCOV_IDENTITY", identity.c_str(), 1);
    }
    std::FILE* f = std::freopen(in.out_path.c_str(), "w", stdout);
    if (f == nullptr || dup2(fileno(stdout), STDERR_FILENO) < 0) _exit(126);
    execv(DFCOV_INTRUDER_PATH, argv.data());
    _exit(127);
  }
  return in;
}

Fields stop_intruder(const Intruder& in) {
  if (in.pid > 0) {
    ::kill(in.pid, SIGTERM);
    int status = 0;
    (void)waitpid(in.pid, &status, 0);
  }
  std::ifstream file(in.out_path);
  std::string line;
  std::string all;
  Fields f;
  while (std::getline(file, line)) {
    all += line + "\n";
    if (line.rfind("intruder:", 0) == 0) f = parse_fields(line);
  }
  std::printf("%s", all.c_str());
  return f;
}

// Each agent's counters from its log's end line (firmware/agent dfagent_main.cpp).
std::map<int, Fields> agent_ends(const std::string& out_dir) {
  std::map<int, Fields> ends;
  for (const int id : kAgentIds) {
    std::ifstream log(out_dir + "/agents/agent_" + std::to_string(id) + ".log");
    std::string line;
    while (std::getline(log, line)) {
      if (line.find(" end: ") != std::string::npos) ends[id] = parse_fields(line);
    }
  }
  return ends;
}

void no_agent_died(const nlohmann::json& summary) {
  for (const auto& [id, agent] : summary["processes"]["agents"].items()) {
    if (agent["dead"].get<bool>()) fail_msg("agent %s died", id.c_str());
  }
}

void covers_alike(const nlohmann::json& a, const nlohmann::json& b, const char* what) {
  const double xi_a = a["final"]["xi_norm"].get<double>();
  const double xi_b = b["final"]["xi_norm"].get<double>();
  const double cov_a = a["final"]["covered_fraction"].get<double>();
  const double cov_b = b["final"]["covered_fraction"].get<double>();
  std::printf("%s: final xi/xi0 %.4f vs %.4f, covered %.4f vs %.4f\n", what, xi_a, xi_b, cov_a, cov_b);
  assert_true(std::fabs(xi_a - xi_b) <= 0.05);
  assert_true(std::fabs(cov_a - cov_b) <= 0.10);
}

// The runs a stranger or a monitor watches last 40 s simulated (a few seconds of wall time), so
// that their discovery and security handshakes, which take a moment on a loaded machine, are
// long done before the run ends.
const std::vector<std::string> kWatchedRun = {"--set", "time.duration_s=40"};

std::string run(const char* tag, bool secure, const std::vector<std::string>& extra = {}) {
  const std::string out = dfcov::test::fresh_out_dir(tag);
  std::vector<std::string> args = run_args(secure);
  args.insert(args.end(), extra.begin(), extra.end());
  assert_int_equal(dfcov::test::run_dfsim(dfcov::test::repo_scenario_path(kScenario.c_str()), out, "processes", args),
                   0);
  return out;
}

void the_pki_is_made(void** /*state*/) {
  assert_false(pki_dir().empty());
  for (const char* f : {"/identity_ca.pem", "/permissions_ca.pem", "/governance.p7s", "/agent-2/cert.pem",
                        "/agent-2/permissions.p7s", "/sim/key.pem", "/launcher/permissions.p7s"}) {
    std::ifstream in(pki_dir() + f);
    if (!in) fail_msg("missing %s%s", pki_dir().c_str(), f);
  }
}

void a_stranger_without_certificate_gets_nothing(void** /*state*/) {
  // The probe works: in a plain run the same stranger reads the team and is heard speaking as 2.
  const std::vector<std::string> probe = {"--read", "--pose-as", "2", "--partition", "dfcov.agent.2"};
  Intruder plain_in = start_intruder("plain", "", probe);
  const std::string plain_out = run("plain-probed", false, kWatchedRun);
  const Fields heard = stop_intruder(plain_in);
  assert_true(heard.count("poses_read") == 1 && heard.at("poses_read") > 0);
  long long plain_conflicts = 0;
  for (const auto& [id, end] : agent_ends(plain_out)) plain_conflicts += end.at("id_conflicts");
  assert_true(plain_conflicts > 0);

  // Secure: it also tries Mission and SimClock; nothing of it is read and nothing is heard.
  std::vector<std::string> all = probe;
  all.insert(all.end(), {"--mission", "--clock"});
  Intruder in = start_intruder("nocert", "", all);
  const std::string out = run("secure-probed", true, kWatchedRun);
  const Fields f = stop_intruder(in);
  assert_int_equal(f.at("participant"), 0);
  assert_true(f.at("written") > 0);  // it did write: nobody took it
  assert_int_equal(f.at("poses_read"), 0);
  assert_int_equal(f.at("stepdone_read"), 0);
  assert_int_equal(f.at("clocks_read"), 0);
  assert_int_equal(f.at("missions_read"), 0);
  const std::map<int, Fields> ends = agent_ends(out);
  assert_int_equal(ends.size(), kAgentIds.size());
  for (const auto& [id, end] : ends) {
    assert_int_equal(end.at("id_conflicts"), 0);
    assert_int_equal(end.at("wrong_partition"), 0);
    assert_int_equal(end.at("missions_applied"), 1);  // the simulator's, and no other
    assert_int_equal(end.at("missions_rejected"), 0);
    assert_int_equal(end.at("clock_ignored"), 0);
    // (`rejected` is no witness: a neighbour's first poses can beat its descriptor and count as
    // unknown_id in any run. A pose of the stranger's that got through would show above: the
    // real robot 2's writer holds id 2 at every receiver, so it would be an id conflict.)
  }
  const nlohmann::json s = dfcov::test::read_summary(out);
  no_agent_died(s);
  assert_true(s["processes"]["secure"].get<bool>());
  assert_int_equal(s["processes"]["world_link"]["wrong_partition"].get<long long>(), 0);
  assert_int_equal(s["processes"]["world_link"]["id_conflicts"].get<long long>(), 0);
  covers_alike(s, dfcov::test::read_summary(run("plain-clean", false, kWatchedRun)), "secure with stranger vs plain");
}

void a_robot_certificate_speaks_only_for_that_robot(void** /*state*/) {
  // Robot 1's identity: refused by access control as robot 2, as the launcher, as the world.
  Intruder refused = start_intruder("as-2", "agent-1", {"--pose-as", "2", "--partition", "dfcov.agent.2", "--mission",
                                                        "--clock"});
  // In its own partition it may write AgentPose, but not robot 2's: the receivers drop it.
  Intruder liar = start_intruder("lies", "agent-1", {"--read", "--pose-as", "2", "--partition", "dfcov.agent.1"});
  const std::string out = run("secure-robot1", true, kWatchedRun);
  const Fields r = stop_intruder(refused);
  const Fields l = stop_intruder(liar);
  assert_int_equal(r.at("participant"), 0);
  assert_true(r.at("pose_writer") < 0);
  assert_true(r.at("mission_writer") < 0);
  assert_true(r.at("clock_writer") < 0);
  assert_int_equal(r.at("written"), 0);
  assert_int_equal(l.at("participant"), 0);
  assert_int_equal(l.at("pose_writer"), 0);
  assert_true(l.at("written") > 0);
  assert_true(l.at("poses_read") > 0);  // a robot's identity may read the team
  long long dropped = 0;
  for (const auto& [id, end] : agent_ends(out)) {
    dropped += end.at("wrong_partition");
    assert_int_equal(end.at("id_conflicts"), 0);  // dropped before anyone took it for robot 2
  }
  const nlohmann::json s = dfcov::test::read_summary(out);
  dropped += s["processes"]["world_link"]["wrong_partition"].get<long long>();
  std::printf("wrong-partition drops counted by the 3 agents and the world: %lld (%lld poses written)\n", dropped,
              l.at("written"));
  assert_true(dropped > 0);
  no_agent_died(s);
}

// dfmonitor --plain for `seconds`, its output in a file; `secure`: as the launcher.
pid_t start_monitor(const std::string& out_path, bool secure, double seconds) {
  std::vector<std::string> args = {"dfmonitor", "--domain-id", std::to_string(domain_id()), "--plain",
                                   "--refresh-s", "0.2", "--duration-s", std::to_string(seconds)};
  if (secure) {
    args.push_back("--secure");
    args.push_back(pki_dir());
  } else {
    args.push_back("--config");
    args.push_back(DFCOV_LOOPBACK_CONFIG);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* f = std::freopen(out_path.c_str(), "w", stdout);
    if (f == nullptr || dup2(fileno(stdout), STDERR_FILENO) < 0) _exit(126);
    execv(DFCOV_DFMONITOR_PATH, argv.data());
    _exit(127);
  }
  return pid;
}

// The most robots any frame of a dfmonitor output showed ("dfmonitor domain D: N robots").
long most_robots_seen(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  long most = -1;
  while (std::getline(in, line)) {
    const auto colon = line.find(": ");
    if (line.rfind("dfmonitor domain ", 0) != 0 || colon == std::string::npos) continue;
    most = std::max(most, std::strtol(line.c_str() + colon + 2, nullptr, 10));
  }
  return most;
}

void dfmonitor_sees_a_secure_run_only_with_a_certificate(void** /*state*/) {
  const std::string secure_out = pki_dir() + "/monitor-secure.txt";
  const std::string plain_out = pki_dir() + "/monitor-plain.txt";
  const pid_t secure = start_monitor(secure_out, true, 60.0);
  const pid_t plain = start_monitor(plain_out, false, 60.0);
  (void)run("secure-monitored", true, kWatchedRun);
  for (const pid_t pid : {secure, plain}) {
    ::kill(pid, SIGTERM);
    int status = 0;
    (void)waitpid(pid, &status, 0);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  const long with_cert = most_robots_seen(secure_out);
  const long without = most_robots_seen(plain_out);
  std::printf("dfmonitor saw at most %ld robots with the launcher's certificate, %ld without\n", with_cert, without);
  assert_int_equal(with_cert, 3);
  assert_int_equal(without, 0);  // it ran (a frame was drawn) and saw nobody
}

void a_secure_run_covers_like_a_plain_run(void** /*state*/) {
  const std::string plain = run("plain", false);
  const std::string secure = run("secure", true);
  const nlohmann::json sp = dfcov::test::read_summary(plain);
  const nlohmann::json ss = dfcov::test::read_summary(secure);
  no_agent_died(ss);
  assert_false(sp["processes"]["secure"].get<bool>());
  assert_true(ss["processes"]["secure"].get<bool>());
  std::printf("wall: plain %.2f s, secure %.2f s\n", sp["wall_time_s"].get<double>(), ss["wall_time_s"].get<double>());
  covers_alike(ss, sp, "secure vs plain");
}

// The drive path too: every robot's drives emulated on its own vcan bus, which on a kernel
// without CAN means dfsim runs the whole team inside user-mode Linux, security and all (the PKI
// folder and the plugins are read through the guest's view of the host's files).
void a_secure_run_on_the_drive_path_covers_like_in_process(void** /*state*/) {
  const std::string in = dfcov::test::fresh_out_dir("secure-in");
  assert_int_equal(dfcov::test::run_dfsim(dfcov::test::repo_scenario_path(kScenario.c_str()), in, "in-process"), 0);
  const std::string drives = dfcov::test::fresh_out_dir("secure-drives");
  assert_int_equal(dfcov::test::run_dfsim(dfcov::test::repo_scenario_path(kScenario.c_str()), drives, "processes",
                                          {"--domain-id", std::to_string(domain_id()), "--secure", pki_dir()}),
                   0);
  const nlohmann::json si = dfcov::test::read_summary(in);
  const nlohmann::json sd = dfcov::test::read_summary(drives);
  no_agent_died(sd);
  assert_true(sd["processes"]["secure"].get<bool>());
  assert_string_equal(sd["processes"]["actuation"].get<std::string>().c_str(), "drives");
  std::printf("drive path, secure: real-time factor %.3f\n", sd["real_time_factor"].get<double>());
  covers_alike(sd, si, "secure drive path vs in-process");
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(the_pki_is_made),
      cmocka_unit_test(a_stranger_without_certificate_gets_nothing),
      cmocka_unit_test(a_robot_certificate_speaks_only_for_that_robot),
      cmocka_unit_test(dfmonitor_sees_a_secure_run_only_with_a_certificate),
      cmocka_unit_test(a_secure_run_covers_like_a_plain_run),
      cmocka_unit_test(a_secure_run_on_the_drive_path_covers_like_in_process),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
