#pragma once
// The emulated drives of one robot: up to kMaxAxesPerRobot axes with distinct node ids on one
// bus. Routes received frames by node id, advances every axis, gives the plant the wheel
// velocities, and injects faults at scheduled instants (applied exactly at at_s, inside
// whatever step spans it, before any frame of a later time is acted on).
//
// Arbitration under a flood (DriveFault::flood, see drive_fault.hpp): while an axis floods with
// id F (the lowest F if several do), a frame with an id above F neither reaches an axis
// (on_frame drops it: on a real bus it would never have won the bus) nor leaves one (advance
// drops it); both are counted in frames_lost_to_flood. Lower ids still go through.
#include <array>
#include <cstddef>
#include <cstdint>

#include "dfcov/common/fixed_vector.hpp"
#include "dfcov/common/span.hpp"
#include "drives/emulated_axis.hpp"

namespace dfcov::sim {

inline constexpr std::size_t kMaxAxesPerRobot = 4;
inline constexpr std::size_t kMaxScheduledFaults = 16;

class DriveBank {
 public:
  // 1..kMaxAxesPerRobot axes with distinct node ids; on error the bank is left empty.
  Status configure(Span<const EmulatedAxisConfig> axes);

  // unknown_id (counted in frames_unrouted) when no axis has the frame's node id; otherwise
  // what that axis answers.
  Status on_frame(const can::Frame& frame, double now_s);
  // Brings every axis to now_s; the frames of each axis are in time order (each has its at_s).
  Status advance(double now_s, FrameSink& sink);

  // At at_s the fault starts on that node (DriveFault::none ends any fault there). A time
  // already passed acts at the next call.
  Status schedule_fault(std::uint8_t node_id, DriveFault fault, double at_s);
  Status inject(std::uint8_t node_id, DriveFault fault, double now_s);

  std::size_t axis_count() const { return axes_.size(); }
  const EmulatedAxis& axis(std::size_t index) const { return axes_[index]; }
  const EmulatedAxis* find(std::uint8_t node_id) const;

  // In configuration order; zero beyond axis_count().
  std::array<double, kMaxAxesPerRobot> velocities_revps() const;
  // EmulatedAxis::set_motion of the axis at `index` (configuration order); out_of_range beyond
  // axis_count().
  Status set_motion(std::size_t index, double position_rev, double velocity_revps);
  // fault_bit() of every fault injected now, over all axes.
  std::uint8_t active_faults() const;
  // OR of every axis's axis_error.
  std::uint32_t axis_error_union() const;
  std::uint64_t frames_unrouted() const { return frames_unrouted_; }
  // The lowest id an axis floods the bus with now, or -1.
  std::int32_t flood_id() const;
  std::uint64_t frames_lost_to_flood() const { return frames_lost_to_flood_; }
  std::size_t faults_scheduled() const { return scheduled_.size(); }

 private:
  struct ScheduledFault {
    std::uint8_t node_id = 0;
    DriveFault fault = DriveFault::none;
    double at_s = 0.0;
  };

  class ArbitrationSink;
  EmulatedAxis* find_mutable(std::uint8_t node_id);
  bool loses_to_flood(const can::Frame& frame) const;
  Status apply_scheduled_until(double now_s, FrameSink* sink);

  FixedVector<EmulatedAxis, kMaxAxesPerRobot> axes_{};
  FixedVector<ScheduledFault, kMaxScheduledFaults> scheduled_{};
  std::uint64_t frames_unrouted_ = 0;
  std::uint64_t frames_lost_to_flood_ = 0;
};

}  // namespace dfcov::sim
