// Robots without the simulator (docs/deployment.md, docs/time-base.md): three real dfagents on
// the wall time base (monotonic clocks, ideal actuation, clock_check off: one host, one clock)
// and dflaunch, no dfsim. Checked, from a test-side participant that only listens:
//  - every robot runs dflaunch's mission (AgentStatus.mission_id), stamps its poses with the
//    wall clock, and deploys: each moves away from the bunched start, no pair ever closer than r;
//  - a restarted dflaunch issues a higher id and every robot takes it;
//  - one robot is run as systemd would run it (NOTIFY_SOCKET, WATCHDOG_USEC): READY=1 once set
//    up, WATCHDOG=1 from its loop, STOPPING=1 at SIGTERM;
//  - every robot ends cleanly on SIGTERM, having applied both missions.
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "dds_test_support.hpp"
#include "dfcov/common/time_base.hpp"
#include "dfcov/dds/dds_link.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::dds::DdsLink;
using dfcov::dds::LinkConfig;
using dfcov::dds::Topic;
using dfcov::dds::topic_mask;
using dfcov::test::ChildProcess;

constexpr double kCollisionRadius_m = 0.5;
struct Start {
  std::uint16_t id;
  double x_m;
  double y_m;
};
// Bunched near a corner of deployment_small's 40 m square, as its own agents start.
constexpr Start kStarts[] = {{1, 0.0, 0.0}, {2, 3.0, 0.0}, {3, 0.0, 3.0}};
constexpr std::size_t kRobots = sizeof(kStarts) / sizeof(kStarts[0]);

double wall_now_s() {
  const auto since_unix = std::chrono::system_clock::now().time_since_epoch();
  return std::chrono::duration<double>(since_unix).count() - static_cast<double>(dfcov::kEpochUnixS);
}

std::string temp_path(const std::string& name) {
  return "/tmp/dfcov_fleet_" + std::to_string(getpid()) + "_" + name;
}

std::string robot_file(const Start& s, std::uint32_t domain) {
  const std::string path = temp_path("robot_" + std::to_string(s.id) + ".toml");
  std::ofstream(path) << "agent_id = " << s.id << "\n"
                      << "[loop]\nclock = \"monotonic\"\nperiod_s = 0.05\ntime_base = \"wall\"\nclock_check = \"off\"\n"
                      << "[dds]\ndomain_id = " << domain << "\n"
                      << "[can]\ninterface = \"\"\n"
                      << "[robot]\ndynamics = \"single_integrator\"\nmax_speed_mps = 1.0\nmax_turn_radps = 1.0\n"
                      << "collision_radius_m = " << kCollisionRadius_m << "\ncomms_radius_m = 1.0\n"
                      << "start_x_m = " << s.x_m << "\nstart_y_m = " << s.y_m << "\nstart_theta_rad = 0.0\n"
                      << "[adf]\nkind = \"gaussian\"\namplitude = 3.0\nsigma_x_m = 3.0\nsigma_y_m = 3.0\n"
                      << "[comms]\nwait_for_neighbours = " << kRobots - 1 << "\n";
  return path;
}

// What the test hears of each robot.
struct Heard {
  dfcov_msg_AgentPose pose{};
  dfcov_msg_AgentStatus status{};
  bool has_pose = false;
  bool has_status = false;
};

class Listener {
 public:
  explicit Listener(std::uint32_t domain) : link_(std::make_unique<DdsLink>()) {
    LinkConfig config;
    config.agent_id = 100;
    config.domain_id = domain;
    config.subscribes = topic_mask(Topic::agent_pose, Topic::agent_status);
    assert_int_equal(static_cast<int>(link_->start(config)), static_cast<int>(dfcov::Status::ok));
  }
  ~Listener() { link_->stop(); }

