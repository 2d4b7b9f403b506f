// AgentController with time-varying tasks (docs/framework.md §7–§8): a lone agent whose
// surroundings are covered switches to a waypoint (the closest uncovered cell), is driven
// towards it and claims it; a neighbour's claim sends it elsewhere; a fully covered map makes it
// idle; another agent within R keeps it in its mode (rule 1); samples with its own id, before
// the mission, duplicated or late change nothing; a persistent estimate decays between ticks;
// a mission with another C* starts the estimate anew.
//
// Surroundings are covered by a neighbour that "sat there": its pose sample held for a long
// time, credited in one piece by the estimate. Waypoints are checked against a brute-force scan
// of the controller's own d* (TaskField::desired), exactly. Decay: one factor e^{δΔt}, 1e-12.
#include <array>
#include <cmath>

#include "dfcov/common/grid.hpp"
#include "dfcov/controller/agent_controller.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::GridSpec;
using dfcov::Pose;
using dfcov::Span;
using dfcov::Status;
using dfcov::Vec2;
using dfcov::ctrl::AdfKind;
using dfcov::ctrl::AgentConfig;
using dfcov::ctrl::AgentController;
using dfcov::ctrl::CoverageSample;
using dfcov::ctrl::DynamicsKind;
using dfcov::ctrl::Mission;
using dfcov::ctrl::Mode;
using dfcov::ctrl::NeighbourState;
using dfcov::ctrl::SampleOutcome;
using dfcov::ctrl::TaskKind;
using dfcov::ctrl::TickInput;
using dfcov::ctrl::TickReport;
using dfcov::ctrl::WaypointClaim;
using dfcov::ctrl::kMaxMapCells;

// Large: static storage.
AgentController g_agent;
std::array<double, kMaxMapCells> g_before;

constexpr std::uint16_t kOwnId = 1;
constexpr std::uint16_t kSitterId = 9;
constexpr double kRequired = 1.0;

// 40 m × 40 m at 0.5 m.
GridSpec grid() { return GridSpec{0.0, 0.0, 0.5, 80, 80}; }

AgentConfig agent_config() {
  AgentConfig c;
  c.id = kOwnId;
  c.adf.kind = AdfKind::gaussian;
  c.adf.amplitude = 3.0;
  c.adf.sigma_x_m = c.adf.sigma_y_m = 1.0;  // window ±4 m
  c.dynamics = DynamicsKind::single_integrator;
  c.limits = dfcov::ctrl::Limits{1.0, 1.0};
  c.radii = dfcov::ctrl::CollisionRadii{0.5, 1.0};
  c.period_s = 0.05;
  return c;
}

Mission effective_mission(double required = kRequired) {
  Mission m;
  m.task.kind = TaskKind::effective;
  m.task.required_coverage = required;
  return m;
}

Mission persistent_mission(double decay, double required = kRequired) {
  Mission m;
  m.task.kind = TaskKind::persistent;
  m.task.required_coverage = required;
  m.task.decay_rate_per_s = decay;
  return m;
}

CoverageSample sitter_sample(double t, double hold_s, const Vec2& where, double sigma_m) {
  CoverageSample s;
  s.source_id = kSitterId;
  s.time_s = t;
  s.hold_s = hold_s;
  s.adf.params.kind = AdfKind::gaussian;
  s.adf.params.amplitude = 3.0;
  s.adf.params.sigma_x_m = s.adf.params.sigma_y_m = sigma_m;
  s.adf.pose = Pose{where.x(), where.y(), 0.0};
  return s;
}

Status tick_at(double t, const Pose& pose, TickReport& report, Span<const NeighbourState> neighbours = {}) {
  TickInput in;
  in.time_s = t;
  in.pose = pose;
  in.neighbours = neighbours;
  return g_agent.tick(in, report);
}

