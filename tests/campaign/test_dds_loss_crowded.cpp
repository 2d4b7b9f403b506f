// Crowded starts of the safety campaign in process mode under 20 % DDS loss (docs/safety-campaign.md).
// In-process, the controllers see every neighbour's pose of the same instant (the radio's delay
// and loss reach only coverage samples, claims and tiles), so the in-process campaign cannot put
// an old or lost neighbour pose in front of the safety guard. Over DDS it does: AgentPose is best
// effort, so a lost pose leaves the guard working from an older one (its age widens the guard,
// docs/framework.md §9.1). Two first-order crowded starts (ideal actuation refuses robots with
// mass), 10 s each, every step logged: nobody dies and no pair comes within r.
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "crowded_start.hpp"
#include "process_test_support.hpp"
#include "run_figures.hpp"
#include "dfcov_test.hpp"  // last

namespace {

constexpr std::uint64_t kSeed = 2027;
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
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(crowded_starts_over_lossy_dds_never_come_within_r),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
