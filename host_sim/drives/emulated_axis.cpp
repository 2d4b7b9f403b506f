// Configuration, time keeping and the command handling of an emulated axis. What it
// transmits is in axis_transmit.cpp.
#include <algorithm>
#include <cmath>
#include <limits>

#include "dfcov/common/geometry.hpp"
#include "drives/emulated_axis.hpp"

namespace dfcov::sim {

namespace {

constexpr double kMinPeriod_s = 1e-4;  // bounds the frames one step can owe

Status validate_period(double period_s) {
  if (!std::isfinite(period_s)) return Status::not_finite;
  return period_s >= kMinPeriod_s ? Status::ok : Status::invalid_argument;
}

// A period that may be 0: off.
Status validate_optional_period(double period_s) { return period_s == 0.0 ? Status::ok : validate_period(period_s); }

constexpr double kNever_s = std::numeric_limits<double>::infinity();

// The next instant of a periodic frame, or never when its period is 0 (off).
double next_due_s(double origin_s, std::uint64_t done, double period_s) {
  return period_s > 0.0 ? origin_s + static_cast<double>(done + 1) * period_s : kNever_s;
}

}  // namespace

Status validate(const EmulatedAxisConfig& c) {
  if (c.node_id > can::kMaxNodeId) return Status::out_of_range;
  for (const double period_s : {c.heartbeat_period_s, c.encoder_period_s}) {
    const Status status = validate_period(period_s);
    if (!is_ok(status)) return status;
  }
  if (std::isnan(c.watchdog_timeout_s)) return Status::not_finite;
  if (!(c.watchdog_timeout_s >= 0.0)) return Status::invalid_argument;
  if (c.watchdog_timeout_endpoint == c.enable_watchdog_endpoint) return Status::invalid_argument;
  for (const double period_s : {c.iq_period_s, c.torques_period_s}) {
    const Status status = validate_optional_period(period_s);
    if (!is_ok(status)) return status;
  }
  if (!std::isfinite(c.flood_period_s)) return Status::not_finite;
  if (!(c.flood_period_s >= 1e-5) || c.flood_can_id < -1 || c.flood_can_id > 0x7FF) return Status::invalid_argument;
  const Status torque = validate(c.torque_motor);
  if (!is_ok(torque)) return torque;
  return validate(c.motor);
}

Status EmulatedAxis::configure(const EmulatedAxisConfig& config) {
  const Status status = validate(config);
  if (!is_ok(status)) return status;
  *this = EmulatedAxis{};
  config_ = config;
  watchdog_enabled_ = config.watchdog_enabled;
  watchdog_timeout_s_ = config.watchdog_timeout_s;
  (void)motor_.configure(config.motor);  // validated above
  (void)torque_motor_.configure(config.torque_motor);
  configured_ = true;
  return Status::ok;
}

bool EmulatedAxis::addresses(const can::Frame& frame) const {
  return configured_ && frame.id <= 0x7FF && can::node_of(frame) == config_.node_id;
}

double EmulatedAxis::velocity_revps() const {
  return torque_controlled() ? torque_motor_.velocity_revps() : motor_.velocity_revps();
}
double EmulatedAxis::position_rev() const {
  return torque_controlled() ? torque_motor_.position_rev() : motor_.position_rev();
}

double EmulatedAxis::applied_torque_nm() const {
  if (torque_controlled()) return torque_motor_.applied_torque_nm();
  if (axis_state_ != can::kAxisStateClosedLoop) return 0.0;
  // The velocity loop's acceleration (MotorModel's law) on the rotor and its load.
  const MotorParams& p = motor_.params();
  const double accel_revps2 =
      std::clamp((motor_.target_revps() - motor_.velocity_revps()) / p.tau_s, -p.accel_limit_revps2, p.accel_limit_revps2);
  return torque_motor_.params().inertia_kgm2 * 2.0 * kPi * accel_revps2;
}

void EmulatedAxis::set_motion(double position_rev, double velocity_revps) {
  motor_.set_motion(position_rev, velocity_revps);
  torque_motor_.set_motion(position_rev, velocity_revps);
}

void EmulatedAxis::step_mechanics(double dt_s) {
  if (torque_controlled()) {
    torque_motor_.step(dt_s);
  } else {
    motor_.step(dt_s);
  }
}

AxisCounters EmulatedAxis::counters() const {
  AxisCounters out = counters_;
  out.frames_dropped = pending_.dropped();
  return out;
}

// ---- time ----

Status EmulatedAxis::catch_up(double now_s, FrameSink& sink, double& at_s) {
  if (!configured_) return Status::not_configured;
  if (!std::isfinite(now_s)) return Status::not_finite;
  if (!started_) {
    started_ = true;
    origin_s_ = clock_s_ = last_command_s_ = now_s;
  }
  at_s = std::max(now_s, clock_s_);
  run_until(at_s, sink);
  return Status::ok;
}

void EmulatedAxis::run_until(double t_s, FrameSink& sink) {
  for (;;) {
    const double heartbeat_s = next_due_s(origin_s_, heartbeats_due_, config_.heartbeat_period_s);
    const double encoder_s = next_due_s(origin_s_, encoders_due_, config_.encoder_period_s);
    const double iq_s = next_due_s(origin_s_, iq_due_, config_.iq_period_s);
    const double torques_s = next_due_s(origin_s_, torques_due_, config_.torques_period_s);
    const double watchdog_s = axis_state_ == can::kAxisStateClosedLoop && watchdog_enabled_
                                  ? last_command_s_ + watchdog_timeout_s_
                                  : kNever_s;
    const double flood_s = fault_ == DriveFault::flood
                               ? flood_origin_s_ + static_cast<double>(flood_sent_) * config_.flood_period_s
                               : kNever_s;
    const double next_s =
        std::max(clock_s_, std::min({heartbeat_s, encoder_s, iq_s, torques_s, watchdog_s, flood_s}));
    if (next_s > t_s) break;
    step_mechanics(next_s - clock_s_);
    clock_s_ = next_s;
    // At a common instant the trip comes first, so that instant's heartbeat reports it.
    if (watchdog_s <= next_s) {
      axis_error_ |= kAxisErrorWatchdogTimerExpired;
      go_idle();
      ++counters_.watchdog_trips;
    }
    if (heartbeat_s <= next_s) {
      emit_heartbeat(sink, next_s);
      ++heartbeats_due_;
    }
    if (encoder_s <= next_s) {
      emit_encoder(sink, next_s);
      ++encoders_due_;
    }
    if (iq_s <= next_s) {
      emit_readback(sink, next_s, can::CommandId::get_iq);
      ++iq_due_;
    }
    if (torques_s <= next_s) {
      emit_readback(sink, next_s, can::CommandId::get_torques);
      ++torques_due_;
    }
    if (flood_s <= next_s) {
      emit_flood(sink, next_s);
      ++flood_sent_;
    }
  }
  step_mechanics(t_s - clock_s_);
  clock_s_ = std::max(clock_s_, t_s);
}

Status EmulatedAxis::advance(double now_s, FrameSink& sink) {
  if (!configured_) return Status::not_configured;
  if (!std::isfinite(now_s)) return Status::not_finite;
  for (const TimedFrame& queued : pending_) sink.send(queued.frame, queued.at_s);
  pending_.clear();
  if (started_ && now_s < clock_s_) return Status::invalid_argument;
  double at_s = 0.0;
  return catch_up(now_s, sink, at_s);
}

Status EmulatedAxis::inject(DriveFault fault, double now_s) {
  if (static_cast<std::uint8_t>(fault) >= kDriveFaultCount) return Status::invalid_argument;
  double at_s = 0.0;
  const Status status = catch_up(now_s, pending_, at_s);
  if (!is_ok(status)) return status;
  if (fault == DriveFault::flood && fault_ != DriveFault::flood) {
    flood_origin_s_ = at_s;  // the first frame at once
    flood_sent_ = 0;
  }
  fault_ = fault;
  if (fault == DriveFault::error) {
    axis_error_ |= kAxisErrorDrvFault;
    go_idle();
  }
  return Status::ok;
}

// ---- commands ----

Status EmulatedAxis::on_frame(const can::Frame& frame, double now_s) {
  if (!configured_) return Status::not_configured;
  if (!addresses(frame)) return Status::unknown_id;
  double at_s = 0.0;
  const Status timed = catch_up(now_s, pending_, at_s);
  if (!is_ok(timed)) return timed;
  if (fault_ == DriveFault::silent) {
    ++counters_.frames_unheard;
    return Status::ok;
  }
  ++counters_.frames_received;
  if (drive::is_sdo_frame(frame)) {
    drive::SdoMessage sdo;
    const Status decoded = drive::decode_sdo(frame, sdo);
    if (!is_ok(decoded) || sdo.reply) {
      ++counters_.frames_rejected;  // malformed, or an answer only a drive sends
      return Status::invalid_argument;
    }
    last_command_s_ = at_s;
    apply_endpoint(sdo, at_s);
    return Status::ok;
  }
  can::Message message;
  const Status decoded = can::decode(frame, message);
  if (!is_ok(decoded)) {
    ++counters_.frames_rejected;
    // The codec's unknown_id means an unknown command: for the axis, a malformed frame.
    return decoded == Status::unknown_id ? Status::invalid_argument : decoded;
  }
  if (message.command == can::CommandId::heartbeat ||
      message.command == can::CommandId::get_encoder_estimates || message.command == can::CommandId::get_iq ||
      message.command == can::CommandId::get_torques) {
    ++counters_.frames_rejected;  // only a drive sends these; not a command to act on
    return Status::invalid_argument;
  }
  last_command_s_ = at_s;
  apply(message);
  return Status::ok;
}

void EmulatedAxis::apply(const can::Message& m) {
  switch (m.command) {
    case can::CommandId::estop:
      axis_error_ |= kAxisErrorEstopRequested;
      go_idle();
      break;
    case can::CommandId::set_axis_state: request_state(m.requested_state); break;
    case can::CommandId::set_controller_mode:
      set_control_mode(m.control_mode, m.input_mode);
      if (axis_state_ == can::kAxisStateClosedLoop && !mode_supported()) {
        axis_error_ |= kAxisErrorBadConfig;
        go_idle();
      }
      apply_inputs();
      break;
    case can::CommandId::set_input_vel:
      input_velocity_revps_ = static_cast<double>(m.input_velocity_revps);
      input_torque_nm_ = static_cast<double>(m.torque_feedforward_nm);
      apply_inputs();
      break;
    case can::CommandId::set_input_torque:
      input_torque_nm_ = static_cast<double>(m.input_torque_nm);
      apply_inputs();
      break;
    case can::CommandId::clear_errors:
      // A hardware fault still present is reported again at once.
      axis_error_ = fault_ == DriveFault::error ? kAxisErrorDrvFault : 0;
      break;
    case can::CommandId::heartbeat:
    case can::CommandId::get_encoder_estimates:
    case can::CommandId::get_iq:
    case can::CommandId::get_torques:
      break;  // rejected by on_frame
  }
}

void EmulatedAxis::apply_endpoint(const drive::SdoMessage& m, double at_s) {
  const bool timeout = m.endpoint_id == config_.watchdog_timeout_endpoint;
  const bool enable = m.endpoint_id == config_.enable_watchdog_endpoint;
  if (!timeout && !enable) {
    ++counters_.requests_refused;  // an endpoint this emulation does not hold
    return;
  }
  if (m.opcode == drive::SdoOpcode::write) {
    if (timeout) {
      const double value_s = static_cast<double>(drive::sdo_float_of(m.value));
      if (!(value_s >= 0.0)) {  // NaN and negative times are refused
        ++counters_.requests_refused;
        return;
      }
      watchdog_timeout_s_ = value_s;
    } else {
      watchdog_enabled_ = (m.value & 0xFFu) != 0;
    }
    ++counters_.endpoint_writes;
    return;
  }
  drive::SdoMessage answer;
  answer.node_id = config_.node_id;
  answer.reply = true;
  answer.endpoint_id = m.endpoint_id;
  answer.value = timeout ? drive::sdo_value_of(static_cast<float>(watchdog_timeout_s_)) : (watchdog_enabled_ ? 1u : 0u);
  can::Frame frame;
  if (!is_ok(drive::encode_sdo(answer, frame))) return;
  // Answered at the instant of the request; it goes out with the next advance().
  pending_.send(frame, at_s);
  ++counters_.endpoint_reads;
}

bool EmulatedAxis::mode_supported() const {
  if (control_mode_ == can::kControlModeTorque) return input_mode_ == can::kInputModePassthrough;
  return control_mode_ == can::kControlModeVelocity &&
         (input_mode_ == can::kInputModePassthrough || input_mode_ == can::kInputModeVelocityRamp);
}

void EmulatedAxis::set_control_mode(std::uint32_t control_mode, std::uint32_t input_mode) {
  const bool was_torque = torque_controlled();
  control_mode_ = control_mode;
  input_mode_ = input_mode;
  // The rotor does not notice a change of controller: its motion carries over.
  if (was_torque && !torque_controlled()) motor_.set_motion(torque_motor_.position_rev(), torque_motor_.velocity_revps());
  if (!was_torque && torque_controlled()) torque_motor_.set_motion(motor_.position_rev(), motor_.velocity_revps());
}

void EmulatedAxis::apply_inputs() {
  // Only closed loop drives the motor; in velocity control the torque input is not simulated.
  const bool closed_loop = axis_state_ == can::kAxisStateClosedLoop;
  (void)motor_.set_target_revps(closed_loop ? input_velocity_revps_ : 0.0);
  (void)torque_motor_.set_torque_nm(closed_loop && torque_controlled() ? input_torque_nm_ : 0.0);
}

void EmulatedAxis::request_state(std::uint32_t requested_state) {
  if (requested_state == can::kAxisStateIdle) {
    go_idle();
    return;
  }
  if (requested_state != can::kAxisStateClosedLoop || axis_error_ != 0) {
    ++counters_.requests_refused;
    return;
  }
  if (!mode_supported()) {
    axis_error_ |= kAxisErrorBadConfig;
    ++counters_.requests_refused;
    go_idle();
    return;
  }
  axis_state_ = can::kAxisStateClosedLoop;
  apply_inputs();
}

void EmulatedAxis::go_idle() {
  axis_state_ = can::kAxisStateIdle;
  input_velocity_revps_ = 0.0;
  input_torque_nm_ = 0.0;
  apply_inputs();
}

}  // namespace dfcov::sim