// A neighbour (A = 3, σ = sigma_m) sat at `where` for `seconds`: with σ = 3 and 1000 s every
// cell within ≈ 12 m is covered (3000·e^{−r²/18} ≥ 0.98). The agent ticks at `pose` at 0 and at
// `seconds`; the neighbour's two samples arrive after those ticks. Returns the end time.
double neighbour_sat_there(const Pose& pose, const Vec2& where, double seconds, double sigma_m,
                           Span<const NeighbourState> neighbours = {}) {
  TickReport report;
  assert_status(tick_at(0.0, pose, report, neighbours), Status::ok);
  assert_true(g_agent.receive_sample(sitter_sample(0.0, seconds, where, sigma_m)) == SampleOutcome::first);
  assert_status(tick_at(seconds, pose, report, neighbours), Status::ok);
  assert_true(g_agent.receive_sample(sitter_sample(seconds, seconds, where, sigma_m)) ==
              SampleOutcome::integrated);
  return seconds;
}

double threshold() { return g_agent.config().switching.uncovered_share * kRequired; }

bool uncovered_at(std::int32_t col, std::int32_t row) {
  const GridSpec& g = g_agent.task().grid();
  return g_agent.task().desired(g.index(col, row), g.cell_centre(col, row)) > threshold();
}

// Squared distance from `from` to the closest uncovered cell outside every claimed ball.
double closest_candidate2(const Vec2& from, Span<const Vec2> claimed, double exclusion_m) {
  const GridSpec& g = g_agent.task().grid();
  double best = -1.0;
  for (std::int32_t row = 0; row < g.rows; ++row) {
    for (std::int32_t col = 0; col < g.cols; ++col) {
      if (!uncovered_at(col, row)) continue;
      const Vec2 q = g.cell_centre(col, row);
      bool taken = false;
      for (const Vec2& c : claimed) taken = taken || (q - c).norm() < exclusion_m;
      if (taken) continue;
      const double d2 = (q - from).squaredNorm();
      if (best < 0.0 || d2 < best) best = d2;
    }
  }
  return best;
}

bool is_stop(const dfcov::ctrl::Command& c) {
  return c.velocity_mps.isZero(0.0) && c.forward_mps == 0.0 && c.turn_radps == 0.0;
}

void setup(const Mission& mission) {
  assert_status(g_agent.configure(agent_config(), grid()), Status::ok);
  assert_status(g_agent.set_mission(mission), Status::ok);
}

void covered_surroundings_send_the_agent_to_a_waypoint(void** /*state*/) {
  setup(effective_mission());
  const Pose pose{10.0, 10.0, 0.0};
  const double t = neighbour_sat_there(pose, pose.position(), 1000.0, 3.0);
  TickReport report;
  assert_status(tick_at(t + 0.05, pose, report), Status::ok);
  assert_true(report.mode == Mode::waypoint);
  assert_true(g_agent.mode() == Mode::waypoint);

  const WaypointClaim claim = g_agent.own_claim();
  assert_true(claim.active);
  assert_int_equal(claim.source_id, kOwnId);
  assert_close(claim.time_s, t + 0.05, 0.0, 0.0);
  const Vec2 w(claim.x_m, claim.y_m);
  // The closest uncovered cell: about 12 m away, as close as any candidate.
  const GridSpec& g = grid();
  const auto col = static_cast<std::int32_t>(w.x() / g.cell_m);
  const auto row = static_cast<std::int32_t>(w.y() / g.cell_m);
  assert_true(w == g.cell_centre(col, row));
  assert_true(uncovered_at(col, row));
  assert_true((w - pose.position()).squaredNorm() == closest_candidate2(pose.position(), {}, 0.0));
  assert_true((w - pose.position()).norm() > 10.0 && (w - pose.position()).norm() < 14.0);

  // The command heads straight for it (single integrator: v ∥ w − q), at the speed limit.
  const Vec2 to_w = (w - pose.position()).normalized();
  const Vec2 v = report.command.velocity_mps;
  assert_true(v.dot(to_w) > 0.0);
  assert_close(v.x() * to_w.y() - v.y() * to_w.x(), 0.0, 1e-12, 0.0);
  assert_close(v.norm(), agent_config().limits.max_speed_mps, 0.0, 1e-12);

  // Next tick, a little closer: still the same waypoint (the hysteresis holds it).
  const Pose closer{pose.x_m + 0.05 * v.x(), pose.y_m + 0.05 * v.y(), 0.0};
  assert_status(tick_at(t + 0.1, closer, report), Status::ok);
  assert_true(report.mode == Mode::waypoint);
  assert_true(g_agent.own_claim().x_m == w.x() && g_agent.own_claim().y_m == w.y());
}

