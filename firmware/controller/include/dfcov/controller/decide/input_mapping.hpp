#pragma once
// From a pose-space gradient to a velocity command: u = −gᵀ(∂h/∂x)ᵀ G (2.11), (2.14), where G
// is the weighted sum of every term's ∂Φ/∂p_i. Also input saturation (§4): the whole command is
// scaled by one factor so the descent direction is kept.
#include <cstdint>

#include "dfcov/common/geometry.hpp"
#include "dfcov/common/status.hpp"

namespace dfcov::ctrl {

enum class DynamicsKind : std::uint8_t {
  single_integrator = 0,  // ṗ = u on the whole pose [x, y, θ]: a holonomic base
  unicycle = 1,           // ẋ = v cos θ, ẏ = v sin θ, θ̇ = ω
};

enum class Steering : std::uint8_t {
  automatic = 0,   // look-ahead when the ADF ignores the heading, direct otherwise
  direct = 1,      // [v, ω] = −gᵀ G
  look_ahead = 2,  // steer p̃ = q + l[cos θ, sin θ] with u_p̃ = −G_xy
};

// What the motion layer executes for one period. For a single integrator `velocity_mps` is
// the planar velocity; for a unicycle `forward_mps` is v. Both use `turn_radps` for θ̇.
struct Command {
  DynamicsKind dynamics = DynamicsKind::single_integrator;
  Vec2 velocity_mps = Vec2::Zero();
  double forward_mps = 0.0;
  double turn_radps = 0.0;

  static Command stop(DynamicsKind dynamics) {
    Command c;
    c.dynamics = dynamics;
    return c;
  }
  double linear_speed_mps() const;
  void scale(double factor);
};

struct Limits {
  double max_speed_mps = 1.0;
  double max_turn_radps = 1.0;
};

Status validate(const Limits& limits);

// u = −gᵀ(∂h/∂x)ᵀ G for the given dynamics; `look_ahead_m` > 0 is used only when steering is
// look_ahead.
Command map_gradient_to_command(DynamicsKind dynamics, Steering steering, double look_ahead_m,
                                const Pose& pose, const Vec3& pose_gradient);

// Scales the whole command so |linear speed| ≤ max_speed and |turn| ≤ max_turn.
// Returns the factor applied (1 when nothing was limited).
double saturate(const Limits& limits, Command& command);

}  // namespace dfcov::ctrl
