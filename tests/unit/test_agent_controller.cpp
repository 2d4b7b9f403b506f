// One agent's controller (agent_controller.hpp): configuration and mission life cycle, the
// stop command on every bad input, neighbour filtering, the speed rule of validate(AgentConfig),
// mission replacement, raster missions, cell weights, and that the commanded step descends ξ.
//
// Tolerances: the controller's intermediate results are recomputed here with the same library
// calls in the same order, so they are compared exactly or at 1e-12 relative; ξ before and
// after a step is compared with 1e-12·ξ of rounding slack.
#include <array>
#include <cmath>

#include "dfcov/common/grid.hpp"
#include "dfcov/controller/agent_controller.hpp"
#include "dfcov/controller/decide/step_guard.hpp"
#include "dfcov/controller/decide/coverage_term.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {
// Large (the work area of a tick): static, like the controllers of the other tests.
dfcov::ctrl::WorkArea g_work;

using dfcov::GridSpec;
using dfcov::kPi;
using dfcov::Pose;
using dfcov::Span;
using dfcov::Status;
using dfcov::Vec2;
using dfcov::Vec3;
using dfcov::ctrl::AdfKind;
using dfcov::ctrl::AgentConfig;
using dfcov::ctrl::AgentController;
using dfcov::ctrl::Command;
using dfcov::ctrl::DynamicsKind;
using dfcov::ctrl::Mission;
using dfcov::ctrl::Mode;
using dfcov::ctrl::NeighbourState;
using dfcov::ctrl::PlacedAdf;
using dfcov::ctrl::TaskKind;
using dfcov::ctrl::TickInput;
using dfcov::ctrl::TickReport;
using dfcov::ctrl::kMaxMapCells;
using dfcov::test::Rng;

// Controllers are large (full-map raster and weights): static storage, as on a board.
AgentController g_controller;
AgentController g_never_configured;
std::array<double, kMaxMapCells> g_coverage;
std::array<float, kMaxMapCells> g_raster;

// 40 m × 40 m at 0.5 m: the thesis' deployment square.
GridSpec square_grid() { return GridSpec{0.0, 0.0, 0.5, 80, 80}; }

AgentConfig gaussian_agent(std::uint16_t id) {
  AgentConfig c;
  c.id = id;
  c.adf.kind = AdfKind::gaussian;
  c.adf.amplitude = 3.0;
  c.adf.sigma_x_m = c.adf.sigma_y_m = 3.0;
  c.dynamics = DynamicsKind::single_integrator;
  c.limits = dfcov::ctrl::Limits{1.0, 1.0};
  c.radii = dfcov::ctrl::CollisionRadii{0.5, 1.0};
  c.period_s = 0.05;
  c.guard_share = 0.45;
  return c;
}

AgentConfig fov_unicycle(std::uint16_t id) {
  AgentConfig c = gaussian_agent(id);
  c.adf.kind = AdfKind::field_of_view;
  c.adf.fov_slope_per_m = 2.0;
  c.adf.fov_angle_rad = kPi / 2.0;
  c.dynamics = DynamicsKind::unicycle;
  return c;
}

Mission uniform_mission() {
  Mission m;
  m.task.kind = TaskKind::uniform;
  m.task.uniform_level = 1.0;
  return m;
}

Mission target_mission(double x_m, double y_m) {
  Mission m;
  m.task.kind = TaskKind::target_assignment;
  dfcov::ctrl::Target t;
  t.x_m = x_m;
  t.y_m = y_m;
  t.descriptor.amplitude = 5.0;
  t.descriptor.sigma_x_m = t.descriptor.sigma_y_m = 5.0;
  (void)m.task.targets.push_back(t);
  return m;
}

NeighbourState neighbour(std::uint16_t id, double x_m, double y_m, double theta_rad = 0.0) {
  NeighbourState n;
  n.id = id;
  n.adf.params = gaussian_agent(id).adf;
  n.adf.pose = Pose{x_m, y_m, theta_rad};
  return n;
}

bool is_stop(const Command& c) {
  return c.velocity_mps.isZero(0.0) && c.forward_mps == 0.0 && c.turn_radps == 0.0;
}