void a_neighbours_claim_sends_the_agent_elsewhere(void** /*state*/) {
  // First without a claim, to learn the closest point.
  setup(effective_mission());
  const Pose pose{10.0, 10.0, 0.0};
  double t = neighbour_sat_there(pose, pose.position(), 1000.0, 3.0);
  TickReport report;
  assert_status(tick_at(t + 0.05, pose, report), Status::ok);
  assert_true(report.mode == Mode::waypoint);
  const Vec2 closest(g_agent.own_claim().x_m, g_agent.own_claim().y_m);

  // Again, with a neighbour holding a waypoint next to that point.
  setup(effective_mission());
  t = neighbour_sat_there(pose, pose.position(), 1000.0, 3.0);
  const Vec2 claimed = closest + Vec2(0.3, -0.2);
  assert_status(g_agent.receive_claim(WaypointClaim{7, t, claimed.x(), claimed.y(), true}), Status::ok);
  assert_status(tick_at(t + 0.05, pose, report), Status::ok);
  assert_true(report.mode == Mode::waypoint);
  const Vec2 w(g_agent.own_claim().x_m, g_agent.own_claim().y_m);
  const double exclusion = agent_config().switching.claim_exclusion_m;
  assert_true((w - claimed).norm() >= exclusion);
  const Vec2 claims[] = {claimed};
  assert_true((w - pose.position()).squaredNorm() ==
              closest_candidate2(pose.position(), Span<const Vec2>(claims), exclusion));
  assert_true(report.command.velocity_mps.dot(w - pose.position()) > 0.0);

  // Its own id is not a neighbour's claim.
  assert_status(g_agent.receive_claim(WaypointClaim{kOwnId, t, 1.0, 1.0, true}), Status::invalid_argument);
}

void a_covered_map_makes_the_agent_idle(void** /*state*/) {
  setup(effective_mission());
  const Pose pose{10.0, 10.0, 0.0};
  // σ = 30 m (window ±120 m) for 2000 s: 6000·e^{−r²/1800} ≥ 1 out to ≈ 125 m, the whole map.
  const double t = neighbour_sat_there(pose, Vec2(20.0, 20.0), 2000.0, 30.0);
  const GridSpec& g = grid();
  for (std::int32_t row = 0; row < g.rows; ++row) {
    for (std::int32_t col = 0; col < g.cols; ++col) assert_false(uncovered_at(col, row));
  }
  TickReport report;
  assert_status(tick_at(t + 0.05, pose, report), Status::ok);
  assert_true(report.mode == Mode::idle);
  assert_true(is_stop(report.command));
  assert_false(g_agent.own_claim().active);
  // And it stays idle while nothing changes, rechecks included.
  for (int k = 2; k < 200; k += 10) {
    assert_status(tick_at(t + 0.05 * k, pose, report), Status::ok);
    assert_true(report.mode == Mode::idle);
    assert_true(is_stop(report.command));
  }
}

void another_agent_within_r_prevents_the_switch(void** /*state*/) {
  setup(effective_mission());
  const Pose pose{10.0, 10.0, 0.0};
  NeighbourState close;
  close.id = 5;
  close.adf.params = agent_config().adf;
  close.adf.pose = Pose{10.6, 10.0, 0.0};  // 0.6 m < R = 1 m
  const NeighbourState list[] = {close};
  const double t = neighbour_sat_there(pose, pose.position(), 1000.0, 3.0, Span<const NeighbourState>(list));
  TickReport report;
  assert_status(tick_at(t + 0.05, pose, report, Span<const NeighbourState>(list)), Status::ok);
  assert_int_equal(report.neighbours_in_range, 1);
  assert_true(report.mode == Mode::coverage);
  assert_false(g_agent.own_claim().active);
  // Once alone, it switches.
  assert_status(tick_at(t + 0.1, pose, report), Status::ok);
  assert_true(report.mode == Mode::waypoint);
}

