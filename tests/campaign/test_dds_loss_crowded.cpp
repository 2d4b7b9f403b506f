// Crowded starts of the safety campaign in process mode under 20 % DDS loss (docs/safety-campaign.md).
// In-process, the controllers see every neighbour's pose of the same instant (the radio's delay
// and loss reach only coverage samples, claims and tiles), so the in-process campaign cannot put
// an old or lost neighbour pose in front of the safety guard. Over DDS it does: AgentPose is best
// effort, so a lost pose leaves the guard working from an older one (its age widens the guard,
// docs/framework.md §9.1). Two first-order crowded starts (ideal actuation refuses robots with
// mass), 10 s each, every step logged: nobody dies and no pair comes within r. Every agent
// waits until it has heard all the others (comms.wait_for_neighbours, docs/agent.md): without
// that, two robots whose DDS participants had not yet discovered each other drove through each
// other (docs/safety-campaign.md), so each agent's log must end knowing the whole team.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "crowded_start.hpp"
#include "process_test_support.hpp"
#include "run_figures.hpp"
#include "dfcov_test.hpp"  // last

namespace {

constexpr std::uint64_t kSeed = 2027;

// The value of `key=` in the `dfagent N end:` line of an agent's log; -1 when absent.
long end_line_value(const std::string& log_path, const std::string& key) {
  std::ifstream in(log_path);
  std::string line;
  long value = -1;
  while (std::getline(in, line)) {
    if (line.find(" end: ") == std::string::npos) continue;
    const std::size_t at = line.find(" " + key + "=");
    if (at != std::string::npos) value = std::strtol(line.c_str() + at + key.size() + 2, nullptr, 10);
  }
  return value;
}

// How many agents' logs say they knew every other agent of the team at the end.
int agents_knowing_the_team(const std::string& out, int agents) {
  int knowing = 0;
  for (const auto& entry : std::filesystem::directory_iterator(out + "/agents")) {
    if (entry.path().extension() != ".log") continue;
    const std::string path = entry.path().string();
    const long known = end_line_value(path, "neighbours_known");
    const long waited_for = end_line_value(path, "wait_for_neighbours");
    if (known == agents - 1 && waited_for == agents - 1) {
      ++knowing;
    } else {
      std::printf("%s: neighbours_known %ld, wait_for_neighbours %ld (team of %d)\n", path.c_str(), known, waited_for,
                  agents);
    }
  }
  return knowing;
}
constexpr int kStarts = 2;

void crowded_starts_over_lossy_dds_never_come_within_r(void** /*state*/) {
  const std::string uri = std::string("file://") + DFCOV_CAMPAIGN_DIR + "/cyclonedds-lossy-fast-repair.xml";
  assert_int_equal(setenv("CYCLONEDDS_URI", uri.c_str(), 1), 0);
  const std::string dir = dfcov::test::fresh_out_dir("safety-dds");
  assert_false(dir.empty());
  for (int i = 0; i < kStarts; ++i) {
    const dfcov::campaign::CrowdedStart s = dfcov::campaign::crowded_start(kSeed, i, dfcov::campaign::Team::first_order);
    assert_int_equal(s.with_mass, 0);
    const std::string scenario = dir + "/" + s.name + ".toml";
    const std::string out = dir + "/" + s.name;
    std::ofstream(scenario) << s.toml;
    assert_int_equal(dfcov::test::run_dfsim(scenario, out, "processes",
                                            {"--actuation", "ideal", "--set", "time.duration_s=10.0"}),
                     0);
    const dfcov::campaign::RunFigures f = dfcov::campaign::read_run_figures(out);
    if (!f.error.empty()) fail_msg("%s", f.error.c_str());
    std::printf("start %d: %2d agents (%d si, %d uni), %-9s: closest pair %.4f m at %.2f s (closest start %.3f m)\n", i,
                s.agents, s.single_integrators, s.unicycles, s.task.c_str(), f.min_pair_m, f.min_pair_t_s,
                s.closest_start_m);
    assert_int_equal(f.rows, f.steps + 1);
    assert_int_equal(f.steps, 200);
    assert_int_equal(f.dead_agents, 0);
    if (!(f.min_pair_m > dfcov::campaign::kSafetyM)) {
      fail_msg("start %d of seed %llu (first-order): pair at %.4f m <= r at t = %.2f s (%s)", i,
               static_cast<unsigned long long>(kSeed), f.min_pair_m, f.min_pair_t_s, out.c_str());
    }
    assert_int_equal(f.max_collisions, 0);
    assert_int_equal(f.controller_errors, 0);
    assert_int_equal(agents_knowing_the_team(out, s.agents), s.agents);
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(crowded_starts_over_lossy_dds_never_come_within_r),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