bool same_command(const Command& a, const Command& b) {
  return a.dynamics == b.dynamics && a.velocity_mps == b.velocity_mps && a.forward_mps == b.forward_mps &&
         a.turn_radps == b.turn_radps;
}

void setup(const AgentConfig& config, const Mission& mission) {
  assert_status(g_controller.configure(config, square_grid()), Status::ok);
  assert_status(g_controller.set_mission(mission), Status::ok);
}

Status tick(const Pose& pose, Span<const NeighbourState> neighbours, TickReport& report) {
  TickInput in;
  in.time_s = 1.0;
  in.pose = pose;
  in.neighbours = neighbours;
  return g_controller.tick(in, report);
}

void happy_path_reports_the_terms_it_used(void** /*state*/) {
  const AgentConfig config = gaussian_agent(1);
  setup(config, target_mission(16.0, 12.0));
  const Pose pose{10.0, 10.0, 0.3};
  const NeighbourState list[] = {
      neighbour(2, 10.6, 10.0),  // within R = 1 m: collision term (dominant this close), window overlaps
      neighbour(3, 18.0, 14.0),  // window overlaps, beyond R
      neighbour(4, 36.0, 36.0),  // window (±12 m) disjoint from ours: ignored by the cTDF
  };
  TickReport report;
  assert_status(tick(pose, Span<const NeighbourState>(list), report), Status::ok);
  assert_true(report.mode == Mode::coverage);
  assert_int_equal(report.neighbours_used, 2);
  assert_int_equal(report.neighbours_in_range, 1);
  assert_int_equal(report.neighbours_rejected, 0);

  // The coverage term is exactly the library's coverage_term over the overlapping neighbours.
  const PlacedAdf all[] = {list[0].adf, list[1].adf, list[2].adf};
  const dfcov::ctrl::CoverageTerm expected = dfcov::ctrl::coverage_term(
      g_controller.task(), target_mission(16.0, 12.0).cost, g_controller.weights(), PlacedAdf{config.adf, pose},
      Span<const PlacedAdf>(all), g_work);
  assert_vec_close(report.xi_gradient, expected.gradient, 1e-300, 1e-12);
  assert_close(report.xi_local, expected.xi_local, 1e-300, 1e-12);
  assert_true(report.xi_local > 0.0);

  // Total = β ∂ξ/∂p + γ ∂v/∂p, the latter from the one neighbour within R.
  const Vec2 nearby = list[0].adf.pose.position();
  const Vec2 avoid = dfcov::ctrl::collision_gradient(config.radii, pose.position(), Span<const Vec2>(&nearby, 1));
  Vec3 total = config.gains.coverage * expected.gradient;
  total.head<2>() += config.gains.collision * avoid;
  assert_vec_close(report.total_gradient, total, 1e-300, 1e-12);

  // The command is −G, saturated, then guarded (and possibly shortened further): a
  // non-negative multiple of the saturated −G, within the limits, moving away from agent 2.
  Command mapped = dfcov::ctrl::map_gradient_to_command(config.dynamics, config.steering, config.look_ahead_m,
                                                        pose, total);
  const double sat = dfcov::ctrl::saturate(config.limits, mapped);
  assert_close(report.saturation_scale, sat, 0.0, 1e-12);
  assert_true(report.guard_scale >= 0.0 && report.guard_scale <= 1.0);
  const double k = report.command.velocity_mps.norm() / mapped.velocity_mps.norm();
  assert_true(k >= 0.0 && k <= report.guard_scale * (1.0 + 1e-12));
  assert_vec_close(report.command.velocity_mps, Vec2(k * mapped.velocity_mps), 1e-15, 1e-12);
  assert_true(report.command.linear_speed_mps() <= config.limits.max_speed_mps * (1.0 + 1e-12));
  assert_true(report.command.velocity_mps.dot(nearby - pose.position()) < 0.0);
}

