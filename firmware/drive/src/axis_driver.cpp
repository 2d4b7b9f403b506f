#include "dfcov/drive/axis_driver.hpp"

#include <algorithm>
#include <cmath>

namespace dfcov::drive {

namespace {

// Keeps the first failure of a sequence of pushes; later frames are still attempted.
void keep_first(Status& result, Status status) {
  if (is_ok(result)) result = status;
}

}  // namespace

const char* axis_state_name(AxisState state) {
  switch (state) {
    case AxisState::off: return "off";
    case AxisState::bringing_up: return "bringing up";
    case AxisState::running: return "running";
    case AxisState::faulted: return "faulted";
    case AxisState::estopped: return "estopped";
  }
  return "unknown axis state";
}

const char* fault_reason_name(FaultReason reason) {
  switch (reason) {
    case FaultReason::none: return "none";
    case FaultReason::bringup_timeout: return "bring-up timeout";
    case FaultReason::drive_error: return "drive error";
    case FaultReason::drive_silent: return "drive silent";
  }
  return "unknown fault reason";
}

Status AxisDriver::configure(const AxisConfig& config) {
  const Status valid = validate(config);
  if (!is_ok(valid)) return valid;
  *this = AxisDriver{};
  config_ = config;
  configured_ = true;
  return Status::ok;
}

void AxisDriver::enter(AxisState state, double now_s) {
  state_ = state;
  state_entered_s_ = now_s;
  setpoint_revps_ = 0.0;
  fault_reason_ = FaultReason::none;
  fault_axis_error_ = 0;
  if (state == AxisState::bringing_up) {
    request_sent_ = false;
    next_request_s_ = now_s;
  }
}

void AxisDriver::fault(FaultReason reason, std::uint32_t axis_error) {
  state_ = AxisState::faulted;
  setpoint_revps_ = 0.0;
  fault_reason_ = reason;
  fault_axis_error_ = axis_error;
  ++counters_.faults;
}

Status AxisDriver::start(double now_s) {
  if (!configured_) return Status::not_configured;
  if (!std::isfinite(now_s)) return Status::not_finite;
  switch (state_) {
    case AxisState::off:
      pending_stop_ = false;
      enter(AxisState::bringing_up, now_s);
      return Status::ok;
    case AxisState::bringing_up:
    case AxisState::running:
      return Status::ok;
    case AxisState::faulted:
    case AxisState::estopped:
      break;
  }
  return Status::invalid_argument;
}

Status AxisDriver::stop(double now_s) {
  if (!configured_) return Status::not_configured;
  if (!std::isfinite(now_s)) return Status::not_finite;
  if (state_ == AxisState::bringing_up || state_ == AxisState::running) {
    pending_stop_ = true;
    enter(AxisState::off, now_s);
  }
  return Status::ok;
}

Status AxisDriver::estop(double now_s) {
  if (!configured_) return Status::not_configured;
  // Even with a bad time stamp an estop must happen; the time only dates the state.
  if (state_ != AxisState::estopped) {
    pending_estop_ = true;
    pending_stop_ = false;
    enter(AxisState::estopped, std::isfinite(now_s) ? now_s : state_entered_s_);
  }
  return Status::ok;
}

Status AxisDriver::clear_errors_and_restart(double now_s) {
  if (!configured_) return Status::not_configured;
  if (!std::isfinite(now_s)) return Status::not_finite;
  pending_clear_errors_ = true;
  pending_stop_ = false;
  enter(AxisState::bringing_up, now_s);
  return Status::ok;
}

Status AxisDriver::set_velocity(double velocity_revps) {
  if (!std::isfinite(velocity_revps)) {
    setpoint_revps_ = 0.0;
    return Status::not_finite;
  }
  setpoint_revps_ = velocity_revps;
  return Status::ok;
}

Status AxisDriver::on_message(const can::Message& message, double rx_time_s) {
  if (!configured_) return Status::not_configured;
  if (message.node_id != config_.node_id) {
    ++counters_.rejected;
    return Status::unknown_id;
  }
  if (!std::isfinite(rx_time_s)) {
    ++counters_.rejected;
    return Status::not_finite;
  }
  switch (message.command) {
    case can::CommandId::heartbeat:
      on_heartbeat(message, rx_time_s);
      return Status::ok;
    case can::CommandId::get_encoder_estimates: {
      const double position_rev = static_cast<double>(message.position_rev);
      const double velocity_revps = static_cast<double>(message.velocity_revps);
      if (!std::isfinite(position_rev) || !std::isfinite(velocity_revps)) {
        ++counters_.rejected;
        return Status::not_finite;
      }
      feedback_.position_rev = position_rev;
      feedback_.velocity_revps = velocity_revps;
      feedback_.rx_time_s = rx_time_s;
      ++feedback_.sequence;
      ++counters_.encoder_frames;
      return Status::ok;
    }
    case can::CommandId::estop:
    case can::CommandId::set_axis_state:
    case can::CommandId::set_controller_mode:
    case can::CommandId::set_input_vel:
    case can::CommandId::set_input_torque:
    case can::CommandId::clear_errors:
      break;
  }
  ++counters_.ignored;
  return Status::ok;
}

void AxisDriver::on_heartbeat(const can::Message& message, double rx_time_s) {
  ++counters_.heartbeats;
  last_reported_state_ = message.axis_state;
  const bool closed_loop_ok =
      message.axis_error == 0 && message.axis_state == can::kAxisStateClosedLoop;
  if (state_ == AxisState::bringing_up) {
    // A drive may still report the error we asked it to clear; bring-up keeps asking until
    // its timeout, which then reports the last error seen.
    fault_axis_error_ = message.axis_error;
    if (closed_loop_ok && request_sent_ && rx_time_s >= request_sent_s_) {
      enter(AxisState::running, rx_time_s);
      last_heartbeat_s_ = rx_time_s;
    }
  } else if (state_ == AxisState::running) {
    last_heartbeat_s_ = std::max(last_heartbeat_s_, rx_time_s);
    if (!closed_loop_ok) fault(FaultReason::drive_error, message.axis_error);
  }
}

bool AxisDriver::feedback_fresh(double now_s) const {
  return has_feedback() && now_s - feedback_.rx_time_s <= config_.encoder_timeout_s;
}

void AxisDriver::update(double now_s) {
  if (!configured_ || !std::isfinite(now_s)) return;
  if (state_ == AxisState::bringing_up && now_s - state_entered_s_ > config_.bringup_timeout_s) {
    fault(FaultReason::bringup_timeout, fault_axis_error_);
  } else if (state_ == AxisState::running && now_s - last_heartbeat_s_ > config_.heartbeat_timeout_s) {
    fault(FaultReason::drive_silent, 0);
  }
}

Status AxisDriver::send(FrameOutbox& outbox, const can::Message& message) {
  return outbox.push(message);
}

Status AxisDriver::send_velocity(FrameOutbox& outbox, double velocity_revps) {
  can::Message m;
  m.node_id = config_.node_id;
  m.command = can::CommandId::set_input_vel;
  m.input_velocity_revps = static_cast<float>(velocity_revps);
  m.torque_feedforward_nm = 0.0f;
  return send(outbox, m);
}

Status AxisDriver::send_state(FrameOutbox& outbox, std::uint32_t axis_state) {
  can::Message m;
  m.node_id = config_.node_id;
  m.command = can::CommandId::set_axis_state;
  m.requested_state = axis_state;
  return send(outbox, m);
}

Status AxisDriver::poll_bringup(double now_s, FrameOutbox& outbox) {
  if (pending_clear_errors_) {
    can::Message clear;
    clear.node_id = config_.node_id;
    clear.command = can::CommandId::clear_errors;
    const Status cleared = send(outbox, clear);
    // The drive refuses closed loop while an error is set: no request before the clear.
    if (!is_ok(cleared)) return cleared;
    pending_clear_errors_ = false;
  }
  const bool request_due = !request_sent_ || now_s >= next_request_s_;
  Status result = Status::ok;
  if (request_due) {
    can::Message mode;
    mode.node_id = config_.node_id;
    mode.command = can::CommandId::set_controller_mode;
    mode.control_mode = can::kControlModeVelocity;
    mode.input_mode = config_.input_mode;
    keep_first(result, send(outbox, mode));
  }
  keep_first(result, send_velocity(outbox, 0.0));
  if (request_due) {
    keep_first(result, send_state(outbox, can::kAxisStateClosedLoop));
    if (is_ok(result)) {
      if (!request_sent_) request_sent_s_ = now_s;
      request_sent_ = true;
      next_request_s_ = now_s + kBringupResendPeriod_s;
    }
  }
  return result;
}

Status AxisDriver::poll(double now_s, FrameOutbox& outbox) {
  if (!configured_) return Status::not_configured;
  if (!std::isfinite(now_s)) return Status::not_finite;
  update(now_s);
  Status result = Status::ok;
  if (pending_estop_) {
    can::Message estop_message;
    estop_message.node_id = config_.node_id;
    estop_message.command = can::CommandId::estop;
    const Status sent = send(outbox, estop_message);
    if (is_ok(sent)) pending_estop_ = false;
    keep_first(result, sent);
  }
  switch (state_) {
    case AxisState::off:
      if (pending_stop_) {
        Status stopped = send_velocity(outbox, 0.0);
        keep_first(stopped, send_state(outbox, can::kAxisStateIdle));
        if (is_ok(stopped)) pending_stop_ = false;
        keep_first(result, stopped);
      }
      break;
    case AxisState::bringing_up:
      keep_first(result, poll_bringup(now_s, outbox));
      break;
    case AxisState::running: {
      const double limit_revps = config_.max_speed_revps;
      keep_first(result, send_velocity(outbox, std::clamp(setpoint_revps_, -limit_revps, limit_revps)));
      break;
    }
    case AxisState::faulted:
    case AxisState::estopped:
      break;
  }
  return result;
}

}  // namespace dfcov::drive
