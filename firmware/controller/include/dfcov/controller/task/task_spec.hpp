#pragma once
// What the team is asked to do: the Task Descriptor Function d* of docs/framework.md §3.
// Time-varying tasks (effective, persistent coverage) read d* from the agent's coverage
// estimate instead of from the mission, through the same TaskField::desired call.
#include <cstdint>

#include "dfcov/common/fixed_vector.hpp"
#include "dfcov/controller/adf/adf_params.hpp"
#include "dfcov/controller/capacity.hpp"

namespace dfcov::ctrl {

enum class TaskKind : std::uint8_t {
  uniform = 0,            // d* = level > 0
  static_density = 1,     // d*(q) from a formula or a raster, fixed in time
  target_assignment = 2,  // d*(q) = Σ_j d_j(q_wj, q) (1.14)
  effective = 3,          // d* = max(0, C* − I(t, q)), I = ∫ d dτ (1.10)–(1.11)
  persistent = 4,         // d* = max(0, C* − I), İ = δI + d with δ < 0 (1.12)–(1.13)
};

// True for the tasks whose d* follows the attained coverage I.
constexpr bool is_time_varying(TaskKind kind) {
  return kind == TaskKind::effective || kind == TaskKind::persistent;
}

enum class DensitySource : std::uint8_t {
  sinusoid = 0,  // offset + amplitude·(sin(k(x + y)) + cos(k(x − y))), (1.35) by default
  raster = 1,    // one value per map cell, given by the mission
};

// (1.35) is ½(sin(0.3(x + y)) + cos(0.3(x − y))) + 1.
struct SinusoidDensity {
  double amplitude = 0.5;
  double wavenumber_per_m = 0.3;
  double offset = 1.0;
};

// A target is described by a descriptor of the same family as the agents' ADFs.
struct Target {
  double x_m = 0.0;
  double y_m = 0.0;
  AdfParams descriptor{};
};

struct TaskSpec {
  TaskKind kind = TaskKind::uniform;
  double uniform_level = 1.0;
  DensitySource density_source = DensitySource::sinusoid;
  SinusoidDensity sinusoid{};
  FixedVector<Target, kMaxTargets> targets{};
  double required_coverage = 1.0;  // C* of effective and persistent coverage, > 0
  double decay_rate_per_s = 0.0;   // δ of persistent coverage, < 0 (effective: 0)
};

Status validate(const TaskSpec& task);

}  // namespace dfcov::ctrl
