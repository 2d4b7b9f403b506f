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
#include "dfcov/controller/decide/collision_term.hpp"
#include "dfcov/controller/decide/input_mapping.hpp"
#include "dfcov/controller/decide/step_guard.hpp"
#include "dfcov/controller/task/cost.hpp"
#include "dfcov/controller/task/task_field.hpp"

namespace dfcov::ctrl {

struct Gains {
  double coverage = 1.0;   // β
  double collision = 1.0;  // γ
};

struct AgentConfig {
  std::uint16_t id = 0;
  AdfParams adf{};
  DynamicsKind dynamics = DynamicsKind::single_integrator;
  Steering steering = Steering::automatic;
  double look_ahead_m = 0.5;
  Limits limits{};
  Gains gains{};
  CollisionRadii radii{};
  double period_s = 0.05;
  double guard_share = 0.45;
};

Status validate(const AgentConfig& config);

// The largest max_speed_mps the discrete-time safety guard can honour with this period, share
// and radii (validate rejects faster agents): share·(R − r_guard)/T with r_guard = r + 0.02(R − r).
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
};

enum class Mode : std::uint8_t {
  coverage = 0,  // descending ξ
  stopped = 1,   // no usable input or no mission: commands zero
};

struct TickInput {
  double time_s = 0.0;
  Pose pose{};
  Span<const NeighbourState> neighbours{};
};

struct TickReport {
  Command command{};
  Mode mode = Mode::stopped;
  double xi_local = 0.0;
  Vec3 xi_gradient = Vec3::Zero();     // ∂ξ/∂p_i
  Vec3 total_gradient = Vec3::Zero();  // β ∂ξ/∂p_i + γ ∂v/∂p_i
  double saturation_scale = 1.0;
  double guard_scale = 1.0;
  double descent_scale = 1.0;  // halvings of the step taken so the own potential does not rise
  std::uint16_t neighbours_used = 0;      // windows overlapping: entered the partial cTDF
  std::uint16_t neighbours_in_range = 0;  // within R: entered collision avoidance
  std::uint16_t neighbours_rejected = 0;  // non-finite, duplicate or own id: ignored
};

class AgentController {
 public:
  Status configure(const AgentConfig& config, const GridSpec& grid);
  // A new mission replaces the current one at once.
  Status set_mission(const Mission& mission);
  // Values of a raster density, one per cell, after a mission with DensitySource::raster.
  Status set_density_raster(Span<const float> values);
  // σ(q): 0 marks a cell that must not be covered (an obstacle).
  Status set_cell_weight(std::size_t cell, float weight);
  Status move_target(std::size_t index, double x_m, double y_m);

  // Computes the command for the coming period. On bad input it returns the error and a stop
  // command in `report`, so the caller can always send report.command.
  Status tick(const TickInput& input, TickReport& report);

  const AgentConfig& config() const { return config_; }
  const TaskField& task() const { return task_; }
  Span<const float> weights() const { return Span<const float>(weights_.data(), grid_.cell_count()); }

 private:
  Steering effective_steering() const;

  AgentConfig config_{};
  GridSpec grid_{};
  Mission mission_{};
  bool configured_ = false;
  bool has_mission_ = false;
  double penalty_curvature_ = 0.0;  // bound of f'' for the descent check
  TaskField task_{};
  std::array<float, kMaxMapCells> weights_{};
  // Scratch of one tick, kept as members so a tick touches no stack arrays of unknown size.
  FixedVector<PlacedAdf, kMaxNeighbours> overlap_candidates_{};
  FixedVector<Vec2, kMaxNeighbours> nearby_positions_{};
  FixedVector<std::uint16_t, kMaxNeighbours> accepted_ids_{};
};

}  // namespace dfcov::ctrl