  // Takes everything that arrived; keeps the closest pair of poses stamped within one period.
  void take() {
    dfcov_msg_AgentPose p{};
    while (link_->take(p)) {
      Heard& h = robots_[p.agent_id];
      h.pose = p;
      h.has_pose = true;
      worst_stamp_error_s_ = std::max(worst_stamp_error_s_, std::fabs(p.time_s - wall_now_s()));
      for (const auto& [id, other] : robots_) {
        if (id == p.agent_id || !other.has_pose || std::fabs(other.pose.time_s - p.time_s) > 0.05) continue;
        closest_m_ = std::min(closest_m_, std::hypot(other.pose.x_m - p.x_m, other.pose.y_m - p.y_m));
      }
    }
    dfcov_msg_AgentStatus s{};
    while (link_->take(s)) {
      robots_[s.agent_id].status = s;
      robots_[s.agent_id].has_status = true;
    }
  }
  // Listens until every robot runs `mission_id` (0: any one id, the same for all), or the wait ends.
  std::uint32_t wait_common_mission(std::uint32_t above, double wait_s) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
    while (std::chrono::steady_clock::now() < give_up) {
      take();
      std::uint32_t id = 0;
      std::size_t on_it = 0;
      for (const auto& [robot, h] : robots_) {
        if (!h.has_status || h.status.mission_id <= above) continue;
        if (id == 0) id = h.status.mission_id;
        on_it += h.status.mission_id == id ? 1 : 0;
      }
      if (on_it == kRobots) return id;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return 0;
  }
  void listen_for(double seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < until) {
      take();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  const std::map<std::uint16_t, Heard>& robots() const { return robots_; }
  double closest_m() const { return closest_m_; }
  double worst_stamp_error_s() const { return worst_stamp_error_s_; }

 private:
  std::unique_ptr<DdsLink> link_;
  std::map<std::uint16_t, Heard> robots_;
  double closest_m_ = 1e9;
  double worst_stamp_error_s_ = 0.0;
};

// systemd's end of the notification socket, drained by its own thread: a datagram socket's
// queue is short (net.unix.max_dgram_qlen, 10 by default), and the agent drops a ping that
// does not fit rather than wait.
class NotifySocket {
 public:
  NotifySocket() : path_(temp_path("notify.sock")) {
    unlink(path_.c_str());
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    path_.copy(address.sun_path, sizeof address.sun_path - 1);
    assert_int_equal(bind(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
    reader_ = std::thread([this] {
      while (!stop_.load()) {
        drain();
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    });
  }
  ~NotifySocket() {
    stop_.store(true);
    reader_.join();
    close(fd_);
    unlink(path_.c_str());
  }
  const std::string& path() const { return path_; }
  // Every datagram so far, in order.
  std::vector<std::string> messages() {
    drain();
    const std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
  }

 private:
  void drain() {
    const std::lock_guard<std::mutex> lock(mutex_);
    char buffer[512];
    for (ssize_t n; (n = recv(fd_, buffer, sizeof buffer, 0)) > 0;) messages_.emplace_back(buffer, static_cast<std::size_t>(n));
  }

  std::string path_;
  int fd_ = -1;
  std::mutex mutex_;
  std::vector<std::string> messages_;
  std::atomic<bool> stop_{false};
  std::thread reader_;
};

ChildProcess launch(std::uint32_t domain, const char* tag) {
  return ChildProcess({DFLAUNCH_PATH, "--scenario", std::string(DFCOV_PROCESS_SCENARIO_DIR) + "/deployment_small.toml",
                       "--domain-id", std::to_string(domain), "--listen-s", "1.0"},
                      temp_path(std::string("dflaunch_") + tag + ".log"));
}

void robots_deploy_from_the_launcher_alone(void** /*state*/) {
  const std::uint32_t domain = dfcov::test::private_domain_id();
  Listener listener(domain);
  NotifySocket notify;

  std::vector<ChildProcess> robots;
  for (std::size_t i = 0; i < kRobots; ++i) {
    if (i == 0) {
      setenv("NOTIFY_SOCKET", notify.path().c_str(), 1);
      setenv("WATCHDOG_USEC", "400000", 1);
    }
    robots.emplace_back(std::vector<std::string>{DFAGENT_PATH, "--config", robot_file(kStarts[i], domain)},
                        temp_path("robot_" + std::to_string(kStarts[i].id) + ".log"));
    unsetenv("NOTIFY_SOCKET");
    unsetenv("WATCHDOG_USEC");
    assert_true(robots.back().started());
  }
  ChildProcess first = launch(domain, "first");
  const std::uint32_t first_id = listener.wait_common_mission(0, 20.0);
  std::printf("every robot runs mission %u (the wall clock reads %.0f s)\n", first_id, wall_now_s());
  if (first_id == 0) fail_msg("not every robot took a mission; launcher said:\n%s", first.output().c_str());
  // Issue seconds on the robots' time base.
  assert_true(std::fabs(static_cast<double>(first_id) - wall_now_s()) < 30.0);

  listener.listen_for(4.0);  // the team spreads out
  for (const Start& s : kStarts) {
    const Heard& h = listener.robots().at(s.id);
    const double moved_m = std::hypot(h.pose.x_m - s.x_m, h.pose.y_m - s.y_m);
    std::printf("robot %u moved %.2f m, faults 0x%x, clock_error_us %u\n", s.id, moved_m, h.status.faults,
                h.status.clock_error_us);
    assert_true(moved_m > 0.3);
  }
  std::printf("closest pair %.3f m; worst stamp against this clock %.3f s\n", listener.closest_m(),
              listener.worst_stamp_error_s());
  assert_true(listener.closest_m() >= kCollisionRadius_m);
  assert_true(listener.worst_stamp_error_s() < 0.5);  // wall-clock stamps, delivered within 0.5 s

  // A launcher restart: a higher id, taken by every robot.
  first.signal(SIGTERM);
  assert_int_equal(first.wait(), 0);
  ChildProcess second = launch(domain, "second");
  const std::uint32_t second_id = listener.wait_common_mission(first_id, 20.0);
  std::printf("after the restart every robot runs mission %u\n", second_id);
  assert_true(second_id > first_id);
  second.signal(SIGTERM);
  assert_int_equal(second.wait(), 0);

  // The robot run as a service told the manager it was ready and fed its watchdog.
  for (ChildProcess& r : robots) r.signal(SIGTERM);
  for (ChildProcess& r : robots) {
    assert_int_equal(r.wait(), 0);
    if (r.output().find("missions_applied=2 ") == std::string::npos) fail_msg("%s", r.output().c_str());
  }
  const std::vector<std::string> said = notify.messages();
  assert_true(!said.empty());
  assert_string_equal(said.front().c_str(), "READY=1");
  const auto pings = static_cast<std::size_t>(std::count(said.begin(), said.end(), std::string("WATCHDOG=1")));
  std::printf("robot 1 sent %zu WATCHDOG=1 in its life\n", pings);
  assert_true(pings >= 20);  // 0.2 s apart (half of WATCHDOG_USEC) over at least 6 s
  assert_string_equal(said.back().c_str(), "STOPPING=1");
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_teardown(robots_deploy_from_the_launcher_alone, dfcov::test::kill_all_children),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