void tick_before_configuration_or_mission_stops(void** /*state*/) {
  TickReport report;
  report.command.velocity_mps = Vec2(1.0, 1.0);  // must be overwritten
  TickInput in;
  in.pose = Pose{1.0, 1.0, 0.0};
  assert_status(g_never_configured.tick(in, report), Status::not_configured);
  assert_true(is_stop(report.command));
  assert_true(report.mode == Mode::stopped);
  assert_status(g_never_configured.set_mission(uniform_mission()), Status::not_configured);

  // Configured but no mission yet.
  assert_status(g_controller.configure(fov_unicycle(1), square_grid()), Status::ok);
  report.command.forward_mps = 1.0;
  assert_status(g_controller.tick(in, report), Status::not_configured);
  assert_true(is_stop(report.command));
  assert_true(report.command.dynamics == DynamicsKind::unicycle);
  assert_true(report.mode == Mode::stopped);

  // A failed reconfiguration leaves nothing half-usable behind.
  assert_status(g_controller.set_mission(uniform_mission()), Status::ok);
  assert_status(g_controller.tick(in, report), Status::ok);
  AgentConfig bad = gaussian_agent(1);
  bad.adf.sigma_x_m = -1.0;
  assert_status(g_controller.configure(bad, square_grid()), Status::invalid_argument);
  assert_status(g_controller.tick(in, report), Status::not_configured);
  assert_true(is_stop(report.command));
  // So does a grid that does not fit the compile-time capacity.
  const GridSpec huge{0.0, 0.0, 0.1, 1000, 1000};
  assert_status(g_controller.configure(gaussian_agent(1), huge), Status::capacity_exceeded);
  assert_status(g_controller.tick(in, report), Status::not_configured);
}

void non_finite_input_stops(void** /*state*/) {
  setup(gaussian_agent(1), uniform_mission());
  TickReport report;
  for (const Pose& bad : {Pose{std::nan(""), 1.0, 0.0}, Pose{1.0, INFINITY, 0.0}, Pose{1.0, 1.0, std::nan("")}}) {
    report.command.velocity_mps = Vec2(1.0, 1.0);
    assert_status(tick(bad, Span<const NeighbourState>(), report), Status::not_finite);
    assert_true(is_stop(report.command));
    assert_true(report.mode == Mode::stopped);
  }
  TickInput in;
  in.pose = Pose{5.0, 5.0, 0.0};
  in.time_s = std::nan("");
  assert_status(g_controller.tick(in, report), Status::not_finite);
  assert_true(is_stop(report.command));
}

// Bad entries are counted and ignored: the command equals the one computed from the clean list.
void bad_neighbours_are_rejected_and_ignored(void** /*state*/) {
  setup(gaussian_agent(7), uniform_mission());
  const Pose pose{12.0, 12.0, 0.0};
  const NeighbourState clean[] = {neighbour(1, 12.9, 12.0), neighbour(2, 16.0, 10.0), neighbour(3, 8.0, 15.0)};
  TickReport reference;
  assert_status(tick(pose, Span<const NeighbourState>(clean), reference), Status::ok);
  assert_int_equal(reference.neighbours_rejected, 0);
  assert_false(is_stop(reference.command));

  NeighbourState nan_pose = neighbour(9, 13.0, 12.5);
  nan_pose.adf.pose.x_m = std::nan("");
  NeighbourState inf_heading = neighbour(10, 12.6, 12.0);
  inf_heading.adf.pose.theta_rad = INFINITY;
  NeighbourState duplicate = neighbour(2, 12.5, 12.5);  // id 2 again, somewhere else
  NeighbourState own_id = neighbour(7, 12.7, 12.0);     // our own id echoed back
  NeighbourState bad_params = neighbour(11, 12.0, 12.8);
  bad_params.adf.params.sigma_x_m = -3.0;
  const NeighbourState dirty[] = {clean[0], nan_pose, clean[1], duplicate, own_id, inf_heading, clean[2], bad_params};
  TickReport report;
  assert_status(tick(pose, Span<const NeighbourState>(dirty), report), Status::ok);
  assert_int_equal(report.neighbours_rejected, 5);
  assert_int_equal(report.neighbours_used, reference.neighbours_used);
  assert_int_equal(report.neighbours_in_range, reference.neighbours_in_range);
  assert_true(same_command(report.command, reference.command));
  assert_true(report.xi_gradient == reference.xi_gradient);
  assert_true(report.total_gradient == reference.total_gradient);
}

