#include "dfcov/drive/axis_driver.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>

#include "first_failure.hpp"

namespace dfcov::drive {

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
    case FaultReason::encoder_stale: return "encoder stale";
    case FaultReason::watchdog_unverified: return "watchdog unverified";
    case FaultReason::node_conflict: return "node conflict";
  }
  return "unknown fault reason";
}

bool FrameRateWindows::record(double t_s, double window_s, std::uint32_t limit, std::uint32_t windows) {
  if (!started_ || t_s < start_s_) {
    started_ = true;
    start_s_ = t_s;
    count_ = 0;
    crowded_before_ = 0;
  } else if (t_s >= start_s_ + window_s) {
    // The window closes. Only the next one continues a run: after a whole window without a frame
    // the run is over.
    const bool adjacent = t_s < start_s_ + 2.0 * window_s;
    crowded_before_ = count_ > limit && adjacent ? crowded_before_ + 1u : 0u;
    start_s_ = adjacent ? start_s_ + window_s : t_s;
    count_ = 0;
  }
  if (count_ < std::numeric_limits<std::uint32_t>::max()) ++count_;
  return crowded_before_ >= windows || (count_ > limit && crowded_before_ + 1u >= windows);
}

Status AxisDriver::configure(const AxisConfig& config) {
  const Status valid = validate(config);
  if (!is_ok(valid)) return valid;
  *this = AxisDriver{};
  config_ = config;
  // Fixed by the configuration: worked out once, not for every frame.
  heartbeat_conflict_limit_ = node_conflict_limit(config.conflict_window_s, config.heartbeat_period_s);
  encoder_conflict_limit_ = node_conflict_limit(config.conflict_window_s, config.encoder_period_s);
  configured_ = true;
  return Status::ok;
}

void AxisDriver::check_conflict(FrameRateWindows& windows, std::uint32_t limit, double rx_time_s) {
  if (!windows.record(rx_time_s, config_.conflict_window_s, limit, config_.conflict_windows)) return;
  ++counters_.crowded_frames;
  // An axis that was never started, or was stopped or estopped, is the owner's to command; a
  // faulted one is already being stopped (its recovery's bring-up meets this rule again).
  if (state_ == AxisState::bringing_up || state_ == AxisState::running) {
    fault(FaultReason::node_conflict, 0, rx_time_s);
  }
}

void AxisDriver::enter(AxisState state, double now_s) {
  state_ = state;
  state_entered_s_ = now_s;
  setpoint_revps_ = 0.0;
  setpoint_nm_ = 0.0;
  hold_requested_ = false;
  // Bring-up leaves the drive in the configured mode; a new bring-up ends any brake.
  if (state == AxisState::running) drive_holding_ = false;
  if (state == AxisState::bringing_up) braking_ = false;
  fault_reason_ = FaultReason::none;
  fault_axis_error_ = 0;
  if (state == AxisState::bringing_up) {
    request_sent_ = false;
    next_request_s_ = now_s;
    watchdog_sent_ = false;
    watchdog_timeout_confirmed_ = false;
    watchdog_enable_confirmed_ = false;
  }
  // Only a fault schedules a recovery; every other transition ends a pending one.
  recovery_scheduled_ = false;
  // A new unhealthy state is told to stop at once, not one resend period later.
  stop_due_ = true;
}

void AxisDriver::fault(FaultReason reason, std::uint32_t axis_error, double now_s) {
  // Only a drive that still answers and controls can brake: encoder_stale. An error heartbeat
  // means the drive has disarmed; a silent one cannot be told.
  if (reason == FaultReason::encoder_stale) {
    begin_brake_if_running(now_s);
  } else {
    braking_ = false;
  }
  state_ = AxisState::faulted;
  setpoint_revps_ = 0.0;
  setpoint_nm_ = 0.0;
  hold_requested_ = false;
  fault_reason_ = reason;
  fault_axis_error_ = axis_error;
  ++counters_.faults;
  stop_due_ = true;
  if (reason == FaultReason::node_conflict) {
    // A configuration error: a new bring-up cannot fix it, so it is held until the owner's
    // clear_errors_and_restart().
    recovery_scheduled_ = false;
    return;
  }
  schedule_recovery(now_s);
}

