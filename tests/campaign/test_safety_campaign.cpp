// The safety campaign in CI size (the full one: scripts/safety-campaign.sh, docs/safety-campaign.md):
// crowded random starts of mixed teams at full speed, with radio delay and loss, run in-process by
// dfsim. No pair may ever come within r, at any step.
#include <cmath>
#include <fstream>
#include <set>

#include "crowded_start.hpp"
#include "process_test_support.hpp"
#include "run_figures.hpp"
#include "dfcov_test.hpp"  // last

namespace {

using dfcov::campaign::CrowdedStart;
using dfcov::campaign::RunFigures;

constexpr std::uint64_t kCiSeed = 2026;  // not the recorded campaign's seed: other starts
constexpr int kCiStarts = 8;

// The generator is what the campaign's claims rest on: a start must be what the docs say it is,
// and (seed, index) must give it back exactly.
void starts_are_crowded_mixed_and_reproducible(void** /*state*/) {
  std::set<int> sizes;
  std::set<std::string> tasks;
  std::set<std::string> bodies;  // each start's file after its name: no two starts alike
  int with_mass = 0;
  int first_order_kinds_mixed = 0;
  for (int i = 0; i < 40; ++i) {
    const CrowdedStart s = dfcov::campaign::crowded_start(7, i);
    assert_string_equal(s.toml.c_str(), dfcov::campaign::crowded_start(7, i).toml.c_str());
    assert_true(s.toml != dfcov::campaign::crowded_start(8, i).toml);
    assert_true(s.agents >= 4 && s.agents <= 12);
    assert_int_equal(s.single_integrators + s.unicycles + s.with_mass, s.agents);
    // Crowded: nobody closer than 2r, and the generator grows the crowd 2r–3r at a time.
    assert_true(s.closest_start_m >= 2.0 * dfcov::campaign::kSafetyM);
    assert_true(s.closest_start_m <= 3.0 * dfcov::campaign::kSafetyM);
    assert_true(s.delay_s >= 0.0 && s.delay_s <= 0.25);
    assert_true(s.loss_probability >= 0.0 && s.loss_probability < 0.3);
    assert_true(s.toml.find("log_every_steps = 1\n") != std::string::npos);
    bodies.insert(s.toml.substr(s.toml.find("[world]")));
    sizes.insert(s.agents);
    tasks.insert(s.task);
    with_mass += s.with_mass > 0 ? 1 : 0;
    first_order_kinds_mixed += s.single_integrators > 0 && s.unicycles > 0 ? 1 : 0;
  }
  assert_int_equal(bodies.size(), 40);
  assert_true(sizes.size() >= 6);
  assert_int_equal(tasks.size(), 3);
  assert_true(with_mass >= 10 && with_mass <= 30);
  assert_true(first_order_kinds_mixed >= 30);
  // Full speed: the controller's limits (4.41 m/s first order; 0.539 m/s for a robot with mass at 1 m/s²).
  assert_true(std::fabs(dfcov::campaign::first_order_top_speed_mps() - 0.999 * 4.41) < 1e-9);
  assert_true(std::fabs(dfcov::campaign::with_mass_top_speed_mps(1.0) - 0.999 * 0.539185) < 1e-5);
}

void crowded_fast_lossy_starts_never_come_within_r(void** /*state*/) {
  const std::string dir = dfcov::test::fresh_out_dir("safety");
  assert_false(dir.empty());
  const double r = dfcov::campaign::kSafetyM;
  double closest_m = INFINITY;
  long guarded = 0;
  long lost = 0;
  int ran_with_mass = 0;
  for (int i = 0; i < kCiStarts; ++i) {
    const CrowdedStart s = dfcov::campaign::crowded_start(kCiSeed, i);
    const std::string scenario = dir + "/" + s.name + ".toml";
    const std::string out = dir + "/" + s.name;
    std::ofstream(scenario) << s.toml;
    assert_int_equal(dfcov::test::run_dfsim(scenario, out, "in-process"), 0);
    const RunFigures f = dfcov::campaign::read_run_figures(out);
    if (!f.error.empty()) fail_msg("%s", f.error.c_str());
    std::printf("start %d: %2d agents (%d si, %d uni, %d with mass), %-9s delay %.3f s, loss %.3f: closest pair "
                "%.4f m at %.2f s, guarded ticks %ld of %ld, messages lost %ld of %ld\n",
                i, s.agents, s.single_integrators, s.unicycles, s.with_mass, s.task.c_str(), s.delay_s,
                s.loss_probability, f.min_pair_m, f.min_pair_t_s, f.ticks_guarded, f.ticks, f.messages_lost,
                f.messages_sent);
    assert_int_equal(f.rows, f.steps + 1);  // every step is in metrics.csv
    assert_int_equal(f.agents, s.agents);
    assert_true(std::fabs(f.min_pair_m - f.summary_min_pair_m) < 1e-6);
    if (!(f.min_pair_m > r)) fail_msg("start %d of seed %llu: pair at %.4f m <= r at t = %.2f s (%s)", i,
                                      static_cast<unsigned long long>(kCiSeed), f.min_pair_m, f.min_pair_t_s, out.c_str());
    // Between steps too, on the chords of the motion (a guard that held only at the step instants
    // would fail here).
    if (!(f.chord_min_pair_m > r)) fail_msg("start %d: pair at %.4f m <= r between steps", i, f.chord_min_pair_m);
    assert_true(f.chord_min_pair_m <= f.min_pair_m + 1e-6);
    assert_int_equal(f.max_collisions, 0);
    assert_int_equal(f.controller_errors, 0);
    closest_m = std::fmin(closest_m, f.min_pair_m);
    guarded += f.ticks_guarded;
    lost += f.messages_lost;
    ran_with_mass += s.with_mass > 0 ? 1 : 0;
  }
  std::printf("%d starts of seed %llu: closest pair %.4f m (r = %.2f m)\n", kCiStarts,
              static_cast<unsigned long long>(kCiSeed), closest_m, r);
  // The campaign is not vacuous: the guard had to act, the radio lost messages, robots with mass took part.
  assert_true(guarded > 0);
  assert_true(lost > 0);
  assert_true(ran_with_mass > 0);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(starts_are_crowded_mixed_and_reproducible),
      cmocka_unit_test(crowded_fast_lossy_starts_never_come_within_r),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