void bad_samples_are_rejected_and_repeats_change_nothing(void** /*state*/) {
  // Before any mission.
  assert_status(g_agent.configure(agent_config(), grid()), Status::ok);
  assert_true(g_agent.receive_sample(sitter_sample(0.0, 1.0, Vec2(5.0, 5.0), 1.0)) == SampleOutcome::rejected);
  // A non-time-varying mission has no estimate.
  Mission uniform;
  uniform.task.kind = TaskKind::uniform;
  assert_status(g_agent.set_mission(uniform), Status::ok);
  assert_true(g_agent.receive_sample(sitter_sample(0.0, 1.0, Vec2(5.0, 5.0), 1.0)) == SampleOutcome::rejected);

  assert_status(g_agent.set_mission(effective_mission()), Status::ok);
  TickReport report;
  const Pose pose{30.0, 30.0, 0.0};
  assert_status(tick_at(0.0, pose, report), Status::ok);
  // Its own id.
  CoverageSample own = sitter_sample(0.0, 1.0, Vec2(5.0, 5.0), 1.0);
  own.source_id = kOwnId;
  assert_true(g_agent.receive_sample(own) == SampleOutcome::rejected);

  assert_true(g_agent.receive_sample(sitter_sample(0.0, 0.5, Vec2(5.0, 5.0), 1.0)) == SampleOutcome::first);
  assert_status(tick_at(1.0, pose, report), Status::ok);
  assert_true(g_agent.receive_sample(sitter_sample(0.5, 0.5, Vec2(5.5, 5.0), 1.0)) == SampleOutcome::integrated);
  assert_true(g_agent.receive_sample(sitter_sample(1.0, 0.5, Vec2(6.0, 5.0), 1.0)) == SampleOutcome::integrated);
  const std::size_t n = grid().cell_count();
  for (std::size_t i = 0; i < n; ++i) g_before[i] = g_agent.estimate().value(i);
  assert_true(g_before[grid().index(11, 10)] > 0.0);  // (5.75, 5.25): covered by the sitter

  // A duplicate and a late one: stale, and the estimate is bit for bit the same.
  assert_true(g_agent.receive_sample(sitter_sample(1.0, 0.5, Vec2(6.0, 5.0), 1.0)) == SampleOutcome::stale);
  assert_true(g_agent.receive_sample(sitter_sample(0.5, 0.5, Vec2(5.5, 5.0), 1.0)) == SampleOutcome::stale);
  assert_true(g_agent.receive_sample(sitter_sample(0.25, 0.5, Vec2(9.0, 9.0), 1.0)) == SampleOutcome::stale);
  // One from the future (after the estimate's time): rejected.
  assert_true(g_agent.receive_sample(sitter_sample(1.5, 0.5, Vec2(9.0, 9.0), 1.0)) == SampleOutcome::rejected);
  // Its own id, even with a fresh time.
  own.time_s = 1.0;
  assert_true(g_agent.receive_sample(own) == SampleOutcome::rejected);
  for (std::size_t i = 0; i < n; ++i) {
    if (g_agent.estimate().value(i) != g_before[i]) {
      print_error("cell %zu changed: %.17g -> %.17g\n", i, g_before[i], g_agent.estimate().value(i));
      fail();
    }
  }
}

// A neighbour's tile marks cells occupied: exactly those cells get weight 0 (bit k of word k/64
// is the k-th cell of the tile, row-major from its lower-left corner), every other stays 1, and
// the same tile from the agent's own id changes nothing.
void a_tiles_occupied_cells_get_weight_zero(void** /*state*/) {
  setup(effective_mission());
  TickReport report;
  assert_status(tick_at(1.0, Pose{30.0, 30.0, 0.0}, report), Status::ok);
  dfcov::ctrl::CoverageTile tile;
  tile.source_id = kSitterId;
  tile.time_s = 0.5;
  tile.tile_col = 1;
  tile.tile_row = 2;
  tile.coverage_per_count = 1e-3;
  // Cells 0, 63 (word 0), 64 (word 1) and 255 (word 3): tile corners and a word boundary.
  tile.occupied[0] = (std::uint64_t{1} << 63) | 1u;
  tile.occupied[1] = 1u;
  tile.occupied[3] = std::uint64_t{1} << 63;
  const std::int32_t marked[][2] = {{16, 32}, {16 + 15, 32 + 3}, {16, 32 + 4}, {16 + 15, 32 + 15}};
  dfcov::ctrl::CoverageTile own = tile;
  own.source_id = kOwnId;
  assert_status(g_agent.receive_tile(own), Status::invalid_argument);
  for (std::size_t i = 0; i < grid().cell_count(); ++i) assert_true(g_agent.weights()[i] == 1.0f);
  assert_status(g_agent.receive_tile(tile), Status::ok);
  std::size_t zeros = 0;
  for (std::size_t i = 0; i < grid().cell_count(); ++i) zeros += g_agent.weights()[i] == 0.0f ? 1u : 0u;
  assert_int_equal(zeros, 4);
  for (const auto& cell : marked) assert_true(g_agent.weights()[grid().index(cell[0], cell[1])] == 0.0f);
}