std::uint32_t AxisDriver::recoveries_within_window(double now_s) const {
  // The ring holds the newest recovery_max_attempts times; older ones cannot change the answer.
  const std::uint32_t held = std::min(recovery_history_, config_.recovery_max_attempts);
  std::uint32_t recent = 0;
  for (std::uint32_t i = 0; i < held; ++i) {
    if (now_s - recovery_times_s_[i] < config_.recovery_window_s) ++recent;
  }
  return recent;
}

void AxisDriver::schedule_recovery(double now_s) {
  recovery_scheduled_ = false;
  // stop() is the owner's decision to keep the axis off; a fault must not undo it.
  if (config_.recovery_max_attempts == 0 || stop_requested_) return;
  const std::uint32_t recent = recoveries_within_window(now_s);
  if (recent >= config_.recovery_max_attempts) {
    recovery_exhausted_ = true;
    return;
  }
  // Each recovery already made in the window doubles the wait: a drive that keeps failing is
  // given more time to settle before it is asked again.
  double delay_s = config_.recovery_backoff_s;
  for (std::uint32_t i = 0; i < recent; ++i) delay_s *= 2.0;
  next_recovery_s_ = now_s + delay_s;
  recovery_scheduled_ = true;
}

void AxisDriver::cancel_recovery() { recovery_scheduled_ = false; }

bool AxisDriver::watchdog_ready() const {
  return config_.watchdog_policy == WatchdogPolicy::trust_drive_config ||
         (watchdog_timeout_confirmed_ && watchdog_enable_confirmed_);
}

bool AxisDriver::holding_stopped() const {
  return state_ == AxisState::faulted || state_ == AxisState::estopped ||
         (state_ == AxisState::off && stop_requested_);
}

