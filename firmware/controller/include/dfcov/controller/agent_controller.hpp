#pragma once
// One agent's controller: the whole decentralised DF law of a tick, from what the agent senses
// to the command it sends to its motion layer. Pure computation: no I/O, no clock, no heap.
// Every array is sized at compile time (capacity.hpp), so the object can live in static
// storage on a board; it is large (its maps), so do not put it on a small stack.
#include <array>
#include <cstdint>

#include "dfcov/common/fixed_vector.hpp"
#include "dfcov/common/grid.hpp"
#include "dfcov/controller/adf/adf.hpp"
#include "dfcov/controller/capacity.hpp"
#include "dfcov/controller/connect/connectivity_params.hpp"
#include "dfcov/controller/connect/lambda2_estimator.hpp"
#include "dfcov/controller/decide/braking_guard.hpp"
#include "dfcov/controller/decide/collision_term.hpp"
#include "dfcov/controller/decide/coverage_term.hpp"
#include "dfcov/controller/decide/descent_check.hpp"
#include "dfcov/controller/decide/work_area.hpp"
#include "dfcov/controller/decide/input_mapping.hpp"
#include "dfcov/controller/decide/obstacle_term.hpp"
#include "dfcov/controller/decide/resource_weights.hpp"
#include "dfcov/controller/decide/second_order.hpp"
#include "dfcov/controller/decide/step_guard.hpp"
#include "dfcov/controller/decide/switching_policy.hpp"
#include "dfcov/controller/decide/waypoint_search.hpp"
#include "dfcov/controller/decide/waypoint_term.hpp"
#include "dfcov/controller/estimate/coverage_estimate.hpp"
#include "dfcov/controller/sense/obstacle_memory.hpp"
#include "dfcov/controller/task/cost.hpp"
#include "dfcov/controller/task/task_field.hpp"

namespace dfcov::ctrl {

struct Gains {
  double coverage = 1.0;   // β
  double collision = 1.0;  // γ
  double waypoint = 1.0;   // α
};

// Obstacles the agent senses itself (thesis Ch. 3; docs/framework.md §13).
struct ObstacleParams {
  ObstacleRadii radii{};         // r_o, R_o
  double gain = 1.0;             // γ_o
  double speed_bound_mps = 0.0;  // no obstacle moves faster: the guard's assumption
  ObstacleMemoryParams memory{};
};

Status validate(const ObstacleParams& params);

struct AgentConfig {
  std::uint16_t id = 0;
  AdfParams adf{};
  DynamicsKind dynamics = DynamicsKind::single_integrator;
  Steering steering = Steering::automatic;
  double look_ahead_m = 0.5;
  Limits limits{};
  Gains gains{};
  // Second-order dynamics only (docs/framework.md §14): the base's model and the §4 gains.
  BodyParams body{};
  DriftGains drift{};
  // The cooperative game (docs/framework.md §15). R also weighs the energy every tick reports.
  ControlLaw law = ControlLaw::gradient;
  ResourceWeights resources{};
  CollisionRadii radii{};
  double period_s = 0.05;
  double guard_share = 0.45;
  // The discrete-time descent check (docs/framework.md §9.2). Off only to measure what it
  // costs: without it ξ may rise.
  bool descent_check = true;
  SwitchingParams switching{};  // used by effective and persistent tasks
  ConnectivityParams connectivity{};  // docs/framework.md §12; off unless enabled
  ObstacleParams obstacles{};          // docs/framework.md §13; acts once scans arrive
};

Status validate(const AgentConfig& config);

// The largest max_speed_mps the discrete-time safety guard can honour with this period, share
// and radii (validate rejects faster agents): share·(R − r_guard)/T with r_guard = r + 0.02(R − r),
// and the same for obstacles less their speed bound, share·(R_o − r_guard,o)/T − v_o. For a
// second-order agent, the speed from which a body first sensed at R (coming on at the agent's own
// top speed) or an obstacle at R_o (at its bound) can still be stopped short of.
double max_safe_speed_mps(const AgentConfig& config);

struct Mission {
  TaskSpec task{};
  CostParams cost{};
};

// What the agent knows of another agent this tick (from proximity sensing or broadcasts).
struct NeighbourState {
  std::uint16_t id = 0;
  PlacedAdf adf{};  // the neighbour's ADF parameters at its latest pose
  // False for a body that is sensed but does not cover (a dead robot): it is avoided, but it
  // adds nothing to the partial cTDF.
  bool covering = true;
  // How old the pose is (0: measured at this tick's instant). The guards assume the
  // neighbour may have moved age_s·limits.max_speed_mps since.
  double age_s = 0.0;
  Limits limits{};  // the neighbour's own speed and turn limits
};

struct TickInput {
  double time_s = 0.0;
  Pose pose{};
  Span<const NeighbourState> neighbours{};
  Velocity velocity{};  // world frame; read by second-order dynamics only
};

struct TickReport {
  Command command{};
  Mode mode = Mode::stopped;
  double xi_local = 0.0;
  Vec3 xi_gradient = Vec3::Zero();     // ∂ξ/∂p_i
  Vec3 total_gradient = Vec3::Zero();  // β ∂ξ/∂p_i + γ ∂v/∂p_i
  double saturation_scale = 1.0;
  double guard_scale = 1.0;
  double descent_scale = 1.0;  // the part of the step the descent check kept (0: waits)
  std::uint8_t descent_passes = 0;  // evaluations of the charged potential change this tick
  PotentialChange descent{};        // the last one evaluated
  std::uint16_t neighbours_used = 0;      // windows overlapping: entered the partial cTDF
  std::uint16_t neighbours_in_range = 0;  // within R (lower-bound distance): guarded and avoided
  std::uint16_t neighbours_rejected = 0;  // non-finite, invalid, duplicate or own id: ignored
  // More neighbours than kMaxNeighbours: the nearest were kept and this many dropped. If one
  // of the dropped could be within R, the agent stops for this tick (overflow_stop).
  std::uint16_t neighbours_dropped = 0;
  bool overflow_stop = false;
  // Connectivity (when enabled): the estimate used this tick, the neighbours whose estimator
  // state took part in the last round, and the term's position gradient added to the total
  // (zero for a leader).
  double lambda2_estimate = 0.0;
  std::uint16_t connectivity_links = 0;
  Vec2 connectivity_gradient = Vec2::Zero();
  // Obstacles: the remembered points near enough to act this tick, the nearest one's
  // distance (+inf with none) and the part of the step the obstacle guard allowed.
  std::uint16_t obstacle_points_used = 0;
  double nearest_obstacle_m = 0.0;
  double obstacle_guard_scale = 1.0;
  // Second-order dynamics: the stopping plan's smallest clearance (+inf with no bodies) and
  // whether the agent is braking because no blend of the law's input kept a way to stop.
  double stopping_clearance_m = 0.0;
  bool braking = false;
  // uᵀRu of the command sent (docs/framework.md §15): E_i is its integral over time.
  double input_power = 0.0;
};

class AgentController {
 public:
  Status configure(const AgentConfig& config, const GridSpec& grid);
  // A mission replaces the current one at once.
  Status set_mission(const Mission& mission);
  // Values of a raster density, one per cell, after a mission with DensitySource::raster.
  Status set_density_raster(Span<const float> values);
  // σ(q): 0 marks a cell that must not be covered (an obstacle).
  Status set_cell_weight(std::size_t cell, float weight);
  Status move_target(std::size_t index, double x_m, double y_m);