// A rejected entry must not hide a valid one: a corrupt sample of robot 2 followed by its good
// sample must leave robot 2 in use (here it is 0.5 m away, inside R, so dropping it would also
// drop it from the collision term and the step guard). Found at 2f5cb06, where
// agent_controller.cpp compared each id with every earlier entry, rejected ones included.
void rejected_entry_does_not_hide_a_valid_one_with_the_same_id(void** /*state*/) {
  setup(gaussian_agent(1), uniform_mission());
  const Pose pose{12.0, 12.0, 0.0};
  const NeighbourState good = neighbour(2, 12.5, 12.0);
  NeighbourState corrupt = good;
  corrupt.adf.pose.x_m = std::nan("");
  TickReport reference;
  assert_status(tick(pose, Span<const NeighbourState>(&good, 1), reference), Status::ok);
  const NeighbourState list[] = {corrupt, good};
  TickReport report;
  assert_status(tick(pose, Span<const NeighbourState>(list), report), Status::ok);
  assert_int_equal(report.neighbours_rejected, 1);
  assert_int_equal(report.neighbours_in_range, reference.neighbours_in_range);
  assert_int_equal(report.neighbours_used, reference.neighbours_used);
  assert_true(same_command(report.command, reference.command));
}

// A sensed body that does not cover (covering = false, e.g. a dead robot) is avoided like any
// neighbour but adds nothing to the partial cTDF.
void non_covering_neighbour_is_avoided_but_not_counted_as_coverage(void** /*state*/) {
  setup(gaussian_agent(1), uniform_mission());
  const Pose pose{12.0, 12.0, 0.0};
  NeighbourState body = neighbour(2, 12.7, 12.0);
  body.covering = false;
  TickReport with_body;
  assert_status(tick(pose, Span<const NeighbourState>(&body, 1), with_body), Status::ok);
  assert_int_equal(with_body.neighbours_used, 0);
  assert_int_equal(with_body.neighbours_in_range, 1);
  TickReport alone;
  assert_status(tick(pose, Span<const NeighbourState>(), alone), Status::ok);
  // Same coverage term as alone; the difference is the collision push away from the body.
  assert_true(with_body.xi_gradient == alone.xi_gradient);
  assert_true(with_body.command.velocity_mps.x() < 0.0);
  // The same body, covering, enters the cTDF.
  body.covering = true;
  TickReport covering;
  assert_status(tick(pose, Span<const NeighbourState>(&body, 1), covering), Status::ok);
  assert_int_equal(covering.neighbours_used, 1);
  assert_false(covering.xi_gradient == alone.xi_gradient);
}

// The guard sees only neighbours within R, so validate() must refuse any configuration whose
// fastest step could close share·(R − r_guard) of a gap to a neighbour it cannot see,
// r_guard = r + 0.02 (R − r).
// More neighbours than the capacity: the nearest are kept wherever they stand in the list, the
// overflow is reported, and the agent stops only when a dropped one could be within R.
void overflow_keeps_the_nearest_and_stops_when_a_dropped_one_is_close(void** /*state*/) {
  setup(gaussian_agent(1), uniform_mission());
  const Pose pose{20.0, 20.0, 0.0};
  constexpr std::size_t kFar = dfcov::ctrl::kMaxNeighbours + 8;
  NeighbourState list[kFar + 1];
  for (std::size_t k = 0; k < kFar; ++k) {  // a ring 8–9 m away, then the nearest last
    const double angle = 2.0 * kPi * static_cast<double>(k) / kFar;
    const double radius = 8.0 + static_cast<double>(k % 5) * 0.25;
    list[k] = neighbour(static_cast<std::uint16_t>(10 + k), 20.0 + radius * std::cos(angle), 20.0 + radius * std::sin(angle));
  }
  list[kFar] = neighbour(9, 20.8, 20.0);  // within R = 1 m
  TickReport report;
  assert_status(tick(pose, Span<const NeighbourState>(list, kFar + 1), report), Status::ok);
  assert_int_equal(report.neighbours_dropped, kFar + 1 - dfcov::ctrl::kMaxNeighbours);
  assert_int_equal(report.neighbours_in_range, 1);  // the last, nearest one was kept
  assert_false(report.overflow_stop);
  assert_true(report.command.velocity_mps.x() < 0.0);  // and it is avoided

  // The same crowd with poses 4.2 s old at 2 m/s: even the farthest, dropped, bodies may now be within R.
  for (NeighbourState& n : list) {
    n.age_s = 4.2;
    n.limits = dfcov::ctrl::Limits{2.0, 2.0};
  }
  assert_status(tick(pose, Span<const NeighbourState>(list, kFar + 1), report), Status::ok);
  assert_true(report.overflow_stop);
  assert_true(is_stop(report.command));
}