Status AxisDriver::start(double now_s) {
  if (!configured_) return Status::not_configured;
  if (!std::isfinite(now_s)) return Status::not_finite;
  switch (state_) {
    case AxisState::off:
      stop_requested_ = false;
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
  begin_brake_if_running(now_s);
  if (state_ == AxisState::bringing_up || state_ == AxisState::running) enter(AxisState::off, now_s);
  // Faulted and estopped keep their state and reason; every axis gets the stop sequence now.
  stop_requested_ = true;
  cancel_recovery();
  stop_due_ = true;
  return Status::ok;
}

Status AxisDriver::estop(double now_s) {
  if (!configured_) return Status::not_configured;
  // Even with a bad time stamp an estop must happen; the time only dates the state.
  if (state_ != AxisState::estopped) {
    // The drive disarms on Estop: there is nothing left to brake with.
    braking_ = false;
    pending_estop_ = true;
    enter(AxisState::estopped, std::isfinite(now_s) ? now_s : state_entered_s_);
  }
  return Status::ok;
}

Status AxisDriver::clear_errors_and_restart(double now_s) {
  if (!configured_) return Status::not_configured;
  if (!std::isfinite(now_s)) return Status::not_finite;
  pending_clear_errors_ = true;
  stop_requested_ = false;
  // The owner's restart: a new chance, but the history stays, so the window still bounds how
  // often the axis is restarted automatically.
  recovery_exhausted_ = false;
  enter(AxisState::bringing_up, now_s);
  return Status::ok;
}

Status AxisDriver::set_velocity(double velocity_revps) {
  if (torque_mode()) return Status::invalid_argument;
  if (!std::isfinite(velocity_revps)) {
    setpoint_revps_ = 0.0;
    return Status::not_finite;
  }
  setpoint_revps_ = velocity_revps;
  return Status::ok;
}

Status AxisDriver::accept_frame(std::uint8_t node_id, double rx_time_s) {
  if (!configured_) return Status::not_configured;
  if (node_id != config_.node_id) {
    ++counters_.rejected;
    return Status::unknown_id;
  }
  if (!std::isfinite(rx_time_s)) {
    ++counters_.rejected;
    return Status::not_finite;
  }
  return Status::ok;
}

Status AxisDriver::on_message(const can::Message& message, double rx_time_s) {
  if (const Status s = accept_frame(message.node_id, rx_time_s); !is_ok(s)) return s;
  switch (message.command) {
    case can::CommandId::heartbeat:
      check_conflict(heartbeat_windows_, heartbeat_conflict_limit_, rx_time_s);
      on_heartbeat(message, rx_time_s);
      return Status::ok;
    case can::CommandId::get_encoder_estimates: {
      const double position_rev = static_cast<double>(message.position_rev);
      const double velocity_revps = static_cast<double>(message.velocity_revps);
      if (!std::isfinite(position_rev) || !std::isfinite(velocity_revps)) {
        ++counters_.rejected;
        return Status::not_finite;
      }
      check_conflict(encoder_windows_, encoder_conflict_limit_, rx_time_s);
      feedback_.position_rev = position_rev;
      feedback_.velocity_revps = velocity_revps;
      feedback_.rx_time_s = rx_time_s;
      ++feedback_.sequence;
      ++counters_.encoder_frames;
      return Status::ok;
    }
    case can::CommandId::get_iq:
    case can::CommandId::get_torques:
      on_readback(message, rx_time_s);
      return Status::ok;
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
  last_heartbeat_error_ = message.axis_error;
  const bool closed_loop_ok =
      message.axis_error == 0 && message.axis_state == can::kAxisStateClosedLoop;
  if (state_ == AxisState::bringing_up) {
    // A drive may still report the error we asked it to clear; bring-up keeps asking until
    // its timeout, which then reports the last error seen.
    fault_axis_error_ = message.axis_error;
    if (closed_loop_ok && request_sent_ && rx_time_s >= request_sent_s_ && watchdog_ready()) {
      enter(AxisState::running, rx_time_s);
      last_heartbeat_s_ = rx_time_s;
    }
  } else if (state_ == AxisState::running) {
    last_heartbeat_s_ = std::max(last_heartbeat_s_, rx_time_s);
    if (!closed_loop_ok) fault(FaultReason::drive_error, message.axis_error, rx_time_s);
  }
}

Status AxisDriver::on_sdo(const SdoMessage& message, double rx_time_s) {
  if (const Status s = accept_frame(message.node_id, rx_time_s); !is_ok(s)) return s;
  if (!message.reply) {
    ++counters_.ignored;
    return Status::ok;
  }
  ++counters_.sdo_replies;
  // Only answers read after this bring-up's first request went out confirm anything: an older
  // one may describe a drive that has rebooted since. Judged by order, not by receive time: an
  // answer arrives within a millisecond of its request, closer than the receive stamp's error.
  if (state_ != AxisState::bringing_up || config_.watchdog_policy != WatchdogPolicy::require_verified ||
      !watchdog_sent_) {
    return Status::ok;
  }
  if (message.endpoint_id == config_.watchdog_timeout_endpoint) {
    // Compared as the float32 written, bit for bit: the drive stores exactly that.
    const bool same = message.value == sdo_value_of(static_cast<float>(config_.drive_watchdog_timeout_s));
    watchdog_timeout_confirmed_ = same;
    if (!same) ++counters_.watchdog_mismatches;
  } else if (message.endpoint_id == config_.enable_watchdog_endpoint) {
    const bool same = (message.value & 0xFFu) == 1u;
    watchdog_enable_confirmed_ = same;
    if (!same) ++counters_.watchdog_mismatches;
  }
  return Status::ok;
}

bool AxisDriver::feedback_fresh(double now_s) const {
  return has_feedback() && now_s - feedback_.rx_time_s <= config_.encoder_timeout_s;
}

void AxisDriver::update(double now_s) {
  if (!configured_ || !std::isfinite(now_s)) return;
  if (state_ == AxisState::bringing_up && now_s - state_entered_s_ > config_.bringup_timeout_s) {
    fault(watchdog_ready() ? FaultReason::bringup_timeout : FaultReason::watchdog_unverified,
          fault_axis_error_, now_s);
  } else if (state_ == AxisState::running) {
    if (now_s - last_heartbeat_s_ > config_.heartbeat_timeout_s) {
      fault(FaultReason::drive_silent, 0, now_s);
    } else if (last_heartbeat_s_ - encoder_reference_s() > config_.encoder_stale_timeout_s) {
      // The drive talks (a heartbeat arrived) but its encoder estimates stopped. Judged after
      // all of the period's frames were read, so a burst of late frames is no false alarm.
      fault(FaultReason::encoder_stale, last_heartbeat_error_, now_s);
    }
  } else if (state_ == AxisState::faulted && recovery_scheduled_ && now_s >= next_recovery_s_ && !braking_) {
    // Not while the brake still works: a new bring-up would hand the wheel back to torque.
    recovery_times_s_[recovery_history_ % config_.recovery_max_attempts] = now_s;
    ++recovery_history_;
    ++counters_.recoveries;
    pending_clear_errors_ = true;
    enter(AxisState::bringing_up, now_s);
  }
}

double AxisDriver::encoder_reference_s() const {
  // Since entering running (the confirming heartbeat's time) at the earliest: estimates from
  // before the bring-up do not count against a fresh axis.
  return has_feedback() ? std::max(feedback_.rx_time_s, state_entered_s_) : state_entered_s_;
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

Status AxisDriver::send_zero_setpoint(FrameOutbox& outbox) {
  return torque_mode() ? send_torque(outbox, 0.0) : send_velocity(outbox, 0.0);
}

Status AxisDriver::send_state(FrameOutbox& outbox, std::uint32_t axis_state) {
  can::Message m;
  m.node_id = config_.node_id;
  m.command = can::CommandId::set_axis_state;
  m.requested_state = axis_state;
  return send(outbox, m);
}

Status AxisDriver::send_stop_sequence(FrameOutbox& outbox) {
  can::Message zero;
  zero.node_id = config_.node_id;
  zero.command = can::CommandId::set_input_vel;
  zero.input_velocity_revps = 0.0f;
  zero.torque_feedforward_nm = 0.0f;
  Status result = outbox.push_urgent(zero);
  can::Message idle;
  idle.node_id = config_.node_id;
  idle.command = can::CommandId::set_axis_state;
  idle.requested_state = can::kAxisStateIdle;
  keep_first(result, outbox.push_urgent(idle));
  return result;
}

Status AxisDriver::send_watchdog_config(FrameOutbox& outbox) {
  SdoMessage m;
  m.node_id = config_.node_id;
  m.opcode = SdoOpcode::write;
  // The timeout before the enable flag: enabled with the factory timeout of 0, the drive's
  // watchdog would have no tolerance at all.
  m.endpoint_id = config_.watchdog_timeout_endpoint;
  m.value = sdo_value_of(static_cast<float>(config_.drive_watchdog_timeout_s));
  can::Frame frame;
  Status result = encode_sdo(m, frame);
  if (is_ok(result)) result = outbox.push(frame);
  m.endpoint_id = config_.enable_watchdog_endpoint;
  m.value = 1;
  keep_first(result, encode_sdo(m, frame));
  keep_first(result, outbox.push(frame));
  m.opcode = SdoOpcode::read;
  m.value = 0;
  for (const std::uint16_t endpoint : {config_.watchdog_timeout_endpoint, config_.enable_watchdog_endpoint}) {
    m.endpoint_id = endpoint;
    keep_first(result, encode_sdo(m, frame));
    keep_first(result, outbox.push(frame));
  }
  return result;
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
  if (!watchdog_ready()) {
    // No closed loop before the drive has confirmed its watchdog: without it a dead loop would
    // leave the wheel on its last set-point. The zero set-point still goes out on every poll.
    Status result = Status::ok;
    if (!watchdog_sent_ || now_s >= next_watchdog_request_s_) {
      const Status sent = send_watchdog_config(outbox);
      if (is_ok(sent)) {
        watchdog_sent_ = true;
        next_watchdog_request_s_ = now_s + kBringupResendPeriod_s;
      }
      keep_first(result, sent);
    }
    keep_first(result, send_zero_setpoint(outbox));
    return result;
  }
  const bool request_due = !request_sent_ || now_s >= next_request_s_;
  Status result = Status::ok;
  if (request_due) keep_first(result, send(outbox, mode_message(config_.control_mode)));
  keep_first(result, send_zero_setpoint(outbox));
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
    const Status sent = outbox.push_urgent(estop_message);
    if (is_ok(sent)) pending_estop_ = false;
    keep_first(result, sent);
  }
  if (holding_stopped() && braking_) keep_first(result, poll_brake(now_s, outbox));
  if (holding_stopped() && !braking_) {
    // The tolerance keeps sums of periods (0.02 + 0.1 ≠ 0.12 in binary) from skipping a poll.
    constexpr double kTimeTolerance_s = 1e-9;
    if (stop_due_ || now_s - last_stop_s_ + kTimeTolerance_s >= config_.stop_resend_period_s) {
      const Status stopped = send_stop_sequence(outbox);
      if (is_ok(stopped)) {
        stop_due_ = false;
        last_stop_s_ = now_s;
        ++counters_.stop_sequences;
      }
      keep_first(result, stopped);
    }
  }
  switch (state_) {
    case AxisState::off:
      break;
    case AxisState::bringing_up:
      keep_first(result, poll_bringup(now_s, outbox));
      break;
    case AxisState::running: {
      if (torque_mode()) {
        keep_first(result, poll_running_torque(outbox));
        break;
      }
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
