#include "drives/drive_bank.hpp"

#include <cmath>

namespace dfcov::sim {

Status DriveBank::configure(Span<const EmulatedAxisConfig> axes) {
  *this = DriveBank{};
  if (axes.empty()) return Status::invalid_argument;
  if (axes.size() > kMaxAxesPerRobot) return Status::capacity_exceeded;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (axes[i].node_id == axes[j].node_id) return Status::invalid_argument;
    }
    EmulatedAxis axis;
    const Status status = axis.configure(axes[i]);
    if (!is_ok(status)) {
      axes_.clear();
      return status;
    }
    (void)axes_.push_back(axis);  // fits: size checked above
  }
  return Status::ok;
}

// What the axes transmit, through the emulated arbitration: judged frame by frame against the
// faults in force (scheduled ones land with every axis brought to their instant first).
class DriveBank::ArbitrationSink final : public FrameSink {
 public:
  ArbitrationSink(DriveBank& bank, FrameSink& next) : bank_(bank), next_(next) {}
  void send(const can::Frame& frame, double at_s) override {
    if (bank_.loses_to_flood(frame)) {
      ++bank_.frames_lost_to_flood_;
      return;
    }
    next_.send(frame, at_s);
  }

 private:
  DriveBank& bank_;
  FrameSink& next_;
};

std::int32_t DriveBank::flood_id() const {
  std::int32_t lowest = -1;
  for (const EmulatedAxis& axis : axes_) {
    if (axis.fault() != DriveFault::flood) continue;
    const std::int32_t id = static_cast<std::int32_t>(axis.flood_id());
    if (lowest < 0 || id < lowest) lowest = id;
  }
  return lowest;
}

bool DriveBank::loses_to_flood(const can::Frame& frame) const {
  const std::int32_t flood = flood_id();
  return flood >= 0 && frame.id > static_cast<std::uint32_t>(flood);
}

EmulatedAxis* DriveBank::find_mutable(std::uint8_t node_id) {
  for (EmulatedAxis& axis : axes_) {
    if (axis.node_id() == node_id) return &axis;
  }
  return nullptr;
}

const EmulatedAxis* DriveBank::find(std::uint8_t node_id) const {
  for (const EmulatedAxis& axis : axes_) {
    if (axis.node_id() == node_id) return &axis;
  }
  return nullptr;
}

// Earliest first, so two faults on one node due in the same step land in their order. With a
// sink every axis is first advanced to the instant, so a long step does not pile its frames up
// in the axis's small pending queue, and the emulated arbitration judges the frames before it
// without the new fault.
Status DriveBank::apply_scheduled_until(double now_s, FrameSink* sink) {
  Status first_error = Status::ok;
  while (!scheduled_.empty()) {
    std::size_t earliest = 0;
    for (std::size_t i = 1; i < scheduled_.size(); ++i) {
      if (scheduled_[i].at_s < scheduled_[earliest].at_s) earliest = i;
    }
    const ScheduledFault due = scheduled_[earliest];
    if (due.at_s > now_s) break;
    scheduled_.swap_remove(earliest);
    EmulatedAxis* axis = find_mutable(due.node_id);  // node checked when scheduled
    if (sink != nullptr) {
      // Every axis, not only this one: a flood takes the bus from the others from this instant.
      for (EmulatedAxis& each : axes_) {
        if (due.at_s >= each.clock_s()) (void)each.advance(due.at_s, *sink);
      }
    }
    const Status status = axis->inject(due.fault, due.at_s);
    if (is_ok(first_error)) first_error = status;
  }
  return first_error;
}

Status DriveBank::on_frame(const can::Frame& frame, double now_s) {
  if (axes_.empty()) return Status::not_configured;
  if (!std::isfinite(now_s)) return Status::not_finite;
  (void)apply_scheduled_until(now_s, nullptr);
  if (loses_to_flood(frame)) {
    ++frames_lost_to_flood_;
    return Status::ok;
  }
  for (EmulatedAxis& axis : axes_) {
    if (axis.addresses(frame)) return axis.on_frame(frame, now_s);
  }
  ++frames_unrouted_;
  return Status::unknown_id;
}

Status DriveBank::advance(double now_s, FrameSink& sink) {
  if (axes_.empty()) return Status::not_configured;
  if (!std::isfinite(now_s)) return Status::not_finite;
  ArbitrationSink bus(*this, sink);
  Status first_error = apply_scheduled_until(now_s, &bus);
  for (EmulatedAxis& axis : axes_) {
    const Status status = axis.advance(now_s, bus);
    if (is_ok(first_error)) first_error = status;
  }
  return first_error;
}

Status DriveBank::schedule_fault(std::uint8_t node_id, DriveFault fault, double at_s) {
  if (axes_.empty()) return Status::not_configured;
  if (!std::isfinite(at_s)) return Status::not_finite;
  if (static_cast<std::uint8_t>(fault) >= kDriveFaultCount) return Status::invalid_argument;
  if (find(node_id) == nullptr) return Status::unknown_id;
  return scheduled_.push_back(ScheduledFault{node_id, fault, at_s});
}

Status DriveBank::inject(std::uint8_t node_id, DriveFault fault, double now_s) {
  EmulatedAxis* axis = find_mutable(node_id);
  if (axis == nullptr) return Status::unknown_id;
  return axis->inject(fault, now_s);
}

std::array<double, kMaxAxesPerRobot> DriveBank::velocities_revps() const {
  std::array<double, kMaxAxesPerRobot> out{};
  for (std::size_t i = 0; i < axes_.size(); ++i) out[i] = axes_[i].velocity_revps();
  return out;
}

Status DriveBank::set_motion(std::size_t index, double position_rev, double velocity_revps) {
  if (index >= axes_.size()) return Status::out_of_range;
  axes_[index].set_motion(position_rev, velocity_revps);
  return Status::ok;
}

std::uint8_t DriveBank::active_faults() const {
  std::uint8_t mask = 0;
  for (const EmulatedAxis& axis : axes_) mask = static_cast<std::uint8_t>(mask | fault_bit(axis.fault()));
  return mask;
}

std::uint32_t DriveBank::axis_error_union() const {
  std::uint32_t errors = 0;
  for (const EmulatedAxis& axis : axes_) errors |= axis.axis_error();
  return errors;
}

}  // namespace dfcov::sim