// A neighbour's pose age makes the guard keep a larger distance: seen 0.8 m away (inside R),
// the agent may close in on it when the pose is fresh, but not at all once the pose is old
// enough that the neighbour may be at r_g already.
void old_neighbour_poses_are_guarded_wider(void** /*state*/) {
  AgentConfig config = gaussian_agent(1);
  config.gains.coverage = 0.0;   // only the command we build matters
  config.gains.collision = 0.0;
  setup(config, uniform_mission());
  NeighbourState other = neighbour(2, 10.8, 10.0);
  other.limits = dfcov::ctrl::Limits{1.0, 1.0};
  dfcov::ctrl::StepGuardParams guard{0.51, 0.05, 0.45};
  dfcov::ctrl::Command towards;
  towards.velocity_mps = Vec2(1.0, 0.0);
  const dfcov::ctrl::GuardBody fresh{Vec2(10.8, 10.0), 0.0};
  const dfcov::ctrl::GuardBody stale{Vec2(10.8, 10.0), 0.3};
  const double fresh_scale = dfcov::ctrl::step_guard_scale(guard, Pose{10.0, 10.0, 0.0}, towards,
                                                           Span<const dfcov::ctrl::GuardBody>(&fresh, 1));
  const double stale_scale = dfcov::ctrl::step_guard_scale(guard, Pose{10.0, 10.0, 0.0}, towards,
                                                           Span<const dfcov::ctrl::GuardBody>(&stale, 1));
  assert_true(fresh_scale > 0.0);
  assert_true(stale_scale == 0.0);  // 0.8 − 0.3 < r_g: it may already be at the guard radius
  // Sideways motion is allowed for a fresh pose, and limited inside the cone of an old one.
  dfcov::ctrl::Command sideways;
  sideways.velocity_mps = Vec2(0.2, 1.0);
  const dfcov::ctrl::GuardBody older{Vec2(10.8, 10.0), 0.2};
  assert_true(dfcov::ctrl::approach_bound_m(Pose{10.0, 10.0, 0.0}, sideways, 0.05, 0.0) <
              dfcov::ctrl::approach_bound_m(Pose{10.0, 10.0, 0.0}, sideways, 0.05, 0.0, std::asin(older.uncertainty_m / 0.8)));
}

void speed_rule_is_enforced(void** /*state*/) {
  AgentConfig c = gaussian_agent(1);
  c.period_s = 0.0625;
  c.guard_share = 0.25;
  // 0.25 · (1.0 − 0.51) m / 0.0625 s = 1.96 m/s.
  assert_close(dfcov::ctrl::max_safe_speed_mps(c), 1.96, 0.0, 1e-12);
  c.limits.max_speed_mps = dfcov::ctrl::max_safe_speed_mps(c);
  assert_status(dfcov::ctrl::validate(c), Status::ok);
  c.limits.max_speed_mps = dfcov::ctrl::max_safe_speed_mps(c) * (1.0 + 1e-12);
  assert_status(dfcov::ctrl::validate(c), Status::invalid_argument);
  assert_status(g_controller.configure(c, square_grid()), Status::invalid_argument);
  c = gaussian_agent(1);
  c.period_s = 0.5;  // 1 m/s · 0.5 s = 0.5 m > 0.45 · 0.5 m
  assert_status(dfcov::ctrl::validate(c), Status::invalid_argument);

  // The other checks of the configuration.
  c = gaussian_agent(1);
  c.look_ahead_m = 0.0;
  assert_status(dfcov::ctrl::validate(c), Status::invalid_argument);
  c = gaussian_agent(1);
  c.gains.coverage = -1.0;
  assert_status(dfcov::ctrl::validate(c), Status::invalid_argument);
  c = gaussian_agent(1);
  c.gains.collision = std::nan("");
  assert_status(dfcov::ctrl::validate(c), Status::not_finite);
  c = gaussian_agent(1);
  c.dynamics = static_cast<DynamicsKind>(9);
  assert_status(dfcov::ctrl::validate(c), Status::invalid_argument);
  c = gaussian_agent(1);
  c.guard_share = 0.5;
  assert_status(dfcov::ctrl::validate(c), Status::invalid_argument);
  c = gaussian_agent(1);
  c.radii.detection_m = 0.5;
  assert_status(dfcov::ctrl::validate(c), Status::invalid_argument);
  c = gaussian_agent(1);
  c.limits.max_turn_radps = 0.0;
  assert_status(dfcov::ctrl::validate(c), Status::invalid_argument);
}

