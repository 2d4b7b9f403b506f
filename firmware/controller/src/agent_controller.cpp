#include "dfcov/controller/agent_controller.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "dfcov/controller/connect/connectivity_term.hpp"
#include "dfcov/controller/decide/coverage_term.hpp"
#include "dfcov/controller/decide/descent_check.hpp"
#include "dfcov/controller/decide/motion_model.hpp"

namespace dfcov::ctrl {

namespace {
// Below 1/64 of a step the move is under any pose resolution that matters: the agent waits.
constexpr double kSmallestDescentScale = 1.0 / 64.0;
constexpr std::int32_t kMaxDescentAttempts = 4;
constexpr double kMinDescentShrink = 0.05;
constexpr double kMaxDescentShrink = 0.9;
// The shortened step goes to this fraction of where the quadratic model's charged change comes
// back to 0, not to the model's minimum (half of it): every accepted step is checked anyway, and
// the charge is a worst case the team's true change rarely meets, so the longer step descends
// faster (uniform deployment ξ/ξ0 at 20 s 0.6551 instead of 0.6625; docs/benchmarks.md). The
// margin to 1 absorbs the model's error, so a second shortening is rare.
constexpr double kDescentZeroFraction = 0.9;
// The refined charge (descent_check.hpp) on the first trials of a tick only: on the deployment
// teams two give the same ξ as every trial (docs/benchmarks.md).
constexpr std::int32_t kMaxRefinedTrials = 2;
constexpr std::int32_t kMaxRefineMisses = 4;
constexpr std::int32_t kMaxRefineSkipTicks = 15;

// The guard closes a share of the gap every step, so two agents pressing together approach its
// radius geometrically; guarding 2% of (R − r) outside r keeps rounding from ever reaching r.
double guarded_radius_m(const CollisionRadii& radii) {
  return radii.safety_m + 0.02 * (radii.detection_m - radii.safety_m);
}
double guarded_obstacle_radius_m(const ObstacleRadii& radii) {
  return radii.safety_m + 0.02 * (radii.detection_m - radii.safety_m);
}

// Adds a position term's gradient to a pose gradient. A unicycle steered directly turns only by
// the θ part, which a position term lacks: it could never turn towards (or away from) what the
// term is about. For a unicycle the term acts on its look-ahead point p̃ = q + l[cos θ, sin θ],
// whose θ-derivative l(−sin θ, cos θ)·∇ gives it that part.
void add_position_term(Vec3& total, const Vec2& gradient, DynamicsKind dynamics, double theta_rad,
                       double look_ahead_m) {
  total.head<2>() += gradient;
  if (is_nonholonomic(dynamics)) {
    total.z() += look_ahead_m * (-std::sin(theta_rad) * gradient.x() + std::cos(theta_rad) * gradient.y());
  }
}
}  // namespace

Status validate(const ObstacleParams& params) {
  Status s = validate(params.radii);
  if (is_ok(s)) s = validate(params.memory);
  if (!is_ok(s)) return s;
  if (!std::isfinite(params.gain) || !std::isfinite(params.speed_bound_mps)) return Status::not_finite;
  if (params.gain < 0.0 || params.speed_bound_mps < 0.0) return Status::invalid_argument;
  return Status::ok;
}

namespace {
// A second-order agent at top speed v must stop short of a body first sensed at the edge of its
// range D = R − r_guard that comes on at w: v·T + v²/2a of its own, w·(T + v/a) of the body's.
// The largest v with v²/2a + (T + w/a)·v + w·T ≤ D.
double stoppable_speed_mps(double range_m, double body_speed_mps, double decel_mps2, double period_s) {
  const double b = period_s + body_speed_mps / decel_mps2;
  const double c = body_speed_mps * period_s - range_m;
  return decel_mps2 * (-b + std::sqrt(std::max(0.0, b * b - 2.0 * c / decel_mps2)));
}

double max_stoppable_speed_mps(const AgentConfig& config) {
  const double decel = linear_accel_bound_mps2(config.limits, config.body);
  const double range = config.radii.detection_m - guarded_radius_m(config.radii);
  // Agents out of range are assumed no faster than this one: the speed v solves the case w = v,
  // 3v²/2a + 2T·v = D.
  const double a = 1.5 / decel;
  const double b = 2.0 * config.period_s;
  const double among_agents = (-b + std::sqrt(b * b + 4.0 * a * range)) / (2.0 * a);
  const ObstacleRadii& o = config.obstacles.radii;
  const double among_obstacles = stoppable_speed_mps(o.detection_m - guarded_obstacle_radius_m(o),
                                                     config.obstacles.speed_bound_mps, decel, config.period_s);
  return std::min(among_agents, among_obstacles);
}
}  // namespace

double max_safe_speed_mps(const AgentConfig& config) {
  if (is_second_order(config.dynamics)) return max_stoppable_speed_mps(config);
  // The guard only sees neighbours within R. One beyond R may be ignored only if no step can
  // close the share of the gap the guard would allow it: share·(R − guarded radius).
  const double among_agents =
      config.guard_share * (config.radii.detection_m - guarded_radius_m(config.radii)) / config.period_s;
  // The same for sensed obstacle points beyond R_o, which may come on at their speed bound.
  const ObstacleRadii& o = config.obstacles.radii;
  const double among_obstacles = config.guard_share * (o.detection_m - guarded_obstacle_radius_m(o)) / config.period_s -
                                 config.obstacles.speed_bound_mps;
  return std::min(among_agents, among_obstacles);
}

Status validate(const AgentConfig& config) {
  Status s = validate(config.adf);
  if (is_ok(s)) s = validate(config.limits);
  if (is_ok(s)) s = validate(config.radii);
  if (is_ok(s)) s = validate(config.switching);
  if (is_ok(s)) s = validate(StepGuardParams{config.radii.safety_m, config.period_s, config.guard_share});
  if (is_ok(s)) s = validate(config.connectivity);
  if (is_ok(s)) s = validate(config.obstacles);
  if (is_ok(s)) s = validate(config.resources);
  if (is_ok(s) && is_second_order(config.dynamics)) s = validate(config.body);
  if (is_ok(s) && is_second_order(config.dynamics)) s = validate(config.drift);
  if (!is_ok(s)) return s;
  if (!std::isfinite(config.look_ahead_m) || !std::isfinite(config.gains.coverage) ||
      !std::isfinite(config.gains.collision) || !std::isfinite(config.gains.waypoint)) {
    return Status::not_finite;
  }
  if (config.look_ahead_m <= 0.0 || config.gains.coverage < 0.0 || config.gains.collision < 0.0 ||
      config.gains.waypoint < 0.0) {
    return Status::invalid_argument;
  }
  if (config.dynamics != DynamicsKind::single_integrator && config.dynamics != DynamicsKind::unicycle &&
      !is_second_order(config.dynamics)) {
    return Status::invalid_argument;
  }
  if (config.law != ControlLaw::gradient && config.law != ControlLaw::cooperative_game) {
    return Status::invalid_argument;
  }
  if (config.limits.max_speed_mps > max_safe_speed_mps(config)) return Status::invalid_argument;
  return Status::ok;
}

Status AgentController::configure(const AgentConfig& config, const GridSpec& grid) {
  configured_ = false;
  has_mission_ = false;
  Status s = validate(config);
  if (is_ok(s)) s = task_.configure(grid);
  // The work area of a tick must hold the window grown by one period's reach.
  if (is_ok(s) && !WorkArea::fits(grid, config.adf, config.limits.max_speed_mps * config.period_s)) {
    s = Status::capacity_exceeded;
  }
  if (is_ok(s) && config.connectivity.enabled) s = lambda2_.configure(config.connectivity, config.id);
  if (is_ok(s)) s = obstacles_.configure(config.obstacles.memory, grid);
  if (!is_ok(s)) return s;
  config_ = config;
  grid_ = grid;
  last_round_s_ = 0.0;
  last_round_position_ = Vec2::Zero();
  claims_.clear();
  mode_ = Mode::coverage;
  allowed_fraction_ = 1.0;
  has_last_wanted_ = false;
  waypoint_search_.reset();
  task_.attach_estimate(&estimate_);
  for (std::size_t i = 0; i < grid.cell_count(); ++i) weights_[i] = 1.0f;
  weighted_cells_ = 0;
  configured_ = true;
  return Status::ok;
}

Status AgentController::set_mission(const Mission& mission) {
  if (!configured_) return Status::not_configured;
  Status s = validate(mission.cost);
  if (is_ok(s)) s = task_.set_task(mission.task);
  // A time-varying task keeps what is known of the coverage when only its gains change;
  // a different C*, δ or kind starts the estimate anew.
  const TaskSpec& old_task = mission_.task;
  const bool same_coverage_task = has_mission_ && old_task.kind == mission.task.kind &&
                                  old_task.required_coverage == mission.task.required_coverage &&
                                  old_task.decay_rate_per_s == mission.task.decay_rate_per_s;
  if (is_ok(s) && is_time_varying(mission.task.kind) && !same_coverage_task) {
    s = estimate_.configure(grid_, mission.task.decay_rate_per_s, mission.task.required_coverage);
    next_tile_index_ = 0;
    waypoint_search_.reset();
  }
  if (!is_ok(s)) {
    has_mission_ = false;
    return s;
  }
  mission_ = mission;
  has_mission_ = true;
  mode_ = Mode::coverage;
  claims_.clear();  // claims belong to the task they were made for
  penalty_curvature_ = penalty_curvature_bound(mission_.cost, task_.max_desired());
  return Status::ok;
}

Status AgentController::set_density_raster(Span<const float> values) {
  if (!configured_) return Status::not_configured;
  const Status s = task_.set_raster(values);
  if (is_ok(s)) penalty_curvature_ = penalty_curvature_bound(mission_.cost, task_.max_desired());
  return s;
}

Status AgentController::set_cell_weight(std::size_t cell, float weight) {
  if (!configured_) return Status::not_configured;
  if (cell >= grid_.cell_count()) return Status::out_of_range;
  if (!std::isfinite(weight)) return Status::not_finite;
  if (weight < 0.0f) return Status::invalid_argument;
  set_weight(cell, weight);
  return Status::ok;
}

void AgentController::set_weight(std::size_t cell, float weight) {
  weighted_cells_ -= weights_[cell] != 1.0f ? 1u : 0u;
  weighted_cells_ += weight != 1.0f ? 1u : 0u;
  weights_[cell] = weight;
}

Status AgentController::move_target(std::size_t index, double x_m, double y_m) {
  if (!has_mission_) return Status::not_configured;
  return task_.move_target(index, x_m, y_m);
}

SampleOutcome AgentController::receive_sample(const CoverageSample& sample, const EvaluatedAdf* held) {
  if (!has_mission_ || !is_time_varying(mission_.task.kind) || sample.source_id == config_.id) {
    return SampleOutcome::rejected;
  }
  return estimate_.add_sample(sample, held);
}

bool AgentController::last_own_values(EvaluatedAdf& out) const {
  if (!work_.own_values_known()) return false;
  out = EvaluatedAdf{work_.grid(), work_.own_values_adf(), work_.own_values_cells(), work_.own_now(), work_.block()};
  return true;
}

Status AgentController::receive_tile(const CoverageTile& tile) {
  if (!has_mission_ || !is_time_varying(mission_.task.kind)) return Status::not_configured;
  if (tile.source_id == config_.id) return Status::invalid_argument;
  const Status s = estimate_.merge_tile(tile);
  if (!is_ok(s)) return s;
  // merge_tile has checked the tile's place on the map; cells past the map's edge are skipped.
  // Set bits only: almost every word of almost every tile is zero.
  for (std::size_t w = 0; w < tile.occupied.size(); ++w) {
    std::uint64_t bits = tile.occupied[w];
    while (bits != 0u) {
      const auto k = static_cast<std::int32_t>(w * 64u) + __builtin_ctzll(bits);
      bits &= bits - 1u;
      const std::int32_t col = tile.tile_col * kTileSideCells + k % kTileSideCells;
      const std::int32_t row = tile.tile_row * kTileSideCells + k / kTileSideCells;
      if (col < grid_.cols && row < grid_.rows) set_weight(grid_.index(col, row), 0.0f);
    }
  }
  return Status::ok;
}

Status AgentController::next_tile(CoverageTile& tile) {
  if (!has_mission_ || !is_time_varying(mission_.task.kind)) return Status::not_configured;
  const std::int32_t count = estimate_.tile_cols() * estimate_.tile_rows();
  const std::int32_t index = next_tile_index_;
  next_tile_index_ = (next_tile_index_ + 1) % count;
  const Status s = estimate_.make_tile(config_.id, index % estimate_.tile_cols(), index / estimate_.tile_cols(), tile);
  if (!is_ok(s)) return s;
  tile.occupied.fill(0);
  if (obstacles_.occupied_count() == 0) return Status::ok;
  for (std::int32_t k = 0; k < kTileCells; ++k) {
    const std::int32_t col = tile.tile_col * kTileSideCells + k % kTileSideCells;
    const std::int32_t row = tile.tile_row * kTileSideCells + k / kTileSideCells;
    if (col < grid_.cols && row < grid_.rows && obstacles_.occupied(grid_.index(col, row))) {
      tile.occupied[static_cast<std::size_t>(k / 64)] |= std::uint64_t{1} << (k % 64);
    }
  }
  return Status::ok;
}

Status AgentController::receive_connectivity(const ConnectivityMessage& message) {
  if (!configured_ || !config_.connectivity.enabled) return Status::not_configured;
  return lambda2_.receive(message);
}

Status AgentController::connectivity_round(double time_s, const Pose& pose) {
  if (!configured_ || !config_.connectivity.enabled) return Status::not_configured;
  if (!std::isfinite(time_s) || !is_finite(pose)) return Status::not_finite;
  const double dt_s = config_.period_s / config_.connectivity.rounds_per_period;
  const Status s = lambda2_.round(time_s, pose.position(), dt_s);
  last_round_s_ = time_s;
  last_round_position_ = pose.position();
  return s;
}

ConnectivityMessage AgentController::connectivity_message() const {
  return lambda2_.message(last_round_s_, last_round_position_);
}

Status AgentController::receive_scan(const ProximityScan& scan) {
  if (!configured_) return Status::not_configured;
  if (scan.agent_id != config_.id) return Status::unknown_id;
  const Status s = obstacles_.add_scan(scan);
  if (!is_ok(s)) return s;
  // An occupied cell carries no error: nobody should chase coverage it can never give.
  for (const std::uint32_t cell : obstacles_.newly_occupied_cells()) set_weight(cell, 0.0f);
  obstacles_.clear_newly_occupied_cells();
  return Status::ok;
}

Vec2 AgentController::sense_obstacles(const TickInput& input, TickReport& report) {
  const ObstacleParams& p = config_.obstacles;
  const Vec2 own = input.pose.position();
  obstacles_.positions_near(own, p.radii.detection_m, obstacle_positions_);
  const ObstacleTerm term = obstacle_term(p.radii, own, obstacle_positions_.view());
  report.obstacle_points_used = static_cast<std::uint16_t>(obstacle_positions_.size());
  report.nearest_obstacle_m = term.nearest_m;
  // The guard's bodies: every point that may now be within R_o, each as far from where it was
  // seen as the speed bound allows by the end of the coming step (an obstacle does not keep a
  // guard of its own, so its move during the step is ours to leave room for).
  obstacles_.points_near(own, p.radii.detection_m, input.time_s, p.speed_bound_mps, obstacle_points_);
  obstacle_bodies_.clear();
  for (const ObstaclePoint& point : obstacle_points_) {
    const double age_s = std::max(0.0, input.time_s - point.seen_s);
    (void)obstacle_bodies_.push_back(GuardBody{point.position, p.speed_bound_mps * (age_s + config_.period_s)});
  }
  return p.gain * term.gradient;
}

Status AgentController::receive_claim(const WaypointClaim& claim) {
  if (claim.source_id == config_.id) return Status::invalid_argument;
  if (!std::isfinite(claim.time_s) || !std::isfinite(claim.x_m) || !std::isfinite(claim.y_m)) {
    return Status::not_finite;
  }
  for (WaypointClaim& known : claims_) {
    if (known.source_id != claim.source_id) continue;
    if (claim.time_s > known.time_s) known = claim;  // late or repeated claims change nothing
    return Status::ok;
  }
  return claims_.push_back(claim);
}

WaypointClaim AgentController::own_claim() const {
  return WaypointClaim{config_.id, last_time_s_, waypoint_.x(), waypoint_.y(), mode_ == Mode::waypoint};
}

Vec3 AgentController::switch_and_guide(const TickInput& input, const Vec3& coverage_gradient) {
  const SwitchingParams& sw = config_.switching;
  const double threshold = sw.uncovered_share * mission_.task.required_coverage;
  SwitchingInput in;
  in.mode = mode_;
  // The stall test reads the motion the guards let through in the last coverage tick: an
  // agent that the step guard or the descent check holds still is stalled, whatever its raw
  // gradient says. Once it has left that place (by a waypoint), the raw gradient counts again.
  if ((input.pose.position() - allowed_at_).norm() > sw.reach_m) allowed_fraction_ = 1.0;
  in.gradient_norm = config_.gains.coverage * coverage_gradient.norm() * allowed_fraction_;
  in.crowded = !guarded_.empty();
  const Vec2 own = input.pose.position();
  if (mode_ == Mode::waypoint) {
    in.waypoint_reached = (own - waypoint_).norm() < sw.reach_m;
    const GridSpec& grid = task_.grid();
    if (grid.contains(waypoint_)) {
      const auto col = static_cast<std::int32_t>((waypoint_.x() - grid.origin_x_m) / grid.cell_m);
      const auto row = static_cast<std::int32_t>((waypoint_.y() - grid.origin_y_m) / grid.cell_m);
      in.waypoint_covered = !(task_.desired(grid.index(col, row), waypoint_) > threshold);
    }
  }
  in.recheck_due = input.time_s - last_search_s_ >= sw.idle_recheck_s;

  const Switch decision = decide_switch(sw, in);
  if (decision == Switch::to_coverage) mode_ = Mode::coverage;
  // With connectivity on, only leaders explore by waypoints (docs/framework.md §12.3): a
  // follower heading for its own far waypoint would pull against the graph until the two
  // balance and the team stands still. A follower whose surroundings are covered waits and
  // lets the connectivity term carry it after the leaders.
  const bool explores = !config_.connectivity.enabled || config_.connectivity.leader;
  if (decision == Switch::find_waypoint && !explores) {
    last_search_s_ = input.time_s;
    mode_ = Mode::idle;
  } else if (decision == Switch::find_waypoint) {
    claimed_points_.clear();
    for (const WaypointClaim& c : claims_) {
      // A claim stamped later than now (a clock that restarted) is as doubtful as an old one.
      if (c.active && std::fabs(input.time_s - c.time_s) <= sw.claim_timeout_s) {
        (void)claimed_points_.push_back(Vec2(c.x_m, c.y_m));
      }
    }
    last_search_s_ = input.time_s;
    const bool found =
        waypoint_search_.find(task_, own, threshold, claimed_points_.view(), sw.claim_exclusion_m, input.time_s, waypoint_);
    mode_ = found ? Mode::waypoint : Mode::idle;
  }
  if (mode_ == Mode::waypoint) {
    // A unicycle steers its look-ahead point p̃ = q + l[cos θ, sin θ], so p̃ is what must reach w.
    Pose guided = input.pose;
    if (is_nonholonomic(config_.dynamics)) {
      guided.x_m += config_.look_ahead_m * std::cos(input.pose.theta_rad);
      guided.y_m += config_.look_ahead_m * std::sin(input.pose.theta_rad);
    }
    return waypoint_gradient(guided, waypoint_, config_.gains.waypoint);
  }
  if (mode_ == Mode::idle) return Vec3::Zero();
  return config_.gains.coverage * coverage_gradient;
}

Steering AgentController::effective_steering() const {
  if (config_.steering != Steering::automatic) return config_.steering;
  if (is_nonholonomic(config_.dynamics) && is_heading_invariant(config_.adf)) {
    return Steering::look_ahead;
  }
  return Steering::direct;
}

void AgentController::sense_neighbours(const TickInput& input, TickReport& report) {
  // Keep the usable neighbours once each, the nearest when there are more than the capacity.
  kept_.clear();
  const Vec2 own = input.pose.position();
  double nearest_dropped_m = std::numeric_limits<double>::infinity();
  for (const NeighbourState& n : input.neighbours) {
    bool usable = n.id != config_.id && is_finite(n.adf.pose) && is_ok(validate(n.adf.params)) &&
                  std::isfinite(n.age_s) && is_ok(validate(n.limits));
    // Duplicates are judged against kept entries only: a broken sample must not hide a good
    // one that carries the same id.
    for (const KeptNeighbour& k : kept_) usable = usable && k.state.id != n.id;
    if (!usable) {
      ++report.neighbours_rejected;
      continue;
    }
    // A pose stamped later than now (clocks a little apart) is taken as fresh.
    const double moved_m = n.limits.max_speed_mps * std::max(0.0, n.age_s);
    const KeptNeighbour entry{n, (n.adf.pose.position() - own).norm() - moved_m};
    if (!kept_.full()) {
      (void)kept_.push_back(entry);
      continue;
    }
    ++report.neighbours_dropped;
    KeptNeighbour* farthest = kept_.begin();
    for (KeptNeighbour& k : kept_) farthest = k.lower_distance_m > farthest->lower_distance_m ? &k : farthest;
    if (entry.lower_distance_m < farthest->lower_distance_m) {
      nearest_dropped_m = std::min(nearest_dropped_m, farthest->lower_distance_m);
      *farthest = entry;
    } else {
      nearest_dropped_m = std::min(nearest_dropped_m, entry.lower_distance_m);
    }
  }
  report.overflow_stop = nearest_dropped_m < config_.radii.detection_m;

  covering_.clear();
  guarded_.clear();
  nearby_positions_.clear();
  barrier_bodies_.clear();
  const double detection_m = config_.radii.detection_m;
  for (const KeptNeighbour& k : kept_) {
    const NeighbourState& n = k.state;
    const double reach = n.limits.max_speed_mps * config_.period_s;
    if (n.covering) {
      (void)covering_.push_back(CoveringNeighbour{n.adf, reach, n.limits.max_turn_radps * config_.period_s});
    }
    const Vec2 position = n.adf.pose.position();
    if (k.lower_distance_m < detection_m) {
      (void)guarded_.push_back(GuardBody{position, (position - own).norm() - k.lower_distance_m});
      (void)nearby_positions_.push_back(position);
    }
    if ((position - own).norm() < detection_m + 2.0 * reach_m()) (void)barrier_bodies_.push_back(position);
  }
}

double AgentController::unbounded_change(const Pose& pose, const Pose& next, const Vec2& unbounded) const {
  // l_o is infinite within r_o of a remembered point: no model may buy such a step.
  for (const Vec2& point : obstacle_positions_) {
    if ((next.position() - point).norm() <= config_.obstacles.radii.safety_m) {
      return std::numeric_limits<double>::infinity();
    }
  }
  return unbounded.dot(next.position() - pose.position());
}

Command AgentController::decide_with_drift(const TickInput& input, const Vec3& total, const Vec2& unbounded,
                                           TickReport& report) {
  const DynamicsKind dynamics = config_.dynamics;
  const MotionState now{input.pose, input.velocity};
  const Limits& limits = config_.limits;
  const BodyParams& body = config_.body;
  const double period_s = config_.period_s;

  DriftInput law;
  if (dynamics == DynamicsKind::double_integrator) {
    law = double_integrator_law(input.velocity, total, config_.drift);
  } else {
    // The kinematic law the dynamic unicycle backsteps onto, and its rate (a finite difference
    // over one tick, bounded by what the base could follow anyway).
    const Steering steering = mode_ == Mode::waypoint ? Steering::look_ahead : effective_steering();
    Command wanted = map_gradient_to_command(DynamicsKind::unicycle, steering, config_.look_ahead_m, input.pose, total);
    (void)saturate(limits, wanted);
    Command rate = Command::stop(DynamicsKind::unicycle);
    const double since_s = input.time_s - last_wanted_s_;
    if (has_last_wanted_ && since_s > 0.0 && since_s <= 2.0 * period_s) {
      const double linear_bound = linear_accel_bound_mps2(limits, body);
      const double turn_bound = turn_accel_bound_radps2(limits, body);
      rate.forward_mps = std::clamp((wanted.forward_mps - last_wanted_.forward_mps) / since_s, -linear_bound, linear_bound);
      rate.turn_radps = std::clamp((wanted.turn_radps - last_wanted_.turn_radps) / since_s, -turn_bound, turn_bound);
    }
    last_wanted_ = wanted;
    last_wanted_s_ = input.time_s;
    has_last_wanted_ = true;
    law = dynamic_unicycle_law(input.pose, input.velocity, total, wanted, rate, config_.drift);
  }
  if (config_.law == ControlLaw::cooperative_game) weigh_by_resources(config_.resources, law);
  report.saturation_scale = saturate(limits, body, law);
  (void)limit_speed(limits, dynamics, now, period_s, law);
  const DriftInput brake = braking_input(dynamics, now, limits, body, period_s);

  // Every known body, and how far it may come: the neighbours at their own speed bounds, the
  // remembered obstacle points at theirs.
  moving_bodies_.clear();
  for (const KeptNeighbour& k : kept_) {
    const Vec2 position = k.state.adf.pose.position();
    const double moved_m = (position - input.pose.position()).norm() - k.lower_distance_m;
    (void)moving_bodies_.push_back(MovingBody{position, moved_m, k.state.limits.max_speed_mps});
  }
  for (const ObstaclePoint& point : obstacle_points_) {
    const double age_s = std::max(0.0, input.time_s - point.seen_s);
    const double speed = config_.obstacles.speed_bound_mps;
    (void)moving_bodies_.push_back(MovingBody{point.position, speed * age_s, speed});
  }
  const BrakingGuardParams guard{guarded_radius_m(config_.radii), period_s, linear_accel_bound_mps2(limits, body),
                                 turn_accel_bound_radps2(limits, body)};
  const double obstacle_margin_m =
      guarded_obstacle_radius_m(config_.obstacles.radii) - guarded_radius_m(config_.radii);
  const auto clearance = [&](const DriftInput& u) {
    // Obstacles keep their own radius: the agents' guard radius plus the difference.
    const double agents = stopping_clearance_m(guard, dynamics, now, u,
                                               Span<const MovingBody>(moving_bodies_.begin(), kept_.size()));
    BrakingGuardParams obstacle_guard = guard;
    obstacle_guard.guard_radius_m += obstacle_margin_m;
    const double obstacles = stopping_clearance_m(
        obstacle_guard, dynamics, now, u,
        Span<const MovingBody>(moving_bodies_.begin() + kept_.size(), moving_bodies_.size() - kept_.size()));
    return std::min(agents, obstacles);
  };
  const auto blend = [&](double lambda) {
    DriftInput u = law;
    u.scale(lambda);
    DriftInput b = brake;
    b.scale(1.0 - lambda);
    u.linear_mps2 += b.linear_mps2;
    u.forward_mps2 += b.forward_mps2;
    u.turn_radps2 += b.turn_radps2;
    return u;
  };

  // From the law's input towards braking: the first blend whose stopping plan is clear.
  constexpr std::array<double, 5> kBlends = {1.0, 0.5, 0.25, 0.125, 0.0};
  std::size_t chosen = kBlends.size() - 1;
  for (std::size_t k = report.overflow_stop ? chosen : 0; k < kBlends.size(); ++k) {
    report.stopping_clearance_m = clearance(blend(kBlends[k]));
    if (report.stopping_clearance_m >= 0.0) {
      chosen = k;
      break;
    }
  }
  report.braking = kBlends[chosen] == 0.0;
  report.guard_scale = kBlends[chosen];

  // V = Φ + ½(‖v‖² + ω²) (§4; for the dynamic unicycle v is its forward speed): keep moving
  // towards braking until its charged change is ≤ 0; braking itself is the last resort. The
  // work area holds the reach of a step at max_speed only.
  const bool within_reach = input.velocity.linear_mps.norm() <= limits.max_speed_mps;
  if (mode_ == Mode::coverage && config_.descent_check && within_reach && chosen + 1 < kBlends.size()) {
    const DescentParams params{config_.gains.coverage, config_.gains.collision, config_.radii};
    const double kinetic_now = 0.5 * (input.velocity.linear_mps.squaredNorm() + input.velocity.turn_radps * input.velocity.turn_radps);
    std::size_t k = chosen;
    for (; k + 1 < kBlends.size(); ++k) {
      const MotionState next = predict_state(now, to_command(dynamics, blend(kBlends[k]), body), body, period_s);
      PotentialChange change =
          potential_change(work_, mission_.cost, config_.adf, input.pose, next.pose, barrier_bodies_.view(), params);
      change.first_order = unbounded_change(input.pose, next.pose, unbounded) +
                           0.5 * (next.velocity.linear_mps.squaredNorm() + next.velocity.turn_radps * next.velocity.turn_radps) -
                           kinetic_now;
      refine_if_rising(change, input.pose, next.pose);
      ++report.descent_passes;
      report.descent = change;
      if (change.charged() <= 0.0) break;
    }
    report.descent_scale = kBlends[chosen] > 0.0 ? kBlends[k] / kBlends[chosen] : 0.0;
    chosen = k;
  }
  return to_command(dynamics, blend(kBlends[chosen]), body);
}

void AgentController::refine_if_rising(PotentialChange& change, const Pose& now, const Pose& next) {
  // The coarse charge settles most steps; the refined one costs about a pass per neighbour,
  // so it is tried on at most kMaxRefinedTrials trials of a tick, not on a step whose other
  // terms do not descend (no charge could let it through), and not in the ticks it has to
  // skip after failing to let any trial through (refine_backoff). Leaving it out is always
  // sound.
  if (refine_skip_ticks_ > 0 || refined_trials_ >= kMaxRefinedTrials) return;
  if (!(change.charged() > 0.0) || !(change.interaction > 0.0)) return;
  if (change.own + change.barrier + change.first_order >= 0.0) return;
  ++refined_trials_;
  change.interaction = refined_interaction(work_, mission_.cost, config_.adf, now, next, config_.gains.coverage);
  if (change.charged() <= 0.0) refine_helped_ = true;
}

void AgentController::refine_backoff() {
  // A team bunched so tightly that the refinement lets nothing through stays so for a while:
  // after n such ticks in a row it skips 2ⁿ − 1 ticks (at most kMaxRefineSkipTicks), and the
  // first tick it lets a step through ends the backoff.
  if (refine_skip_ticks_ > 0) {
    --refine_skip_ticks_;
  } else if (refined_trials_ > 0 && !refine_helped_) {
    refine_misses_ = std::min(refine_misses_ + 1, kMaxRefineMisses);
    refine_skip_ticks_ = std::min((std::int32_t{1} << refine_misses_) - 1, kMaxRefineSkipTicks);
  } else if (refine_helped_) {
    refine_misses_ = 0;
  }
  refined_trials_ = 0;
  refine_helped_ = false;
}

double AgentController::limit_to_descent(const Pose& pose, const Vec3& total, const Vec2& unbounded,
                                         Command& command, TickReport& report) {
  // Shorten the step until the charged potential change is ≤ 0. A quadratic model through the
  // linear prediction ∇Φ·Δp and the failed trial picks the next length (kDescentZeroFraction of
  // its zero), so a tick costs one or two extra own-ADF rows passes, not a long halving chain.
  const DescentParams params{config_.gains.coverage, config_.gains.collision, config_.radii};
  double scale = 1.0;
  for (std::int32_t attempt = 0;; ++attempt) {
    const Pose next = predict_pose(pose, command, config_.period_s);
    PotentialChange change =
        potential_change(work_, mission_.cost, config_.adf, pose, next, barrier_bodies_.view(), params);
    change.first_order = unbounded_change(pose, next, unbounded);
    refine_if_rising(change, pose, next);
    ++report.descent_passes;
    report.descent = change;
    if (change.charged() <= 0.0) return scale;
    const Vec3 step(next.x_m - pose.x_m, next.y_m - pose.y_m, wrap_angle_rad(next.theta_rad - pose.theta_rad));
    const double linear = total.dot(step);  // < 0 along a descent direction
    const double curvature = change.charged() - linear;
    double shrink = kMinDescentShrink;
    if (linear < 0.0 && curvature > 0.0 && std::isfinite(curvature)) {
      shrink = std::min(kMaxDescentShrink, std::max(kMinDescentShrink, kDescentZeroFraction * -linear / curvature));
    }
    scale *= shrink;
    if (attempt == kMaxDescentAttempts || scale < kSmallestDescentScale) {
      command.scale(0.0);
      return 0.0;
    }
    command.scale(shrink);
  }
}

Status AgentController::tick(const TickInput& input, TickReport& report) {
  report = TickReport{};
  refine_backoff();
  report.command = Command::stop(config_.dynamics);
  if (!configured_ || !has_mission_ || !task_.ready()) return Status::not_configured;
  if (!is_finite(input.pose) || !std::isfinite(input.time_s)) return Status::not_finite;

  // Estimate: bring Î to now and credit the agent's own pose of the last period.
  last_time_s_ = input.time_s;
  if (is_time_varying(mission_.task.kind)) {
    const Status s = estimate_.advance_to(input.time_s);
    if (!is_ok(s)) return s;
    own_sample_ = CoverageSample{config_.id, input.time_s, config_.period_s, PlacedAdf{config_.adf, input.pose}};
    // The pose this sample ends was evaluated by the last tick's coverage pass: its values are
    // still in the work area (the estimate checks that they are the held pose's).
    EvaluatedAdf held;
    const bool known = last_own_values(held);
    (void)estimate_.add_sample(own_sample_, known ? &held : nullptr);
  }

  sense_neighbours(input, report);
  const Vec2 own = input.pose.position();

  // Decide: weighted sum of the terms' pose gradients, mapped through the dynamics. The work
  // area (d*, σ and the neighbours' coverage around the agent) serves every pass of the tick.
  const PlacedAdf self{config_.adf, input.pose};
  const Span<const float> sigma = weighted_cells_ == 0 ? Span<const float>() : weights();
  const Status prepared = work_.prepare(task_, sigma, self, reach_m(), covering_.view());
  if (!is_ok(prepared)) return prepared;
  const CoverageTerm coverage = coverage_term(work_, mission_.cost, prepare_adf(config_.adf, input.pose));
  const bool switching = is_time_varying(mission_.task.kind);
  if (!switching) mode_ = Mode::coverage;
  Vec3 total = switching ? switch_and_guide(input, coverage.gradient) : config_.gains.coverage * coverage.gradient;
  const Vec2 avoid = collision_gradient(config_.radii, own, nearby_positions_.view());
  total.head<2>() += config_.gains.collision * avoid;
  // Connectivity acts in every mode: a waypoint must not pull an agent out of the graph.
  Vec2 connect = Vec2::Zero();
  if (config_.connectivity.enabled) {
    report.lambda2_estimate = lambda2_.lambda2();
    report.connectivity_links = static_cast<std::uint16_t>(lambda2_.links());
    if (!config_.connectivity.leader) {
      connect = connectivity_gradient(config_.connectivity, report.lambda2_estimate,
                                      lambda2_.lambda2_gradient(input.time_s, own));
    }
    report.connectivity_gradient = connect;
    add_position_term(total, connect, config_.dynamics, input.pose.theta_rad, config_.look_ahead_m);
  }
  // Obstacles repel in every mode.
  const Vec2 repel = sense_obstacles(input, report);
  add_position_term(total, repel, config_.dynamics, input.pose.theta_rad, config_.look_ahead_m);

  if (is_second_order(config_.dynamics)) {
    if (!is_finite(input.velocity)) return Status::not_finite;
    const Command command = decide_with_drift(input, total, connect + repel, report);
    allowed_fraction_ = mode_ == Mode::coverage ? report.guard_scale * report.descent_scale : allowed_fraction_;
    if (mode_ == Mode::coverage) allowed_at_ = own;
    return finish_tick(coverage, total, command, report);
  }

  // A waypoint is a point to reach: a unicycle steers its look-ahead point onto it.
  const Steering steering = mode_ == Mode::waypoint ? Steering::look_ahead : effective_steering();
  Command command = map_gradient_to_command(config_.dynamics, steering,
                                            config_.look_ahead_m, input.pose, total);
  if (config_.law == ControlLaw::cooperative_game) weigh_by_resources(config_.resources, command);
  report.saturation_scale = saturate(config_.limits, command);
  const StepGuardParams guard{guarded_radius_m(config_.radii), config_.period_s, config_.guard_share};
  report.guard_scale = report.overflow_stop ? 0.0 : step_guard_scale(guard, input.pose, command, guarded_.view());
  const StepGuardParams obstacle_guard{guarded_obstacle_radius_m(config_.obstacles.radii), config_.period_s,
                                       config_.guard_share};
  report.obstacle_guard_scale = step_guard_scale(obstacle_guard, input.pose, command, obstacle_bodies_.view());
  report.guard_scale = std::min(report.guard_scale, report.obstacle_guard_scale);
  command.scale(report.guard_scale);

  // Only coverage mode descends ξ; the waypoint law does not, by design.
  if (mode_ == Mode::coverage && config_.descent_check && report.guard_scale > 0.0) {
    report.descent_scale = limit_to_descent(input.pose, total, connect + repel, command, report);
  }
  if (mode_ == Mode::coverage) {
    allowed_fraction_ = report.guard_scale * report.descent_scale;
    allowed_at_ = own;
  }
  return finish_tick(coverage, total, command, report);
}

Status AgentController::finish_tick(const CoverageTerm& coverage, const Vec3& total, const Command& command,
                                    TickReport& report) const {
  report.xi_local = coverage.xi_local;
  report.xi_gradient = coverage.gradient;
  report.total_gradient = total;
  report.neighbours_used = static_cast<std::uint16_t>(coverage.neighbours_overlapping);
  report.neighbours_in_range = static_cast<std::uint16_t>(guarded_.size());
  if (!command.is_finite()) return Status::not_finite;  // report.command is still the stop command
  report.command = command;
  report.mode = mode_;
  report.input_power = input_power(config_.resources, command, config_.body);
  return Status::ok;
}

}  // namespace dfcov::ctrl