  // Messages of the time-varying tasks (effective, persistent). The link layer builds samples
  // from neighbours' pose broadcasts and their ADF parameters; tiles arrive as sent.
  // `held`, when given, may hold the sender's own ADF as its coverage pass evaluated it for the
  // pose this sample ends (the simulator's shortcut: see EvaluatedAdf); the estimate checks it.
  SampleOutcome receive_sample(const CoverageSample& sample, const EvaluatedAdf* held = nullptr);
  Status receive_claim(const WaypointClaim& claim);
  // This agent's waypoint as of its last tick, to broadcast.
  WaypointClaim own_claim() const;
  Mode mode() const { return mode_; }
  Status receive_tile(const CoverageTile& tile);
  // This agent's pose sample of its last tick, to broadcast.
  const CoverageSample& own_sample() const { return own_sample_; }
  // The own ADF at the pose of own_sample(), as the last tick's coverage pass evaluated it;
  // false when that pass kept no values (its window did not fit). `out` points into the
  // controller, valid until the next tick.
  bool last_own_values(EvaluatedAdf& out) const;
  // The next tile of its estimate to broadcast (round robin over the map).
  Status next_tile(CoverageTile& tile);
  const CoverageEstimate& estimate() const { return estimate_; }

  // Connectivity (docs/framework.md §12). Per control period the caller runs
  // config.connectivity.rounds_per_period rounds, each: hand over the neighbours' messages
  // that arrived (receive_connectivity), run connectivity_round, broadcast
  // connectivity_message(). The tick uses the estimate of the last round. not_configured
  // when connectivity is disabled.
  Status receive_connectivity(const ConnectivityMessage& message);
  Status connectivity_round(double time_s, const Pose& pose);
  ConnectivityMessage connectivity_message() const;
  double lambda2_estimate() const { return lambda2_.lambda2(); }

  // A sweep of the agent's proximity sensor (docs/framework.md §13): its returns join the
  // obstacle memory, and cells it has seen occupied get σ = 0. A bad scan is refused whole.
  Status receive_scan(const ProximityScan& scan);
  const ObstacleMemory& obstacle_memory() const { return obstacles_; }

  // Computes the command for the coming period. On bad input it returns the error and a stop
  // command in `report`, so the caller can always send report.command.
  Status tick(const TickInput& input, TickReport& report);

  const AgentConfig& config() const { return config_; }
  const TaskField& task() const { return task_; }
  Span<const float> weights() const { return Span<const float>(weights_.data(), grid_.cell_count()); }

