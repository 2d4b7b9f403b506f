#include "processes/robot_plant.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "processes/wheel_wrench.hpp"

namespace dfcov::sim {

namespace {

// The drives' own limits above the robot's, so the robot's limits are the ones that act.
constexpr double kDriveLimitMargin = 1.25;

}  // namespace

std::string RobotPlant::open(const RobotPlantConfig& config) {
  config_ = config;
  pose_ = config.start;
  clock_s_ = 0.0;
  const std::size_t wheels = drive::wheel_count(config.geometry.kind);
  std::vector<EmulatedAxisConfig> axes;
  for (std::size_t i = 0; i < wheels; ++i) {
    EmulatedAxisConfig axis;
    axis.node_id = static_cast<std::uint8_t>(i + 1);
    axis.motor.vel_limit_revps = kDriveLimitMargin * config.max_wheel_revps;
    if (config.torque_mode) {
      TorqueMotorParams& m = axis.torque_motor;
      m.torque_limit_nm = kDriveLimitMargin * config.max_wheel_torque_nm;
      // The wheels' and rotors' inertia and friction are lumped into the body (the scenario's
      // `plant`): the rotor's own model only fills the inside of a sub-step, after which its
      // motion is set from the body's. Its inertia is the body's mass as one wheel carries it,
      // m·r²/n, which is what the drive's velocity loop (the hold and the brake) pushes against:
      // EmulatedAxis::applied_torque_nm() of velocity control is that inertia times the loop's
      // acceleration.
      const double r = config.geometry.wheel_radius_m;
      m.inertia_kgm2 = config.plant.mass_kg * r * r / static_cast<double>(wheels);
      m.viscous_nm_per_radps = 0.0;
      m.coulomb_nm = 0.0;
    }
    axes.push_back(axis);
  }
  if (const Status s = bank_.configure(Span<const EmulatedAxisConfig>(axes.data(), axes.size())); !is_ok(s)) {
    return std::string("drive configuration refused: ") + status_name(s);
  }
  if (config.torque_mode) {
    body_.pose = config.start;
    body_.velocity_mps = config.start_velocity.linear_mps;
    body_.turn_radps = config.start_velocity.turn_radps;
    wheel_position_rev_ = {};
    wheel_revps_ = {};
    set_wheel_motion(0.0);
  }
  if (const Status s = bus_.open(config.interface_name.c_str(), {}); !is_ok(s)) {
    return "cannot open " + config.interface_name + ": " + status_name(s) + " (errno " +
           std::to_string(bus_.last_errno()) + ")";
  }
  // Commands act at the step they are read in (simulated time): their wall-clock age is unused.
  bus_.measure_ages(false);
  // Power-up at t = 0: the first heartbeats are due one period later.
  (void)bank_.advance(0.0, sink_);
  sink_.release();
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
    if (config_.torque_mode) {
      // The torques of the sub-step's start move the body; the drives then run to its end (their
      // frames due on the way report their own rotor's motion from the body's state at the
      // start, one sub-step at most) and are set onto the body's wheels at the end.
      integrate_body(step_s);
      clock_s_ += step_s;
      (void)bank_.advance(clock_s_, sink_);
      set_wheel_motion(step_s);
    } else {
      // The wheels turn at the velocity of the sub-step's start; the drives then catch up to its end.
      integrate(step_s);
      clock_s_ += step_s;
      (void)bank_.advance(clock_s_, sink_);
    }
  }
  sink_.release();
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

void RobotPlant::integrate_body(double dt_s) {
  drive::WheelValues axis_nm{};
  for (std::size_t i = 0; i < bank_.axis_count(); ++i) {
    // The current limit bounds the velocity loop's torque (hold, brake) as it does torque control's.
    const double limit_nm = bank_.axis(i).torque_motor().params().torque_limit_nm;
    axis_nm[i] = std::clamp(bank_.axis(i).applied_torque_nm(), -limit_nm, limit_nm);
    peak_wheel_torque_nm_ = std::max(peak_wheel_torque_nm_, std::fabs(axis_nm[i]));
    const EmulatedAxis& axis = bank_.axis(i);
    if (axis.control_mode() == can::kControlModeTorque && axis.axis_state() == can::kAxisStateClosedLoop) {
      torque_control_s_[i] += dt_s;
    }
  }
  const drive::BodyWrench w =
      body_wrench_from_wheel_torques(config_.geometry, drive::apply_mounting_signs(config_.geometry, axis_nm));
  ctrl::Command command = ctrl::Command::stop(config_.dynamics);
  command.torque_nm = w.tau_nm;
  if (config_.dynamics == ctrl::DynamicsKind::double_integrator) {
    // Body frame to world at the sub-step's start (the body turns ω·dt, ~1e-3 rad, within it).
    const double c = std::cos(body_.pose.theta_rad);
    const double s = std::sin(body_.pose.theta_rad);
    command.force_n = Vec2(c * w.fx_n - s * w.fy_n, s * w.fx_n + c * w.fy_n);
  } else {
    command.forward_force_n = w.fx_n;
  }
  body_ = integrate_drift(body_, command, config_.plant, dt_s, dt_s);
}

void RobotPlant::set_wheel_motion(double dt_s) {
  const double c = std::cos(body_.pose.theta_rad);
  const double s = std::sin(body_.pose.theta_rad);
  drive::BodyVelocity v;
  v.vx_mps = c * body_.velocity_mps.x() + s * body_.velocity_mps.y();
  // A differential base has no side slip: the plant keeps its velocity along the heading.
  v.vy_mps = config_.geometry.kind == drive::BaseKind::differential
                 ? 0.0
                 : -s * body_.velocity_mps.x() + c * body_.velocity_mps.y();
  v.omega_radps = body_.turn_radps;
  drive::WheelValues wheels_revps{};
  if (!is_ok(drive::wheel_speeds_from_body(config_.geometry, v, wheels_revps))) return;
  for (std::size_t i = 0; i < bank_.axis_count(); ++i) {
    wheel_position_rev_[i] += 0.5 * (wheel_revps_[i] + wheels_revps[i]) * dt_s;
  }
  wheel_revps_ = wheels_revps;
  const drive::WheelValues axis_rev = drive::apply_mounting_signs(config_.geometry, wheel_position_rev_);
  const drive::WheelValues axis_revps = drive::apply_mounting_signs(config_.geometry, wheels_revps);
  for (std::size_t i = 0; i < bank_.axis_count(); ++i) (void)bank_.set_motion(i, axis_rev[i], axis_revps[i]);
}

}  // namespace dfcov::sim