// A new mission replaces the old one at once; the controller keeps no state of the old one.
void new_mission_replaces_the_old_one(void** /*state*/) {
  setup(gaussian_agent(1), uniform_mission());
  const Pose pose{3.0, 3.0, 0.0};  // near a corner: the uniform task pushes it inwards
  TickReport uniform;
  assert_status(tick(pose, Span<const NeighbourState>(), uniform), Status::ok);
  assert_true(uniform.command.velocity_mps.x() > 0.0 && uniform.command.velocity_mps.y() > 0.0);

  const Vec2 target(3.0, 12.0);  // straight "north" of the agent
  assert_status(g_controller.set_mission(target_mission(target.x(), target.y())), Status::ok);
  TickReport to_target;
  assert_status(tick(pose, Span<const NeighbourState>(), to_target), Status::ok);
  assert_false(same_command(uniform.command, to_target.command));
  const Vec2 heading = to_target.command.velocity_mps.normalized();
  assert_true(heading.dot((target - pose.position()).normalized()) > 0.9);

  // Moving the target moves the pull.
  assert_status(g_controller.move_target(0, 12.0, 3.0), Status::ok);
  TickReport moved;
  assert_status(tick(pose, Span<const NeighbourState>(), moved), Status::ok);
  assert_true(moved.command.velocity_mps.normalized().dot(Vec2(1.0, 0.0)) > 0.9);
  assert_status(g_controller.move_target(1, 0.0, 0.0), Status::unknown_id);

  // Back to the first mission: the very same command as before.
  assert_status(g_controller.set_mission(uniform_mission()), Status::ok);
  TickReport again;
  assert_status(tick(pose, Span<const NeighbourState>(), again), Status::ok);
  assert_true(same_command(again.command, uniform.command));
  assert_status(g_controller.move_target(0, 1.0, 1.0), Status::invalid_argument);  // no targets now

  // An invalid mission is refused and leaves the agent stopped rather than on a stale task.
  Mission bad = uniform_mission();
  bad.task.uniform_level = -1.0;
  assert_status(g_controller.set_mission(bad), Status::invalid_argument);
  assert_status(tick(pose, Span<const NeighbourState>(), again), Status::not_configured);
  assert_true(is_stop(again.command));
}

void raster_mission_waits_for_its_raster(void** /*state*/) {
  const GridSpec grid = square_grid();
  setup(gaussian_agent(1), uniform_mission());
  Mission m;
  m.task.kind = TaskKind::static_density;
  m.task.density_source = dfcov::ctrl::DensitySource::raster;
  assert_status(g_controller.set_mission(m), Status::ok);
  assert_false(g_controller.task().ready());
  const Pose pose{20.0, 20.0, 0.0};
  TickReport report;
  assert_status(tick(pose, Span<const NeighbourState>(), report), Status::not_configured);
  assert_true(is_stop(report.command));

  // A ramp rising towards +x: the agent must head that way.
  for (std::int32_t row = 0; row < grid.rows; ++row) {
    for (std::int32_t col = 0; col < grid.cols; ++col) {
      g_raster[grid.index(col, row)] = 0.5f + 0.05f * static_cast<float>(col);
    }
  }
  assert_status(g_controller.set_density_raster(Span<const float>(g_raster.data(), grid.cell_count() - 1)),
                Status::invalid_argument);
  g_raster[5] = std::nanf("");
  assert_status(g_controller.set_density_raster(Span<const float>(g_raster.data(), grid.cell_count())),
                Status::not_finite);
  g_raster[5] = -1.0f;
  assert_status(g_controller.set_density_raster(Span<const float>(g_raster.data(), grid.cell_count())),
                Status::invalid_argument);
  assert_status(tick(pose, Span<const NeighbourState>(), report), Status::not_configured);
  g_raster[5] = 0.75f;
  assert_status(g_controller.set_density_raster(Span<const float>(g_raster.data(), grid.cell_count())), Status::ok);
  assert_true(g_controller.task().ready());
  assert_status(tick(pose, Span<const NeighbourState>(), report), Status::ok);
  assert_true(report.command.velocity_mps.normalized().x() > 0.9);
}