 private:
  Steering effective_steering() const;
  double reach_m() const { return config_.limits.max_speed_mps * config_.period_s; }
  // Fills the tick's neighbour scratch (cTDF candidates, guarded and barrier bodies), keeping
  // the nearest when there are more than the capacity; counts rejections and drops.
  void sense_neighbours(const TickInput& input, TickReport& report);
  // A trial step whose coarse charged change is > 0 gets the refined charge (descent_check.hpp).
  void refine_if_rising(PotentialChange& change, const Pose& now, const Pose& next);
  // At the start of a tick: how the last tick's refinements went sets this tick's.
  void refine_backoff();
  // Discrete-time descent (descent_check.hpp): shortens `command` until the agent's charged
  // potential change is ≤ 0; returns the factor applied (0: the agent waits this tick).
  // `unbounded`: the position gradient of the terms the check can only predict to first order
  // (connectivity, obstacles).
  double limit_to_descent(const Pose& pose, const Vec3& total, const Vec2& unbounded, Command& command,
                          TickReport& report);
  // The obstacle barrier's position gradient (γ_o included) and the obstacle guard's bodies.
  Vec2 sense_obstacles(const TickInput& input, TickReport& report);
  // Second-order dynamics: the §4 law (or the backstepped one), saturated, then blended towards
  // braking until the stopping plan is clear and V = Φ + ½‖v‖² cannot rise (docs/framework.md §14).
  Command decide_with_drift(const TickInput& input, const Vec3& total, const Vec2& unbounded, TickReport& report);
  // Fills the report's common part and hands over the command (the stop command if not finite).
  Status finish_tick(const CoverageTerm& coverage, const Vec3& total, const Command& command,
                     TickReport& report) const;
  // The first-order part of the charged change (connectivity, obstacles) for a step to `next`.
  double unbounded_change(const Pose& pose, const Pose& next, const Vec2& unbounded) const;
  // Applies the switching policy; returns the pose gradient of the mode's own control term.
  Vec3 switch_and_guide(const TickInput& input, const Vec3& coverage_gradient);

  AgentConfig config_{};
  GridSpec grid_{};
  Mission mission_{};
  bool configured_ = false;
  bool has_mission_ = false;
  double penalty_curvature_ = 0.0;  // bound of f'' for the descent check
  TaskField task_{};
  CoverageEstimate estimate_{};
  CoverageSample own_sample_{};
  std::int32_t next_tile_index_ = 0;
  Mode mode_ = Mode::coverage;
  Vec2 waypoint_ = Vec2::Zero();
  double last_search_s_ = 0.0;
  double last_time_s_ = 0.0;
  // refine_if_rising: trials refined in this tick, whether one got through, and the backoff.
  std::int32_t refined_trials_ = 0;
  bool refine_helped_ = false;
  std::int32_t refine_misses_ = 0;
  std::int32_t refine_skip_ticks_ = 0;
  // The part of the law's step the guards let through last tick: the stall test of the
  // switching policy reads the motion actually allowed, not the raw gradient.
  double allowed_fraction_ = 1.0;
  Vec2 allowed_at_ = Vec2::Zero();  // where it was measured
  FixedVector<WaypointClaim, kMaxNeighbours> claims_{};
  FixedVector<Vec2, kMaxNeighbours> claimed_points_{};
  alignas(kHotBufferAlign) std::array<float, kMaxMapCells> weights_{};
  // Cells of weights_ other than 1. While there are none the tick hands the work area no σ map,
  // and it runs its unit-weight kernels without scanning its block. set_weight keeps the count.
  std::size_t weighted_cells_ = 0;
  void set_weight(std::size_t cell, float weight);
  // Scratch of one tick, kept as members so a tick touches no stack arrays of unknown size.
  struct KeptNeighbour {
    NeighbourState state{};
    double lower_distance_m = 0.0;  // distance seen minus how far it may have moved since
  };
  FixedVector<KeptNeighbour, kMaxNeighbours> kept_{};
  FixedVector<CoveringNeighbour, kMaxNeighbours> covering_{};
  FixedVector<GuardBody, kMaxNeighbours> guarded_{};
  FixedVector<Vec2, kMaxNeighbours> nearby_positions_{};
  FixedVector<Vec2, kMaxNeighbours> barrier_bodies_{};  // within R + 2·reach: the descent check's barrier
  WorkArea work_{};
  WaypointSearch waypoint_search_{};
  Lambda2Estimator lambda2_{};
  ObstacleMemory obstacles_{};
  FixedVector<Vec2, kMaxObstaclePoints> obstacle_positions_{};
  FixedVector<ObstaclePoint, kMaxObstaclePoints> obstacle_points_{};
  FixedVector<GuardBody, kMaxObstaclePoints> obstacle_bodies_{};
  double last_round_s_ = 0.0;
  Vec2 last_round_position_ = Vec2::Zero();
  FixedVector<MovingBody, kMaxNeighbours + kMaxObstaclePoints> moving_bodies_{};
  // The dynamic unicycle's kinematic command of the last tick: its rate feeds the backstepping.
  Command last_wanted_{};
  double last_wanted_s_ = 0.0;
  bool has_last_wanted_ = false;
};

}  // namespace dfcov::ctrl
