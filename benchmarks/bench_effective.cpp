// Effective-coverage tick (docs/benchmarks.md, "Effective-coverage tick"):
//   BM_EffectiveTick/neighbours:4   one Gaussian single integrator (A = 3, σ = 3 m, window ±4σ) on
//                                   a 200 × 200-cell map (100 m at 0.5 m), effective task C* = 1.
// Each iteration is what the agent does in one period: receive the four neighbours' pose samples
// and one tile, then tick (advance its estimate, credit its own pose, switching policy,
// coverage term, guard, descent check). The agent walks a slow circle, so its window keeps
// meeting cells it has not yet covered; the clock advances by one period per iteration.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "dfcov/controller/agent_controller.hpp"

namespace {

namespace ctrl = dfcov::ctrl;
using dfcov::Pose;
using dfcov::Span;

constexpr double kPeriod_s = 0.05;
constexpr int kNeighbours = 4;

ctrl::AgentConfig gaussian_agent(std::uint16_t id) {
  ctrl::AgentConfig c;
  c.id = id;
  c.adf.kind = ctrl::AdfKind::gaussian;
  c.adf.amplitude = 3.0;
  c.adf.sigma_x_m = c.adf.sigma_y_m = 3.0;
  c.limits = {2.0, 2.0};
  c.period_s = kPeriod_s;
  return c;
}

void BM_EffectiveTick(benchmark::State& state) {
  const dfcov::GridSpec grid{0.0, 0.0, 0.5, 200, 200};
  auto agent = std::make_unique<ctrl::AgentController>();     // large: made at setup
  auto neighbour = std::make_unique<ctrl::AgentController>();  // makes the tile it sends
  ctrl::Mission mission;
  mission.task.kind = ctrl::TaskKind::effective;
  mission.task.required_coverage = 1.0;
  if (!dfcov::is_ok(agent->configure(gaussian_agent(1), grid)) || !dfcov::is_ok(agent->set_mission(mission)) ||
      !dfcov::is_ok(neighbour->configure(gaussian_agent(2), grid)) ||
      !dfcov::is_ok(neighbour->set_mission(mission))) {
    state.SkipWithError("configuration refused");
    return;
  }
  // Four neighbours around the agent, 3–6 m away: every window overlaps the agent's.
  ctrl::NeighbourState neighbours[kNeighbours];
  for (int k = 0; k < kNeighbours; ++k) {
    const double angle = 0.5 * dfcov::kPi * k + 0.3;
    neighbours[k].id = static_cast<std::uint16_t>(10 + k);
    neighbours[k].adf.params = gaussian_agent(0).adf;
    neighbours[k].adf.pose = Pose{50.0 + (3.0 + k) * std::cos(angle), 50.0 + (3.0 + k) * std::sin(angle), 0.0};
  }
  ctrl::CoverageTile tile;
  ctrl::TickReport report;
  double t_s = 0.0;
  std::int64_t ticks = 0;
  for (auto _ : state) {
    t_s += kPeriod_s;
    const double phase = 0.02 * static_cast<double>(ticks);
    const Pose pose{50.0 + 8.0 * std::cos(phase), 50.0 + 8.0 * std::sin(phase), phase};
    for (ctrl::NeighbourState& n : neighbours) {
      (void)agent->receive_sample(ctrl::CoverageSample{n.id, t_s - kPeriod_s, kPeriod_s, n.adf});
    }
    (void)neighbour->next_tile(tile);
    tile.time_s = 0.0;  // the neighbour's clock does not run here; an old tile merges all the same
    benchmark::DoNotOptimize(agent->receive_tile(tile));
    benchmark::DoNotOptimize(agent->tick({t_s, pose, Span<const ctrl::NeighbourState>(neighbours, kNeighbours)}, report));
    benchmark::ClobberMemory();
    ++ticks;
  }
  state.counters["cells"] = 2304;  // 48 × 48 cells of a ±4σ window at 0.5 m
  state.counters["ticks_per_s"] = benchmark::Counter(static_cast<double>(ticks), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EffectiveTick)->ArgName("neighbours")->Arg(kNeighbours)->Unit(benchmark::kMicrosecond);

}  // namespace
