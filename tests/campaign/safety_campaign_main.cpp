// safety_campaign: the generator and the table of scripts/safety-campaign.sh (docs/safety-campaign.md).
//   safety_campaign generate SEED N DIR [first-order]   writes DIR/start_000.toml … start_<N-1>.toml
//   safety_campaign report SEED N DIR [first-order]     reads the runs DIR/start_000/ … and prints
//       one row per start and the distribution of the closest pairs; exit 1 if any pair came
//       within r or a run is missing. first-order: teams without robots with mass (process mode
//       with ideal actuation refuses those).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "crowded_start.hpp"
#include "run_figures.hpp"

namespace {

using dfcov::campaign::CrowdedStart;
using dfcov::campaign::RunFigures;

std::string start_stem(const std::string& dir, int index) {
  char stem[32];
  std::snprintf(stem, sizeof stem, "/start_%03d", index);
  return dir + stem;
}

int generate(std::uint64_t seed, int count, const std::string& dir, dfcov::campaign::Team team) {
  for (int i = 0; i < count; ++i) {
    const CrowdedStart start = dfcov::campaign::crowded_start(seed, i, team);
    const std::string path = start_stem(dir, i) + ".toml";
    std::ofstream out(path);
    out << start.toml;
    if (!out) {
      std::fprintf(stderr, "safety_campaign: cannot write %s\n", path.c_str());
      return 1;
    }
  }
  return 0;
}

double quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const double at = q * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(at));
  const std::size_t hi = std::min(values.size() - 1, lo + 1);
  return values[lo] + (at - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

int report(std::uint64_t seed, int count, const std::string& dir, dfcov::campaign::Team team) {
  const double r = dfcov::campaign::kSafetyM;
  std::printf("%5s %3s %3s %3s %4s %-9s %7s %5s %8s %9s %7s %8s %8s %6s %s\n", "start", "n", "si", "uni", "mass",
              "task", "delay_s", "loss", "start_m", "closest_m", "at_s", "chord_m", "guarded%", "lost%", "verdict");
  std::vector<double> closest;
  double chord_m = INFINITY;
  int violations = 0;
  int missing = 0;
  int worst = -1;
  double worst_m = INFINITY;
  for (int i = 0; i < count; ++i) {
    const CrowdedStart start = dfcov::campaign::crowded_start(seed, i, team);
    const RunFigures f = dfcov::campaign::read_run_figures(start_stem(dir, i));
    if (!f.error.empty()) {
      std::printf("%5d %s\n", i, f.error.c_str());
      ++missing;
      continue;
    }
    const bool every_step = f.rows == f.steps + 1;
    const bool safe = f.min_pair_m > r && f.chord_min_pair_m > r && f.max_collisions == 0 && f.controller_errors == 0 && f.dead_agents == 0;
    if (!safe) ++violations;
    if (!every_step) ++missing;
    closest.push_back(f.min_pair_m);
    chord_m = std::fmin(chord_m, f.chord_min_pair_m);
    if (f.min_pair_m < worst_m) {
      worst_m = f.min_pair_m;
      worst = i;
    }
    const double guarded = f.ticks > 0 ? 100.0 * static_cast<double>(f.ticks_guarded) / static_cast<double>(f.ticks) : 0.0;
    const double lost =
        f.messages_sent > 0 ? 100.0 * static_cast<double>(f.messages_lost) / static_cast<double>(f.messages_sent) : 0.0;
    std::printf("%5d %3d %3d %3d %4d %-9s %7.3f %5.3f %8.3f %9.4f %7.2f %8.4f %8.2f %6.2f %s\n", i, start.agents,
                start.single_integrators, start.unicycles, start.with_mass, start.task.c_str(), start.delay_s,
                start.loss_probability, start.closest_start_m, f.min_pair_m, f.min_pair_t_s, f.chord_min_pair_m, guarded,
                lost,
                !every_step ? "NOT EVERY STEP" : safe ? "ok" : "VIOLATION");
  }
  if (!closest.empty()) {
    std::printf("\nseed %llu, %zu starts: closest pair min %.4f m (start %d), 5%% %.4f, median %.4f, 95%% %.4f, max %.4f "
                "(r = %.2f m); between steps (chords) %.4f m\n",
                static_cast<unsigned long long>(seed), closest.size(), worst_m, worst, quantile(closest, 0.05),
                quantile(closest, 0.5), quantile(closest, 0.95), quantile(closest, 1.0), r, chord_m);
  }
  std::printf("%d violations, %d runs missing or not logged every step\n", violations, missing);
  return violations == 0 && missing == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const bool first_order = argc == 6 && std::string(argv[5]) == "first-order";
  if ((argc != 5 && !first_order) || (std::string(argv[1]) != "generate" && std::string(argv[1]) != "report")) {
    std::fprintf(stderr, "usage: safety_campaign generate|report SEED N DIR [first-order]\n");
    return 2;
  }
  char* end = nullptr;
  const unsigned long long seed = std::strtoull(argv[2], &end, 10);
  if (*end != '\0') {
    std::fprintf(stderr, "safety_campaign: SEED must be a whole number, got '%s'\n", argv[2]);
    return 2;
  }
  const long count = std::strtol(argv[3], &end, 10);
  if (*end != '\0' || count < 1 || count > 100000) {
    std::fprintf(stderr, "safety_campaign: N must be 1…100000, got '%s'\n", argv[3]);
    return 2;
  }
  const std::string dir = argv[4];
  const dfcov::campaign::Team team = first_order ? dfcov::campaign::Team::first_order : dfcov::campaign::Team::mixed;
  return std::string(argv[1]) == "generate" ? generate(seed, static_cast<int>(count), dir, team)
                                            : report(seed, static_cast<int>(count), dir, team);
}
