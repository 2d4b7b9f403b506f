#include "processes/robot_plant.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace dfcov::sim {

std::string RobotPlant::open(const RobotPlantConfig& config) {
  config_ = config;
  pose_ = config.start;
  clock_s_ = 0.0;
  std::vector<EmulatedAxisConfig> axes;
  for (std::size_t i = 0; i < drive::wheel_count(config.geometry.kind); ++i) {
    EmulatedAxisConfig axis;
    axis.node_id = static_cast<std::uint8_t>(i + 1);
    // The drive's own limit above the robot's, so the robot's limit is the one that acts.
    axis.motor.vel_limit_revps = 1.25 * config.max_wheel_revps;
    axes.push_back(axis);
  }
  if (const Status s = bank_.configure(Span<const EmulatedAxisConfig>(axes.data(), axes.size())); !is_ok(s)) {
    return std::string("drive configuration refused: ") + status_name(s);
  }
  if (const Status s = bus_.open(config.interface_name.c_str(), {}); !is_ok(s)) {
    return "cannot open " + config.interface_name + ": " + status_name(s) + " (errno " +
           std::to_string(bus_.last_errno()) + ")";
  }
  // Commands act at the step they are read in (simulated time): their wall-clock age is unused.
  bus_.measure_ages(false);
  // Power-up at t = 0: the first heartbeats are due one period later.
  (void)bank_.advance(0.0, sink_);
  return {};
}

std::size_t RobotPlant::receive_commands(double now_s) {
  std::size_t n = 0;
  can_bus::ReceivedFrame received;
  while (bus_.receive(received) == can_bus::ReceiveOutcome::frame) {
    (void)bank_.on_frame(received.frame, now_s);
    ++n;
  }
  return n;
}

void RobotPlant::advance(double until_s) {
  const double dt_s = config_.substep_s;
  while (clock_s_ < until_s - 1e-9) {
    const double step_s = std::min(dt_s, until_s - clock_s_);
    // The wheels turn at the velocity of the sub-step's start; the drives then catch up to its end.
    integrate(step_s);
    clock_s_ += step_s;
    (void)bank_.advance(clock_s_, sink_);
  }
  bus_.flush();
}

void RobotPlant::integrate(double dt_s) {
  const auto axis_revps = bank_.velocities_revps();
  drive::WheelValues wheels{};
  for (std::size_t i = 0; i < wheels.size(); ++i) wheels[i] = axis_revps[i];
  wheels = drive::apply_mounting_signs(config_.geometry, wheels);
  drive::BodyVelocity body;
  if (!is_ok(drive::body_from_wheel_speeds(config_.geometry, wheels, body))) return;
  // Body velocity held over the sub-step, rotated at the mid-step heading.
  const double mid_theta = pose_.theta_rad + 0.5 * body.omega_radps * dt_s;
  const double c = std::cos(mid_theta);
  const double s = std::sin(mid_theta);
  pose_.x_m += (c * body.vx_mps - s * body.vy_mps) * dt_s;
  pose_.y_m += (s * body.vx_mps + c * body.vy_mps) * dt_s;
  pose_.theta_rad = wrap_angle_rad(pose_.theta_rad + body.omega_radps * dt_s);
}

}  // namespace dfcov::sim