// σ = 0 everywhere: nothing to cover, so no coverage gradient and (alone) no motion.
void zero_weights_give_zero_coverage_gradient(void** /*state*/) {
  const GridSpec grid = square_grid();
  setup(gaussian_agent(1), uniform_mission());
  for (std::size_t cell = 0; cell < grid.cell_count(); ++cell) {
    assert_status(g_controller.set_cell_weight(cell, 0.0f), Status::ok);
  }
  TickReport report;
  assert_status(tick(Pose{4.0, 5.0, 0.0}, Span<const NeighbourState>(), report), Status::ok);
  assert_true(report.xi_gradient.isZero(0.0));
  assert_true(report.xi_local == 0.0);
  assert_true(is_stop(report.command));
  assert_status(g_controller.set_cell_weight(grid.cell_count(), 1.0f), Status::out_of_range);
  assert_status(g_controller.set_cell_weight(0, -1.0f), Status::invalid_argument);
  assert_status(g_controller.set_cell_weight(0, std::nanf("")), Status::not_finite);
  // Reconfiguring restores σ = 1.
  setup(gaussian_agent(1), uniform_mission());
  assert_status(tick(Pose{4.0, 5.0, 0.0}, Span<const NeighbourState>(), report), Status::ok);
  assert_false(report.xi_gradient.isZero(0.0));
}

// Automatic steering: a unicycle with a heading-invariant ADF steers its look-ahead point.
void automatic_steering_uses_look_ahead_for_isotropic_unicycles(void** /*state*/) {
  AgentConfig c = gaussian_agent(1);
  c.dynamics = DynamicsKind::unicycle;
  c.look_ahead_m = 0.4;
  c.limits = dfcov::ctrl::Limits{1.0, 4.0};
  setup(c, target_mission(15.0, 20.0));
  const Pose pose{10.0, 10.0, 0.7};
  TickReport report;
  assert_status(tick(pose, Span<const NeighbourState>(), report), Status::ok);
  Command expected = dfcov::ctrl::map_gradient_to_command(DynamicsKind::unicycle, dfcov::ctrl::Steering::look_ahead,
                                                          0.4, pose, report.total_gradient);
  const double k = report.command.forward_mps / expected.forward_mps;
  assert_true(k > 0.0 && k <= 1.0);
  assert_close(report.command.turn_radps, k * expected.turn_radps, 1e-15, 1e-12);
  // The direct mapping would not turn at all (∂ξ/∂θ = 0), look-ahead does.
  assert_true(std::fabs(report.xi_gradient.z()) < 1e-12);
  assert_true(report.command.turn_radps != 0.0);
}

// ξ of one agent alone, over a map small enough (20 m × 20 m) that the ±12 m window always
// covers all of it, so ξ is a smooth function of the pose and a descent step must lower it.
double xi_of(const GridSpec& grid, const AgentConfig& config, const Pose& pose) {
  std::fill(g_coverage.begin(), g_coverage.begin() + static_cast<std::ptrdiff_t>(grid.cell_count()), 0.0);
  dfcov::ctrl::accumulate_adf(grid, PlacedAdf{config.adf, pose}, Span<double>(g_coverage.data(), grid.cell_count()));
  return dfcov::ctrl::total_cost(g_controller.task(), dfcov::ctrl::CostParams{},
                                 Span<const double>(g_coverage.data(), grid.cell_count()), Span<const float>());
}