void a_persistent_estimate_decays_between_ticks(void** /*state*/) {
  const double decay = -0.1;
  setup(persistent_mission(decay));
  TickReport report;
  const Pose pose{35.0, 35.0, 0.0};  // far from the sitter: its own window (±4 m) never reaches it
  assert_status(tick_at(0.0, pose, report), Status::ok);
  assert_true(g_agent.receive_sample(sitter_sample(0.0, 1.0, Vec2(10.0, 10.0), 1.0)) == SampleOutcome::first);
  assert_status(tick_at(1.0, pose, report), Status::ok);
  assert_true(g_agent.receive_sample(sitter_sample(1.0, 1.0, Vec2(10.0, 10.0), 1.0)) == SampleOutcome::integrated);
  const std::size_t cell = grid().index(20, 20);  // (10.25, 10.25)
  const double v1 = g_agent.estimate().value(cell);
  assert_true(v1 > 0.0);
  assert_status(tick_at(3.0, pose, report), Status::ok);
  assert_close(g_agent.estimate().value(cell), v1 * std::exp(decay * 2.0), 0.0, 1e-12);
  assert_status(tick_at(3.5, pose, report), Status::ok);
  assert_close(g_agent.estimate().value(cell), v1 * std::exp(decay * 2.5), 0.0, 1e-12);
  assert_true(g_agent.estimate().value(cell) < v1);
}

void a_mission_with_another_required_coverage_restarts_the_estimate(void** /*state*/) {
  setup(effective_mission());
  TickReport report;
  const Pose pose{10.0, 10.0, 0.0};
  (void)neighbour_sat_there(pose, pose.position(), 100.0, 3.0);
  const std::size_t cell = grid().index(20, 20);
  const double v = g_agent.estimate().value(cell);
  assert_true(v > 0.0);

  // Only the cost changes: the estimate is kept.
  Mission same = effective_mission();
  same.cost.penalty_exponent = 4;
  assert_status(g_agent.set_mission(same), Status::ok);
  assert_true(g_agent.estimate().value(cell) == v);

  // Another C*: everything forgotten.
  assert_status(g_agent.set_mission(effective_mission(2.0 * kRequired)), Status::ok);
  const std::size_t n = grid().cell_count();
  for (std::size_t i = 0; i < n; ++i) {
    if (g_agent.estimate().value(i) != 0.0) {
      print_error("cell %zu kept %.17g after the new mission\n", i, g_agent.estimate().value(i));
      fail();
    }
  }
  // The task reads the new estimate: d* = C* everywhere.
  assert_close(g_agent.task().desired(cell, grid().cell_centre(20, 20)), 2.0 * kRequired, 0.0, 0.0);

  // Another kind (persistent) also restarts it.
  assert_status(tick_at(200.0, pose, report), Status::ok);
  assert_status(tick_at(201.0, pose, report), Status::ok);
  assert_true(g_agent.estimate().value(cell) > 0.0);
  assert_status(g_agent.set_mission(persistent_mission(-0.05, 2.0 * kRequired)), Status::ok);
  assert_true(g_agent.estimate().value(cell) == 0.0);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(covered_surroundings_send_the_agent_to_a_waypoint),
      cmocka_unit_test(a_neighbours_claim_sends_the_agent_elsewhere),
      cmocka_unit_test(a_covered_map_makes_the_agent_idle),
      cmocka_unit_test(another_agent_within_r_prevents_the_switch),
      cmocka_unit_test(bad_samples_are_rejected_and_repeats_change_nothing),
      cmocka_unit_test(a_tiles_occupied_cells_get_weight_zero),
      cmocka_unit_test(a_persistent_estimate_decays_between_ticks),
      cmocka_unit_test(a_mission_with_another_required_coverage_restarts_the_estimate),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
