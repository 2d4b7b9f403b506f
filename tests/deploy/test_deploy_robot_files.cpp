// deploy/robots/*.toml (docs/deployment.md): every example agent file for a real robot loads
// through the agent's own loader without an error, and is set up as the kit promises a robot
// is: drives on a CAN interface with the watchdog verified, its own timer on the synchronised
// wall clock with the clock checked, memory locked.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "dfcov/agent/agent_file.hpp"
#include "dfcov/agent/agent_settings.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

namespace agent = dfcov::agent;

std::vector<std::string> robot_files() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(DFCOV_DEPLOY_ROBOTS_DIR)) {
    if (entry.path().extension() == ".toml") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

void every_robot_file_loads_without_an_error(void** /*state*/) {
  const std::vector<std::string> files = robot_files();
  assert_true(files.size() >= 2);  // the differential and the mecanum example
  for (const std::string& file : files) {
    agent::AgentSettings s;
    const std::string errors = agent::load_agent_file(file, {}, s);
    if (!errors.empty()) std::printf("%s", errors.c_str());
    assert_string_equal(errors.c_str(), "");
  }
}

void every_robot_file_is_set_up_for_a_real_robot(void** /*state*/) {
  bool differential = false;
  bool mecanum = false;
  for (const std::string& file : robot_files()) {
    agent::AgentSettings s;
    assert_string_equal(agent::load_agent_file(file, {}, s).c_str(), "");
    std::printf("%s: agent %u, %s base, %zu drives on %s\n", file.c_str(), unsigned{s.agent_id},
                s.can.base == agent::BaseKindSetting::mecanum ? "mecanum" : "differential", static_cast<std::size_t>(s.can.nodes.size()),
                s.can.interface_name.data());
    assert_false(s.can.ideal());
    assert_true(s.can.watchdog == dfcov::drive::WatchdogPolicy::require_verified);
    assert_true(s.clock == agent::ClockKind::monotonic);
    assert_true(s.time.base == agent::TimeBase::wall);
    assert_true(s.time.check == agent::ClockCheck::require);
    assert_true(s.realtime.memory_lock == dfcov::runtime::MemoryLock::require);
    assert_true(s.comms.wait_for_neighbours > 0);
    differential = differential || s.can.base == agent::BaseKindSetting::differential;
    mecanum = mecanum || s.can.base == agent::BaseKindSetting::mecanum;
  }
  assert_true(differential && mecanum);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(every_robot_file_loads_without_an_error),
      cmocka_unit_test(every_robot_file_is_set_up_for_a_real_robot),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