Pose step(const Pose& p, const Command& c, double t) {
  if (c.dynamics == DynamicsKind::single_integrator) {
    return Pose{p.x_m + c.velocity_mps.x() * t, p.y_m + c.velocity_mps.y() * t, p.theta_rad + c.turn_radps * t};
  }
  const double half = 0.5 * c.turn_radps * t;
  const double sinc = half == 0.0 ? 1.0 : std::sin(half) / half;
  const double chord = c.forward_mps * t * sinc;
  return Pose{p.x_m + chord * std::cos(p.theta_rad + half), p.y_m + chord * std::sin(p.theta_rad + half),
              p.theta_rad + c.turn_radps * t};
}

void check_descent(const AgentConfig& config, std::uint64_t seed) {
  const GridSpec grid{0.0, 0.0, 0.5, 40, 40};
  assert_status(g_controller.configure(config, grid), Status::ok);
  assert_status(g_controller.set_mission(uniform_mission()), Status::ok);
  Rng rng(seed);
  int moved = 0;
  for (int start = 0; start < 24; ++start) {
    Pose pose{rng.uniform(1.0, 19.0), rng.uniform(1.0, 19.0), rng.angle()};
    double xi = xi_of(grid, config, pose);
    for (int k = 0; k < 25; ++k) {
      TickReport report;
      assert_status(tick(pose, Span<const NeighbourState>(), report), Status::ok);
      const Pose next = step(pose, report.command, config.period_s);
      const double xi_next = xi_of(grid, config, next);
      if (!(xi_next <= xi * (1.0 + 1e-12))) {
        print_error("start %d step %d: ξ rose from %.17g to %.17g (pose %.9g %.9g %.9g, v %.6g %.6g, w %.6g)\n",
                    start, k, xi, xi_next, pose.x_m, pose.y_m, pose.theta_rad,
                    config.dynamics == DynamicsKind::unicycle ? report.command.forward_mps : report.command.velocity_mps.x(),
                    report.command.velocity_mps.y(), report.command.turn_radps);
        fail();
      }
      if (xi_next < xi) ++moved;
      pose = next;
      xi = xi_next;
    }
  }
  assert_true(moved > 300);  // the steps really changed ξ
}

void commanded_step_descends_xi_single_integrator(void** /*state*/) {
  check_descent(gaussian_agent(1), 101);
}

void commanded_step_descends_xi_fov_unicycle(void** /*state*/) {
  check_descent(fov_unicycle(1), 102);
}

void commanded_step_descends_xi_look_ahead_unicycle(void** /*state*/) {
  AgentConfig c = gaussian_agent(1);
  c.dynamics = DynamicsKind::unicycle;  // automatic steering: look-ahead
  check_descent(c, 103);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(happy_path_reports_the_terms_it_used),
      cmocka_unit_test(tick_before_configuration_or_mission_stops),
      cmocka_unit_test(non_finite_input_stops),
      cmocka_unit_test(bad_neighbours_are_rejected_and_ignored),
      cmocka_unit_test(rejected_entry_does_not_hide_a_valid_one_with_the_same_id),
      cmocka_unit_test(non_covering_neighbour_is_avoided_but_not_counted_as_coverage),
      cmocka_unit_test(overflow_keeps_the_nearest_and_stops_when_a_dropped_one_is_close),
      cmocka_unit_test(old_neighbour_poses_are_guarded_wider),
      cmocka_unit_test(speed_rule_is_enforced),
      cmocka_unit_test(new_mission_replaces_the_old_one),
      cmocka_unit_test(raster_mission_waits_for_its_raster),
      cmocka_unit_test(zero_weights_give_zero_coverage_gradient),
      cmocka_unit_test(automatic_steering_uses_look_ahead_for_isotropic_unicycles),
      cmocka_unit_test(commanded_step_descends_xi_single_integrator),
      cmocka_unit_test(commanded_step_descends_xi_fov_unicycle),
      cmocka_unit_test(commanded_step_descends_xi_look_ahead_unicycle),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
